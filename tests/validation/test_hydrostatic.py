"""Hydrostatic column (cases/validation/hydrostatic.py): pressure against rho g (H - z), and how
close to rest the column stays.

What the thesis's scheme (Eqs. 4.35, 4.48, 4.49, 4.68) gives here at dx = H/10, measured over
1 s of simulated time: a pressure error of 9.7 % (the zero-pressure level of the free-surface
rows sits about 0.8 dx above the top layer, and the conservative gradient of Eq. 4.35 carries
the lattice bias), spurious speeds of 1.5 % of sqrt(g H), a rise of the free surface of 0.38 dx
and a wall approach of 0.09 dx.  The column is not at rest: see docs/flow.md.  The bounds
below are those measurements with a margin of about a third, so that a regression shows.
"""
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

HYDRO = ROOT / "cases" / "validation" / "hydrostatic.py"


def test_hydrostatic_column_bounds(tmp_path):
    s = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "h"), sets={"dx": 0.05, "end_time": 1.0})
    m = s["metrics"]
    assert m["p_l2_error"] < 0.13
    assert m["max_speed_over_sqrt_gH"] < 0.03
    assert m["wall_penetration_over_dx"] < 0.15
    assert m["surface_rise_over_dx"] < 0.55
    st = s["terms"]["flow"]
    assert st["retries"] == 0 and st["solves"] == s["steps"]
    # BoomerAMG: a handful of BiCGSTAB iterations per solve at this size
    assert st["iterations_max"] <= 20
