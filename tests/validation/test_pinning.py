"""Pinning at an edge (cases/validation/pinning.py, thesis Sec. 6.2.3.5) at the smallest
resolution: a drop pushed towards an edge where the substrate bends down by psi = 22.5 degrees
passes it, as the thesis's does (Gibbs: the contact line passes once its angle reaches
Theta_inf + psi = 97.5 degrees).

r0/dx = 6 (456 liquid particles), the body force switched on at 30 ms (the case's default of
50 ms is the thesis's; this drop's centre moves by 0.03 r0 in its first 30 ms) and the run to
70 ms: 103 s on one rank with another run on the second core, against 147 s for the 50 + 40 ms
run it replaces.  Measured: the centre of mass crosses the edge at 57 ms and is 0.99 r0 beyond
it at 70 ms, with 75 % of the liquid more than h down the second plane (0.99 r0 and 76 %,
40 ms after the switch, with the 50 ms settle too).  At this resolution the drop's front
reaches the edge while it settles (the wetting model spreads the coarse drop beyond its
75-degree cap), so only the outcome is checked.  docs/validation.md has r0/dx = 8 and 12 for
all four angles.

The second test pushes the same drop at a 90-degree edge (Gibbs: Theta_inf + psi = 165) with
two thirds of the thesis's force, on the same schedule.  With the solid normal n^sf of
Eqs. 6.36-6.43 taken from Eq. 6.33 at the liquid particle (``solid_normals="raw"``, as the
thesis's symbols read) the edge holds it; with the smoothed 6.34 (the default) the liquid ran
down the face (tests/unit/test_solid_normals.py has the two normals at an edge).
"""
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT, pc_reuse  # noqa: F401 (a fixture)

CASE = ROOT / "cases" / "validation" / "pinning.py"


def test_drop_passes_a_shallow_edge(tmp_path, pc_reuse):
    s = run_case(CASE, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"psi": 22.5, "resolution": 6.0, "settle": 0.03, "end_time": 0.07,
                       "samples": 14})
    assert s["status"] == "completed" and s["terms"]["flow"]["retries"] == 0
    m = s["metrics"]
    assert s["errors"]["outcome"] == 0.0 and m["passed"] == 1
    # the bulk of the drop is over the edge, not a bulge: measured 0.99 r0 and 76 %
    assert m["centre_beyond_edge_over_r0"] > 0.5
    assert m["liquid_beyond_edge_share"] > 0.5
    # kinetic energy below the work the body force can have done: |f_g| = 10.6 m/s^2 on
    # m = 2.1e-6 kg over the centre's path, under 3 r0 in 40 ms (2.2 r0 measured), 6.7e-8 J;
    # measured 1.3e-8 J
    assert m["kinetic_max_J"] < 6.7e-8
    # the wedge at the edge (the case's edge_angle, read to within 15 degrees on a lattice):
    # Gibbs lets the line pass at Theta_inf + psi = 97.5, and the liquid that passed lies along
    # the second plane's face, at 180 + psi = 202.5.  Measured 145.1 before the first liquid
    # was h down the plane, 204.4 at most.
    assert m["gibbs_angle_deg"] == 97.5
    assert m["edge_angle_before_passage_deg"] > 97.5 - 15.0, m
    assert 202.5 - 15.0 < m["edge_angle_max_deg"] < 202.5 + 10.0, m


def test_drop_held_at_a_right_angle_edge(tmp_path, pc_reuse):
    """psi = 90, f_g = (5, 0, -5) m/s^2 from 30 ms, to 70 ms (153 s with three runs on two
    cores).  Measured at 70 ms: centre 0.55 r0 before the edge, 0.4 % of the liquid more than
    h down the face; with ``solid_normals="smoothed"`` 0.33 r0 and 11.8 %.  The bounds lie
    between the two."""
    s = run_case(CASE, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"psi": 90.0, "resolution": 6.0, "accel": 5.0, "settle": 0.03,
                       "end_time": 0.07, "samples": 14, "solid_normals": "raw"})
    assert s["status"] == "completed" and s["terms"]["flow"]["retries"] == 0
    m = s["metrics"]
    assert s["errors"]["outcome"] == 0.0 and m["passed"] == 0
    assert m["liquid_beyond_edge_share"] < 0.05, m
    assert m["centre_beyond_edge_over_r0"] < -0.4, m
