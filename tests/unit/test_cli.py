"""The command line: --help, info, --set, --end-time / --max-steps and the results contract.

Everything runs ``python -m parsph`` in a subprocess from a fresh working directory, on the
validation case ``cases/validation/heat_cube.py``; real runs use ``--set dx=0.125`` (a 8^3
cube) so that they take about a second.
"""
import importlib.util
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import pytest

REPO = Path(__file__).resolve().parents[2]
CASE = REPO / "cases" / "validation" / "heat_cube.py"

ENV = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
ENV["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [os.environ.get("PYTHONPATH")] if p])

SMALL = ["--set", "dx=0.125"]


def run_parsph(args, cwd, timeout=120):
    return subprocess.run([sys.executable, "-m", "parsph", *map(str, args)], cwd=cwd, env=ENV,
                          capture_output=True, text=True, timeout=timeout)


def case_parameters():
    spec = importlib.util.spec_from_file_location("heat_cube_for_test", CASE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return dict(mod.PARAMETERS)


def expected_counts(dx):
    """The lattice heat_cube must generate: an n^3 cube (n = L/dx) inside ceil(2 h/dx) wall
    layers (the kernel support r_max = 2 h, so every interior particle has full support)."""
    p = case_parameters()
    n = round(p["L"] / dx)
    assert abs(n * dx - p["L"]) < 1e-9 * p["L"], "test needs dx to divide L"
    layers = math.ceil(2.0 * p["h_over_dx"] - 1e-9)
    solid = n ** 3
    wall = (n + 2 * layers) ** 3 - solid
    return solid, wall


def listing(d):
    return sorted(str(p.relative_to(d)) for p in Path(d).rglob("*"))


# --------------------------------------------------------------------------- --help
@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_help(flag, tmp_path):
    res = run_parsph([flag], cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    text = res.stdout
    # the three commands
    assert "python -m parsph CASE.py" in text
    assert "python -m parsph info CASE.py" in text
    assert "python -m parsph study CASE.py" in text
    # exit statuses, each with its meaning
    assert re.search(r"0 done", text) and re.search(r"1 failure", text)
    assert re.search(r"2 bad input", text) and re.search(r"143 stopped by SIGTERM", text)
    # PETSc options: how they are passed and that they win over the case's defaults
    assert "PETSc" in text and "-ppe_ksp_type" in text and "win over" in text
    # and the options themselves
    for opt in ("--out", "--set", "--end-time", "--max-steps", "--restart", "--quiet"):
        assert opt in text, opt
    assert listing(tmp_path) == []


# --------------------------------------------------------------------------- info
def _info(tmp_path, *extra):
    out = tmp_path / "out"
    res = run_parsph(["info", CASE, "--out", out, *extra], cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert listing(tmp_path) == []  # info writes nothing: no --out folder, no results/
    return res.stdout


def _species(text):
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^\s+(solid|wall|liquid)\s+(\d+)$", text, re.M)}


def test_info_default(tmp_path):
    text = _info(tmp_path)
    p = case_parameters()
    solid, wall = expected_counts(p["dx"])
    assert _species(text) == {"solid": solid, "wall": wall}
    assert re.search(rf"^\s+particles = {solid + wall}$", text, re.M), text
    assert re.search(r"physics = heat$", text, re.M), text
    dx, h = p["dx"], p["h_over_dx"] * p["dx"]
    m = re.search(r"dx = (\S+), h = (\S+) ", text)
    assert m, text
    assert float(m.group(1)) == pytest.approx(dx, rel=1e-5)
    assert float(m.group(2)) == pytest.approx(h, rel=1e-5)
    # memory: at least the field storage itself (bytes/particle times particles)
    m = re.search(r"\((\d+) bytes/particle\)", text)
    mem = re.search(r"estimated memory = ([\d.]+) MiB in all \(([\d.]+) MiB per rank on 1 rank\)", text)
    assert m and mem, text
    assert float(mem.group(1)) * 2 ** 20 >= int(m.group(1)) * (solid + wall)
    # the output plan: ParaView outputs with the case's cadence, checkpoints
    n_out = math.floor(p["end_time"] / (p["end_time"] / 3) + 1e-9) + 1
    assert re.search(rf"output: every .* \({n_out} outputs\), fields x, T", text), text
    assert re.search(r"checkpoints: .*at the end", text), text


def test_info_ranks_splits_memory(tmp_path):
    text = _info(tmp_path, "--ranks", "4")
    mem = re.search(r"estimated memory = ([\d.]+) MiB in all \(([\d.]+) MiB per rank on 4 ranks\)", text)
    assert mem, text
    assert float(mem.group(2)) == pytest.approx(float(mem.group(1)) / 4, abs=0.06)


def test_info_set_dx(tmp_path):
    text = _info(tmp_path, "--set", "dx=0.0625")
    solid, wall = expected_counts(0.0625)
    assert (solid, wall) == (16 ** 3, 22 ** 3 - 16 ** 3)  # 16^3 cube, 3 wall layers each side
    assert _species(text) == {"solid": solid, "wall": wall}
    assert re.search(rf"^\s+particles = {solid + wall}$", text, re.M), text
    assert re.search(r"dx = 0\.0625, h = 0\.075 ", text), text


def test_petsc_options_accepted_long_options_refused(tmp_path):
    """Single-dash arguments go to PETSc; an unknown --option is bad input."""
    text = _info(tmp_path, "-ppe_ksp_type", "cg", "-ppe_ksp_rtol", "1e-9", "-log_view")
    assert "particles =" in text
    res = run_parsph(["info", CASE, "--bogus"], cwd=tmp_path)
    assert res.returncode == 2
    assert "--bogus" in res.stderr and res.stdout == ""


# --------------------------------------------------------------------------- real runs
@pytest.fixture(scope="module")
def end_time_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_run")
    out = d / "results"
    res = run_parsph([CASE, *SMALL, "--end-time", "0.005", "--out", out, "--quiet"], cwd=d)
    assert res.returncode == 0, res.stderr + res.stdout
    return d, out, json.loads((out / "summary.json").read_text())


def test_end_time_is_honoured(end_time_run):
    _, _, s = end_time_run
    assert s["status"] == "completed"
    assert s["sim_time"] == pytest.approx(0.005, rel=1e-12)  # the last step is cut to land on it
    # dt = cfl rho cp dx^2 / k = 0.25 * 0.125^2 = 0.0039: two steps, the case's own 0.03 would need 8
    assert s["steps"] == 2


def test_max_steps_is_honoured(tmp_path):
    out = tmp_path / "results"
    # no output falls inside the first three steps (steps are clipped to land on output times)
    res = run_parsph([CASE, *SMALL, "--max-steps", "3", "--set", "output_every=1.0", "--out", out,
                      "--quiet"], cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout == ""  # --quiet: no progress lines
    s = json.loads((out / "summary.json").read_text())
    assert s["steps"] == 3 and s["steps_this_run"] == 3
    assert 0 < s["sim_time"] < case_parameters()["end_time"]  # stopped by the step count
    assert s["sim_time"] == pytest.approx(3 * s["dt_last"], rel=1e-9)  # constant dt here


def test_summary_contract(end_time_run):
    _, out, s = end_time_run
    for key in ("case", "ranks", "particles", "steps", "sim_time", "wall_time_s", "physics",
                "metrics", "reference", "errors"):
        assert key in s, key
    solid, wall = expected_counts(0.125)
    assert s["case"] == "heat_cube" and s["ranks"] == 1 and s["physics"] == ["heat"]
    assert s["particles"] == solid + wall
    assert s["particles_by_species"] == {"solid": solid, "wall": wall}
    assert s["wall_time_s"] > 0
    assert s["dx"] == 0.125 and s["h"] == pytest.approx(0.125 * case_parameters()["h_over_dx"])
    assert isinstance(s["reference"], str) and s["reference"]
    assert set(s["metrics"]) >= {"peak_T", "l2_error"}
    assert set(s["errors"]) == {"peak_T", "l2"}
    # the errors of a two-step run are small but real numbers, not placeholders
    for v in s["errors"].values():
        assert isinstance(v, float) and 0 <= v < 1


def test_run_log(end_time_run):
    _, out, _ = end_time_run
    log = (out / "run.log").read_text()
    assert "case heat_cube" in log and "summary:" in log


def test_xdmf_references_existing_h5_with_stated_sizes(end_time_run):
    _, out, s = end_time_run
    root = ET.parse(out / "particles.xdmf").getroot()
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    assert len(grids) >= 2  # the initial state and the last one at least
    times = [float(g.find("Time").get("Value")) for g in grids]
    assert times[0] == 0.0 and times[-1] == pytest.approx(s["sim_time"], rel=1e-12)
    assert times == sorted(times)
    checked = 0
    for g in grids:
        n = int(g.find("Topology").get("NumberOfElements"))
        assert n == s["particles"]
        for item in g.iter("DataItem"):
            fname, _, dset = item.text.strip().partition(":/")
            assert re.fullmatch(r"particles_\d+\.h5", fname), fname
            path = out / fname
            assert path.is_file(), path
            dims = tuple(int(v) for v in item.get("Dimensions").split())
            with h5py.File(path, "r") as f:
                assert dset in f, (fname, dset)
                assert f[dset].shape == dims, (fname, dset, f[dset].shape, dims)
                assert f[dset].dtype.itemsize == int(item.get("Precision"))
            checked += 1
    assert checked >= 2 * len(grids)  # x and T in every output


def test_checkpoint_latest(end_time_run):
    _, out, s = end_time_run
    latest = out / "checkpoints" / "latest.h5"
    assert latest.exists()
    with h5py.File(latest, "r") as f:
        assert json.loads(f.attrs["kind"]) == "checkpoint"
        assert json.loads(f.attrs["step"]) == s["steps"]
        assert json.loads(f.attrs["t"]) == s["sim_time"]
        assert f["x"].shape == (s["particles"], 3)
