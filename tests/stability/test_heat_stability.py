"""Hard case for heat conduction: jumps in temperature and conductivity at sharp corners.

See ``tests/cases/heat_contrast.py``: a hot cube with k = 1000 inside a cold block with k = 1,
free (insulated) outer surfaces.  The run must not blow up: temperatures stay finite and within
the initial bounds (discrete maximum principle of explicit Euler at this time step), and the
insulated block keeps its heat to round-off (the pair terms are antisymmetric).
"""
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

CASE = ROOT / "tests" / "cases" / "heat_contrast.py"


def test_contrast_corner_stays_bounded_and_conservative(tmp_path):
    s0 = run_case(CASE, MPI.COMM_SELF, out=str(tmp_path / "a"), max_steps=0)
    s = run_case(CASE, MPI.COMM_SELF, out=str(tmp_path / "b"), max_steps=200)
    assert s["steps"] == 200
    m = s["metrics"]
    assert np.isfinite(m["T_min"]) and np.isfinite(m["T_max"])
    # maximum principle: dt * sum of coefficients = 0.93 < 1 at cfl 0.25, h = 1.2 dx; 1e-12
    # allows round-off only
    assert m["T_min"] >= -1e-12 and m["T_max"] <= 1.0 + 1e-12
    # heat actually moved (the check is not vacuous): the hot cube has cooled
    assert m["T_max"] < 0.999
    # 200 steps of round-off in a sum of 4096 terms
    assert m["heat"] == pytest.approx(s0["metrics"]["heat"], rel=1e-11)

