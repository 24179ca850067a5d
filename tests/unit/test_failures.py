"""A run that goes wrong stops with exit status 1 and says why; it never continues silently."""
import subprocess
import sys

from tests.helpers import HEAT_CUBE, ROOT


def test_non_finite_temperature_stops_the_run(tmp_path):
    # a fixed time step 1e6 times above the thermal limit of Eq. 4.66: explicit Euler overflows
    out = tmp_path / "bad"
    res = subprocess.run([sys.executable, "-m", "parsph", str(HEAT_CUBE), "--out", str(out),
                          "--set", "dx=0.125", "--set", "dt=1000.0", "--set", "end_time=1e9",
                          "--max-steps", "500", "--quiet"], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 1, res.stdout + res.stderr
    text = res.stdout + res.stderr + (out / "run.log").read_text()
    assert "field 'T' is not finite" in text
    assert not (out / "summary.json").exists()  # no summary pretends the run completed
