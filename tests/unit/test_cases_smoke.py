"""Every case file under cases/ runs a few steps and writes its summary.

The list is globbed at collection time (``cases/**/*.py``), so a new case file is picked up
without touching this test.  Files whose name starts with ``_`` (``__init__.py``, shared
helpers) are not case files and are skipped.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CASES = sorted(p for p in (REPO / "cases").glob("**/*.py") if not p.name.startswith("_"))

ENV = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
ENV["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [os.environ.get("PYTHONPATH")] if p])

STEPS = 3


def test_cases_are_found():
    # an empty glob would leave the parametrized test below with nothing to check
    assert REPO / "cases" / "validation" / "heat_cube.py" in CASES


@pytest.mark.parametrize("case", CASES, ids=[str(p.relative_to(REPO / "cases")) for p in CASES])
def test_case_smoke(case, tmp_path):
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "parsph", str(case), "--max-steps", str(STEPS),
                          "--quiet", "--out", str(out)], cwd=tmp_path, env=ENV,
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, f"{case}: exit status {res.returncode}\n{res.stderr}\n{res.stdout}"
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    # --max-steps is a cap: a case may reach its end time sooner, but it must make a step
    assert 1 <= s["steps"] <= STEPS
    assert s["particles"] > 0 and s["sim_time"] > 0
    assert (out / "checkpoints" / "latest.h5").exists()
    assert "results" not in os.listdir(tmp_path)  # everything went to --out
