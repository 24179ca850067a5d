"""Surface tension on one and two ranks: the slab boundary cuts the drop through its centre,
so normals, curvatures and the Laplace pressure of particles next to the cut are computed from
ghost values (n_raw, n_hat, n_mag are refreshed between the passes).  The curvature does not
go through the solver and must agree to round-off; pressure and velocity to the solver's
tolerance (BiCGSTAB + BoomerAMG at rtol 1e-8, rows in another order on two ranks)."""
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT, by_gid, latest, one_and_two

LAPLACE = ROOT / "cases" / "validation" / "laplace_drop.py"


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300, method="thread")
@pytest.mark.parametrize("method", ["young_laplace", "csf", "csf_boundary", "csf_hysteresis"])
def test_surface_tension_one_vs_two_ranks(shared_tmp, method):
    """csf_boundary: CSF's normal part as p_o, band-averaged (the ``laplace`` ghosts).
    csf_hysteresis: the free-surface rows held with ``free_surface_hysteresis`` (the
    ``shepard_row`` ghosts), 20 steps, by which the one-rank run holds 56 rows."""
    tmp = shared_tmp / method
    sets = {"method": method, "resolution": 6.0}
    steps = 8
    if method == "csf_boundary":
        sets.update(method="csf", csf_force="boundary")
    if method == "csf_hysteresis":
        sets.update(method="csf", free_surface_hysteresis=0.02)
        steps = 20
    s1, s2 = one_and_two(LAPLACE, tmp, sets, max_steps=steps)
    if MPI.COMM_WORLD.rank != 0:
        return
    if method == "csf_hysteresis":
        assert s1["terms"]["flow"]["held_rows_max"] > 0      # rows were held
    d = s2["decomposition"]
    assert min(d["owned"]) > 0
    k1, p1, u1, x1 = by_gid(latest(tmp, "one"), "curvature", "p", "u", "x")
    k2, p2, u2, x2 = by_gid(latest(tmp, "two"), "curvature", "p", "u", "x")
    assert np.abs(k1).max() > 0 and np.abs(u1).max() > 0     # not a trivial comparison
    # positions after 8 steps carry the solver's tolerance through u: 1e-6 of dx is far below
    # what a missing ghost would do (a whole neighbour's contribution, 1e-2 of kappa)
    dx = 1e-3 / 6.0
    assert np.abs(x1 - x2).max() < 1e-6 * dx
    assert np.abs(k1 - k2).max() < 1e-6 * np.abs(k1).max()
    assert np.abs(p1 - p2).max() < 1e-6 * np.abs(p1).max()
    assert np.abs(u1 - u2).max() < 1e-6 * np.abs(u1).max()


SESSILE = ROOT / "cases" / "validation" / "sessile_drop.py"
CAVITY = ROOT / "cases" / "validation" / "marangoni_cavity.py"
OSC = ROOT / "cases" / "validation" / "drop_oscillation.py"


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300, method="thread")
@pytest.mark.parametrize("case, sets, fields", [
    (SESSILE, {"r0_over_dx": 5.0, "contact_angle": 60.0}, ("curvature", "n_sf")),
    (SESSILE, {"r0_over_dx": 5.0, "contact_angle": 120.0}, ("curvature", "n_sf")),
    (SESSILE, {"r0_over_dx": 5.0, "contact_angle": 120.0, "nonwetting_normals": "all"},
     ("curvature", "n_sf")),
    (SESSILE, {"r0_over_dx": 5.0, "contact_angle": 60.0, "csf_force": "boundary"},
     ("curvature", "p")),
    (SESSILE, {"r0_over_dx": 5.0, "contact_angle": 60.0, "solid_normals": "raw"},
     ("curvature", "n_sf")),
    (CAVITY, {"L_over_dx": 24.0, "ny": 8}, ("f_marangoni", "T")),
    (CAVITY, {"L_over_dx": 24.0, "ny": 8, "viscosity": "stress"}, ("u_wall", "visc_stress")),
    (CAVITY, {"L_over_dx": 24.0, "ny": 8, "viscosity": "stress", "stress_stabilisation": 0.1},
     ("visc_grad",)),
    (OSC, {"resolution": 6.0, "energy_budget": True}, ("p",)),
], ids=["wetting_60", "wetting_120", "wetting_120_all", "wetting_60_boundary",
        "wetting_60_raw_solid_normals", "marangoni", "marangoni_stress_wall_image",
        "marangoni_stress_stabilised", "csf_stress_viscosity"])
def test_wetting_and_marangoni_one_vs_two_ranks(shared_tmp, case, sets, fields):
    """Wetting (solid normals, the contact-line set, temporary solid normals: more ghost fields),
    Marangoni (T's ghosts, the one-layer selection; with the stress form, the walls' odd image
    and its ghosts, whose slab cut crosses the floor; with its stabiliser, the gradient's
    ghosts) and the oscillating CSF drop with the
    viscous stress divergence (its sigma L ghosts; and the energy budget, whose sums are
    reductions) for 6 steps on one and two ranks:
    velocities and the term's fields agree to the solver's tolerance."""
    tmp = shared_tmp / (case.stem + "_" + "_".join(f"{k}{v}" for k, v in sets.items()))
    s1, s2 = one_and_two(case, tmp, sets, max_steps=6)
    if MPI.COMM_WORLD.rank != 0:
        return
    assert min(s2["decomposition"]["owned"]) > 0
    if sets.get("energy_budget"):          # the budget's sums are reductions over the ranks
        for k in ("viscous_J", "interface_J", "pressure_J", "kinetic_J"):
            a, b = s1["terms"]["flow"][k], s2["terms"]["flow"][k]
            assert a != 0 and abs(a - b) < 1e-6 * abs(a), (k, a, b)
    one = by_gid(latest(tmp, "one"), "u", *fields)
    two = by_gid(latest(tmp, "two"), "u", *fields)
    for name, a, b in zip(("u",) + fields, one, two):
        scale = np.abs(a).max()
        assert scale > 0, name                       # not a trivial comparison
        assert np.abs(a - b).max() < 1e-6 * scale, name


JET = ROOT / "cases" / "validation" / "plateau_rayleigh.py"


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300, method="thread")
def test_tangential_shifting_one_vs_two_ranks(shared_tmp):
    """The Plateau-Rayleigh jet (r0/dx = 5, periodic along the slab axis) with its particle
    shifting along the surface for 8 steps: the shift's liquid normals are smoothed over ghost
    values (``shift_n`` refreshed) and |u|_max is a reduction.  A missing ghost would move a
    particle by a share of the shift, which moves particles by more than 1e-3 dx in these
    steps (checked against the run without it); the solver's tolerance leaves 1e-9 dx."""
    tmp = shared_tmp / "jet"
    _, s2 = one_and_two(JET, tmp, {"resolution": 5.0}, max_steps=8)
    if MPI.COMM_WORLD.rank != 0:
        return
    assert min(s2["decomposition"]["owned"]) > 0
    dx = 1.05e-3 / 5
    run_case(JET, MPI.COMM_SELF, out=str(tmp / "unshifted"),
             sets={"resolution": 5.0, "shifting": 0.0}, max_steps=8)
    x1, = by_gid(latest(tmp, "one"), "x")
    x2, = by_gid(latest(tmp, "two"), "x")
    x0, = by_gid(latest(tmp, "unshifted"), "x")
    assert np.abs(x1 - x0).max() > 1e-3 * dx          # the shift moved particles
    assert np.abs(x1 - x2).max() < 1e-6 * dx
