"""Hard cases for surface tension (thesis Sec. 6.1.2): short runs that must stay sound.

* a cube relaxing to a sphere: the corners carry the largest curvature on the sparsest support;
* two touching drops coalescing: the neck between them is concave;
* a periodic liquid cylinder through its Plateau-Rayleigh tear-off: the neck thins to nothing.

Each must: converge every pressure solve without a retry; keep every number finite; eject no
particle (none farther than twice the equilibrium radius from the centre, or three cylinder
radii from the jet's axis); keep its kinetic energy below what surface tension can release
(sigma times the area lost on the way to the sphere, plus the initial kinetic energy); keep its
particles; and, for the cube and the two drops, keep its mirror symmetry and centre (to 1e-6
dx: the scheme is symmetric, only rounding breaks it).

Volume: the particle count is kept by construction; what is tested is that the particles do
not clump: the mean distance of a particle to its nearest neighbour stays above 0.7 dx (1 on
the lattice; disordered drops that kept their volume measured 0.78-0.83 dx).  With the
Young-Laplace pressure this holds since the bulk pressure gradient is taken relative to the
free surface's p_o and p_o is averaged over the surface band (measured: cube 0.85 dx at 0.01 s,
coalescence 0.78 dx at 0.02 s; with the thesis's printed forms 0.69 and 0.56).  The
Plateau-Rayleigh jet (r0/dx = 5, almost all of it within the kernel's reach of the surface)
holds since its case shifts the particles along the surface (measured 0.83 dx at 4.5 t_c;
0.52 without shifting).  The CSF cube with the thesis's body force still clumps
(docs/validation.md): that check is an expected failure (strict: it reports when a fix makes
it pass); with CSF's normal force as the free-surface rows' p_o (``csf_force="boundary"``) it
holds (measured 0.86 dx at 0.01 s, against 0.65 with the body force).  The cube and the two
drops also run with the free-surface rows' margin (``free_surface_hysteresis=0.02``, off by
default): measured Young-Laplace cube 0.85 dx, CSF cube 0.62 dx (still clumps), coalescence
0.78 dx with its farthest particle at 1.05 r_eq.
"""
import csv
import math

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

CUBE = ROOT / "cases" / "validation" / "cube_relaxation.py"
OSC = ROOT / "cases" / "validation" / "drop_oscillation.py"


