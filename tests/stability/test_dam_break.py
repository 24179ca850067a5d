"""Hard case for flow: a dam-break collapse in a closed box (tests/cases/dam_break.py).

The free surface meets the wall corners, the front runs along the floor and splashes against
the far wall (it reaches it at about t = 0.4 s).  Over 0.6 s the run must stay sound: every
pressure solve converged without retries, no NaN, no liquid particle lost, speeds below twice
the free-fall speed from the initial height, and no liquid particle past the first wall
particle layer.  The last of these does not hold yet (issue 3 is open): a few particles of the
free surface next to the side walls of this narrow channel (four particles across) slip up to
one spacing into the wall; the test records it as an expected failure, strict, so that a fix
shows.
"""
import math

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

CASE = ROOT / "tests" / "cases" / "dam_break.py"


@pytest.fixture(scope="module")
def dam_break(tmp_path_factory):
    return run_case(CASE, MPI.COMM_SELF, out=str(tmp_path_factory.mktemp("db")))


def test_dam_break_stays_sound(dam_break):
    s = dam_break
    m = s["metrics"]
    st = s["terms"]["flow"]
    assert st["retries"] == 0 and st["solves"] == s["steps"]
    assert all(np.isfinite(v) for v in m.values())
    assert m["liquid_particles"] == 256          # none lost through migration or walls
    assert m["front_x"] > 0.9                    # the collapse happened: the front hit the far wall
    assert m["max_speed"] < 2 * math.sqrt(2 * 9.81 * 0.4)
    assert m["min_z"] > -0.5 * 0.05              # nothing sank into the floor


@pytest.mark.xfail(strict=True, reason="issue 3: free-surface particles slip into the side walls")
def test_dam_break_no_wall_penetration(dam_break):
    assert dam_break["metrics"]["liquid_outside_tank"] == 0
