"""Hard cases for ``wetting`` (cases/validation/sessile_drop.py) at r0/dx = 6 with the
``concave_guard`` (CSF: no concave curvature where S_a < S_flat): a thin film (Theta_inf = 15
degrees, the wetting branch; its equilibrium height 0.28 r0 is below the kernel radius
r_max = 0.83 r0, the case the 0.995 guard of Sec. 6.2.1.1 is for) to 30 ms (20 ms with the
boundary pressure), and a non-wetting drop (150 degrees, the branch of Sec. 6.2.1.2 where the
thesis reports its largest error) to 20 ms (about 75 steps, 4-5 capillary-wave periods of the
drop's support); the 150-degree drop with the body force also with
``nonwetting_normals="all"``, and both with the body force also with the free-surface rows'
margin ``free_surface_hysteresis=0.02`` (off by default) and with the stabilised stress form
(``viscosity="stress"``, ``stress_stabilisation=0.1``: the stress form's wall image at a
moving contact line).

They must stay sound: every pressure solve converged without a retry, no NaN, no particle
lost or ejected (none farther from the drop's axis and the wall than the equilibrium base
radius plus 2 r_max, and none detached: without the guard the film's rim sheds single
particles upwards from about 20 ms on, 16 by 30 ms, while the farthest of them is still
within that distance), the kinetic energy a small fraction of the surface energy scale
sigma pi r0^2 (3.1e-8 J), the liquid's volume kept (the particle count, and the Shepard sum
of the particles with full support within 2 % of the lattice value).
At r0/dx = 6 no particle of the 150-degree drop has full support, so its volume check is
the particle count alone.  Both run with CSF's body force (the thesis) and with its normal
part as the boundary pressure (``csf_force="boundary"``).  Measured (2-core VM, nothing else
running, one rank): 15 degrees 45 s (body, 30 ms, 112 steps) and 30 s (boundary, 20 ms),
150 degrees 13-15 s; with ``solid_normals="raw"`` 38 s and 11 s; with held rows 23 s and 7 s
(2026-12-22, also one rank); with the stabilised stress form 41 s and 14 s (2026-12-25, one
rank, beside other runs); see the comments at the asserts.
"""
import csv
import math

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT, pc_reuse  # noqa: F401 (a fixture)

CASE = ROOT / "cases" / "validation" / "sessile_drop.py"


SURFACE_ENERGY = 0.01 * math.pi * 1e-3 ** 2      # sigma pi r0^2 [J]


@pytest.mark.parametrize("angle, force, normals, solid, held, stress", [
    (15.0, "body", "liquid", "smoothed", 0.0, None),
    (150.0, "body", "liquid", "smoothed", 0.0, None),
    (150.0, "body", "all", "smoothed", 0.0, None),
    (15.0, "boundary", "liquid", "smoothed", 0.0, None),
    (150.0, "boundary", "liquid", "smoothed", 0.0, None),
    (15.0, "body", "liquid", "raw", 0.0, None), (150.0, "body", "liquid", "raw", 0.0, None),
    (15.0, "body", "liquid", "smoothed", 0.02, None),
    (150.0, "body", "liquid", "smoothed", 0.02, None),
    (15.0, "body", "liquid", "smoothed", 0.0, 0.1),
    (150.0, "body", "liquid", "smoothed", 0.0, 0.1)])
def test_wetting_stays_sound(tmp_path, angle, force, normals, solid, held, stress, pc_reuse):
    """``force``: ``csf_force``, the thesis's body force or its normal part as the boundary
    pressure p_o (docs/surface_tension.md, "CSF as a boundary pressure"); ``normals``:
    ``nonwetting_normals`` (docs/wetting.md, "The base of a non-wetting drop"); ``solid``:
    ``solid_normals`` (docs/wetting.md, "The solid normal at an edge"); ``held``:
    ``free_surface_hysteresis`` (docs/flow.md, "Hysteresis of the free-surface rows"), whose
    held rows keep p_o on particles that would have become bulk rows; ``stress``: None for
    the case's viscosity (4.38), or the weight of ``stress_stabilisation`` with
    ``viscosity="stress"`` (the stress form at the walls' odd image, docs/flow.md)."""
    out = tmp_path / f"w{int(angle)}"
    end = 0.03 if angle < 90 and force == "body" else 0.02
    s = run_case(CASE, MPI.COMM_SELF, out=str(out),
                 sets={"contact_angle": angle, "r0_over_dx": 6.0, "end_time": end,
                       "samples": 10, "csf_force": force, "concave_guard": True,
                       "nonwetting_normals": normals, "solid_normals": solid,
                       "free_surface_hysteresis": held,
                       **({} if stress is None else {"viscosity": "stress",
                                                     "stress_stabilisation": stress})})
    m, st = s["metrics"], s["terms"]["flow"]
    assert s["status"] == "completed" and s["sim_time"] == pytest.approx(end)
    assert st["retries"] == 0 and st["solves"] == s["steps"]
    with open(out / "flow_steps.csv") as f:
        reasons = [float(row["converged_reason"]) for row in csv.DictReader(f)]
    assert len(reasons) == s["steps"] and min(reasons) > 0       # KSP converged every step
    assert all(v is not None and np.isfinite(v) for v in m.values())   # no NaN anywhere
    assert m["liquid_particles"] == 456 == s["particles_by_species"]["liquid"]   # none lost
    bound = m["B_exact_over_r0"] + 2 * 5 / 6.0                   # B + 2 r_max, in r0
    assert m["farthest_over_r0"] < bound   # measured 1.34 (15), 1.01 (150), 0.94 (150, all);
    # raw solid normals 1.30 (15), 1.01 (150); held rows 1.30 (15), 1.01 (150); the
    # stabilised stress form 1.12 (15), 0.98 (150)
    # no particle has left the liquid: without the concave guard the 15-degree film's rim
    # sheds single particles upwards from about 20 ms on (this run without it: 16 at 30 ms,
    # its farthest particle 2.0 r0, within the bound above; docs/wetting.md)
    assert m["detached_particles"] == 0
    if angle < 90:
        assert s["terms"]["csf"]["guarded_max"] > 0       # the guard acted on the film
    # measured 1.2 % and 1.5 % (boundary 1.2, 2.2; 150 with the normals from all: 1.7; raw
    # solid normals 1.1 and 1.6; held rows 1.1 and 1.6; the stress form stabilised with
    # s = 0.1: 0.6 and 3.3, while without the stabiliser the 150-degree drop reaches 5.5 %)
    assert m["E_kin_max"] < 0.05 * SURFACE_ENERGY
    if force == "boundary" and angle == 150.0:
        # strict expected failure: with the boundary pressure the small non-wetting ball
        # compacts until some of its particles have full support, 9.8 % above the lattice's
        # Shepard sum (docs/surface_tension.md); a fix makes this report
        assert abs(m["bulk_compression_mean"]) >= 0.02, "no longer compacts: make it plain"
        pytest.xfail("CSF boundary pressure: the 150-degree ball compacts")
    # measured 0.016 (15), none full (150); boundary 0.0025 (15); raw solid normals 0.014 (15);
    # held rows 0.012 (15); the stabilised stress form 0.0069 (15)
    assert abs(m["bulk_compression_mean"]) < 0.02
    assert s["terms"]["wetting"]["contact_line_max"] > 0