def converged_every_step(out):
    with open(out / "flow_steps.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return len(rows) > 0 and all(int(r["converged_reason"]) > 0 for r in rows)


def sound(s, out):
    m = s["metrics"]
    assert s["status"] == "completed"
    assert s["terms"]["flow"]["retries"] == 0 and converged_every_step(out)
    assert all(np.isfinite(v) for v in m.values()), m


@pytest.fixture(scope="module", params=["young_laplace", "csf", "csf_boundary", "csf_stress",
                                        "csf_held", "young_laplace_held"])
def cube(request, tmp_path_factory):
    """csf_stress: CSF with the viscous stress divergence (``viscosity="stress"``), whose
    corrected gradient is least supported at the corners; *_held: with the free-surface rows'
    margin ``free_surface_hysteresis=0.02`` (docs/flow.md), which keeps p_o on the corners'
    rows while their S is within 0.02 of the threshold."""
    out = tmp_path_factory.mktemp("cube_" + request.param)
    sets = {"resolution": 8, "method": request.param, "end_time": 0.01}
    if request.param == "csf_boundary":
        sets.update(method="csf", csf_force="boundary")
    if request.param == "csf_stress":
        sets.update(method="csf", viscosity="stress")
    if request.param.endswith("_held"):
        sets.update(method=request.param[:-5], free_surface_hysteresis=0.02)
    s = run_case(CUBE, MPI.COMM_SELF, out=str(out), sets=sets)
    return s, out


@pytest.fixture(scope="module", params=["young_laplace", "young_laplace_held"])
def coalescence(request, tmp_path_factory):
    """young_laplace_held: with ``free_surface_hysteresis=0.02``: the two surfaces that meet
    in the neck must stop being free-surface rows once they are inside the merged drop (the
    margin is well under the gap between the threshold and the bulk's S, docs/flow.md)."""
    out = tmp_path_factory.mktemp("coalescence_" + request.param)
    sets = {"drops": 2, "resolution": 5, "end_time": 0.02}
    if request.param.endswith("_held"):
        sets["free_surface_hysteresis"] = 0.02
    s = run_case(CUBE, MPI.COMM_SELF, out=str(out), sets=sets)
    return s, out


@pytest.fixture(scope="module")
def jet(plateau_rayleigh_jet):
    """r0/dx = 5 through t = 4.5 t_c (tests/conftest.py, shared with the tear-off validation)."""
    return plateau_rayleigh_jet


def test_cube_relaxes_without_blowing_up(cube):
    s, out = cube
    sound(s, out)
    sigma, L, res = 0.01, 1e-3, 8
    m = s["metrics"]
    assert m["liquid_particles"] == res ** 3 and m["ejected"] == 0
    released = sigma * (6 * L * L - 4 * math.pi * m["r_eq"] ** 2)   # surface energy to release
    assert m["kinetic_max_J"] < released
    assert m["farthest_over_req"] < m["farthest_start"]            # the corners came in
    assert m["mirror_asymmetry_over_dx"] < 1e-6 and m["centre_drift_over_dx"] < 1e-6


def test_cube_keeps_its_volume(cube, request):
    spacing = cube[0]["metrics"]["spacing_mean_over_dx"]
    if request.node.callspec.params["cube"] in ("csf", "csf_stress", "csf_held"):
        # strict expected failure: a CSF cube that stops clumping fails here, to be promoted
        # (measured 0.65 dx with 4.38, 0.60 with the stress divergence, 0.62 with held rows)
        assert spacing <= 0.7, "the CSF cube no longer clumps: make this check a plain one"
        pytest.xfail("CSF: free-surface layers clump (docs/validation.md)")
    assert spacing > 0.7, spacing


def test_coalescence_neck_stays_sound(coalescence):
    s, out = coalescence
    sound(s, out)
    sigma, r0 = 0.01, 1e-3
    m = s["metrics"]
    assert m["ejected"] == 0 and m["liquid_particles"] == 1104
    released = sigma * (2 * 4 * math.pi * r0 ** 2 - 4 * math.pi * m["r_eq"] ** 2)
    assert m["kinetic_max_J"] < released
    assert m["farthest_over_req"] < m["farthest_start"]            # the drops merged inwards
    assert m["mirror_asymmetry_over_dx"] < 1e-6 and m["centre_drift_over_dx"] < 1e-6


def test_coalescence_keeps_its_volume(coalescence):
    assert coalescence[0]["metrics"]["spacing_mean_over_dx"] > 0.7


def test_plateau_rayleigh_through_tear_off(jet):
    s, out = jet
    sound(s, out)
    L, sigma, rho, u0 = 0.0105, 0.022, 1000.0, 0.171
    r0 = 0.1 * L
    m = s["metrics"]
    # tears within the run, and not within the first t_c, which the initial velocity needs to
    # draw a neck (measured 4.06 t_c; 1.76 without shifting; docs/validation.md)
    assert m["torn"] == 1 and 1.0 < m["tear_off_t_over_tc"] < 4.5
    assert m["ejected_radially"] == 0 and m["liquid_particles"] == 4000
    ke0 = 0.5 * rho * math.pi * r0 ** 2 * L * u0 ** 2 / 2           # <u_x^2> = u0^2 / 2
    assert m["kinetic_max_J"] < ke0 + sigma * 2 * math.pi * r0 * L
    # the scheme is symmetric about the axis; with the shift the centre drifts further
    # (measured 0.008 dx at 5 t_c, 2e-8 dx without shifting; docs/validation.md), while a
    # one-sided error (a ghost, a sign) would move it by a sizeable part of dx
    assert m["centre_drift_yz_over_dx"] < 0.05


def test_viscous_drop_with_the_stress_divergence_creeps_back(tmp_path):
    """The P2 drop (r0/dx = 6) at eta = 1 Pa s with ``viscosity="stress"``: the viscous limit
    h^2 rho/(2 eta) sets the step (explicit in time, on corrected gradients whose correction
    matrices are largest at the sparse surface).  The mode is overdamped: the x semi-axis
    creeps back monotonically (measured 1.1017 -> 1.0950 mm over 0.3 periods; the run is 0.1) and the kinetic
    energy stays below the surface energy the P2 deformation holds, sigma 4 pi r0^2 (2/5)
    eps^2 = 3.2e-10 J at eps = 0.08 (measured 3.3e-11 J over 0.3 periods: CSF's spurious
    currents, of order sigma/eta).  An explicit instability grows by orders of magnitude within
    a few steps."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"resolution": 6.0, "eta": 1.0, "periods": 0.1})
    # (no fit: 0.1 periods are too few samples for one, so the metrics are not all numbers)
    assert s["status"] == "completed"
    assert s["terms"]["flow"]["retries"] == 0 and converged_every_step(tmp_path)
    with open(tmp_path / "monitor_steps.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= 4
    a = [float(r["axis_x"]) for r in rows]
    assert np.all(np.isfinite(a))
    assert all(b <= c + 1e-9 for b, c in zip(a[1:], a[:-1])), a
    assert a[-1] < a[0]
    area_energy = 0.01 * 4 * math.pi * (1e-3) ** 2 * 0.4 * 0.08 ** 2
    assert max(float(r["kinetic_J"]) for r in rows) < area_energy


def test_plateau_rayleigh_keeps_its_volume(jet):
    assert jet[0]["metrics"]["spacing_mean_over_dx"] > 0.7
