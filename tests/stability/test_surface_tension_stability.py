"""Hard cases for surface tension (thesis Sec. 6.1.2): short runs that must stay sound.

* a cube relaxing to a sphere: the corners carry the largest curvature on the sparsest support;
* two touching drops coalescing: the neck between them is concave;
* a periodic liquid cylinder through its Plateau-Rayleigh tear-off: the neck thins to nothing.

Each must: converge every pressure solve without a retry; keep every number finite; eject no
particle (none farther than twice the equilibrium radius from the centre, or three cylinder
radii from the jet's axis); keep its kinetic energy below what surface tension can release
(sigma times the area lost on the way to the sphere, plus the initial kinetic energy); and
keep the liquid's volume (the particle count, and the Shepard sum of particles with full
support within 3 % of the lattice value on average: each neighbour at 0.99 dx instead of dx adds
3 %).  The cube and the two drops also keep their mirror symmetry and centre (to 1e-6 dx: the
scheme is symmetric, only rounding breaks it).
"""
import csv
import math

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

CUBE = ROOT / "cases" / "validation" / "cube_relaxation.py"
JET = ROOT / "cases" / "validation" / "plateau_rayleigh.py"


def converged_every_step(out):
    with open(out / "flow_steps.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return len(rows) > 0 and all(int(r["converged_reason"]) > 0 for r in rows)


def sound(s, out):
    m = s["metrics"]
    assert s["status"] == "completed"
    assert s["terms"]["flow"]["retries"] == 0 and converged_every_step(out)
    assert all(np.isfinite(v) for v in m.values()), m
    assert abs(m["bulk_compression_mean"]) < 0.03, m["bulk_compression_mean"]


@pytest.mark.parametrize("method", ["young_laplace", "csf"])
def test_cube_relaxes_without_blowing_up(tmp_path, method):
    sigma, L, res = 0.01, 1e-3, 8
    s = run_case(CUBE, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": res, "method": method,
                                                              "end_time": 0.01})
    sound(s, tmp_path)
    m = s["metrics"]
    assert m["liquid_particles"] == res ** 3 and m["ejected"] == 0
    r_eq = m["r_eq"]
    released = sigma * (6 * L * L - 4 * math.pi * r_eq ** 2)      # surface energy to release
    assert m["kinetic_max_J"] < released
    assert m["farthest_over_req"] < m["farthest_start"]           # the corners came in
    assert m["mirror_asymmetry_over_dx"] < 1e-6 and m["centre_drift_over_dx"] < 1e-6


def test_coalescence_neck_stays_sound(tmp_path):
    sigma, r0 = 0.01, 1e-3
    s = run_case(CUBE, MPI.COMM_SELF, out=str(tmp_path), sets={"drops": 2, "resolution": 5,
                                                              "end_time": 0.02})
    sound(s, tmp_path)
    m = s["metrics"]
    assert m["ejected"] == 0
    released = sigma * (2 * 4 * math.pi * r0 ** 2 - 4 * math.pi * m["r_eq"] ** 2)
    assert m["kinetic_max_J"] < released
    assert m["farthest_over_req"] < m["farthest_start"]           # the drops merged inwards
    assert m["mirror_asymmetry_over_dx"] < 1e-6 and m["centre_drift_over_dx"] < 1e-6


def test_plateau_rayleigh_through_tear_off(tmp_path):
    """r0/dx = 5 through t = 4.5 t_c: the thread tears (measured at 3.41 t_c) and the run
    goes on with two drops."""
    L, sigma, rho, u0 = 0.0105, 0.022, 1000.0, 0.171
    r0 = 0.1 * L
    s = run_case(JET, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": 5,
                                                             "end_time_over_tc": 4.5})
    sound(s, tmp_path)
    m = s["metrics"]
    assert m["torn"] == 1 and 2.0 < m["tear_off_t_over_tc"] < 4.5
    assert m["ejected_radially"] == 0
    ke0 = 0.5 * rho * math.pi * r0 ** 2 * L * u0 ** 2 / 2           # <u_x^2> = u0^2 / 2
    assert m["kinetic_max_J"] < ke0 + sigma * 2 * math.pi * r0 * L
    assert m["centre_drift_yz_over_dx"] < 1e-3
