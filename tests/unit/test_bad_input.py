"""Bad input stops before the first step: exit status 2, one message, nothing written.

Each bad case is the small good case below with exactly one thing broken, so that a case that
passes for the wrong reason (a broken template) is caught by ``test_good_case_is_accepted``.
Every run goes through the real command line (``python -m parsph`` in a subprocess) with
``--out`` pointing to a folder that does not exist yet and the working directory in a fresh
folder (so the default ``results/<case>`` would show up there too).
"""
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import pytest

REPO = Path(__file__).resolve().parents[2]

ENV = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
ENV["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [os.environ.get("PYTHONPATH")] if p])

# The good case (modelled on cases/validation/heat_cube.py, L = 1, dx = 1/8); each {slot} is
# one thing a bad case replaces.
TEMPLATE = '''\
import math

import numpy as np

from parsph import Box, Scene, materials

PARAMETERS = dict(L=1.0, dx=1.0 / 8, h_over_dx=1.2, T0=1.0, end_time=0.01, cfl=0.25)


def build(p):
    L = p.L
    n_wall = math.ceil(2.0 * p.h_over_dx - 1e-9)
    w = n_wall * p.dx
    unit = materials.Constant("unit", {props})
    scene = Scene("bad_input", physics={physics}, dx={dx}, h_over_dx=p.h_over_dx, cfl=p.cfl,
                  end_time=p.end_time, domain={domain})
    cube = Box((0, 0, 0), (L, L, L))
    scene.add("body", cube, species="solid", material=unit,
              T=lambda x: p.T0 * np.prod(np.sin(math.pi * x / L), axis=1){extra_initial})
    scene.add("walls", {walls}, species="wall", material=unit, T=0.0)
    return scene
'''

GOOD = dict(
    props="rho=1.0, cp=1.0, k=1.0",
    physics='["heat"]',
    dx="p.dx",
    domain="((-w, -w, -w), (L + w, L + w, L + w))",
    extra_initial="",
    walls="Box((-w, -w, -w), (L + w, L + w, L + w)) - cube",
)


def case_text(**change):
    unknown = set(change) - set(GOOD)
    assert not unknown, f"test bug: no template slot {unknown}"
    return TEMPLATE.format(**dict(GOOD, **change))


def write_case(dirpath, **change):
    path = Path(dirpath) / "case.py"
    path.write_text(case_text(**change))
    return path


def run_parsph(args, cwd, timeout=60):
    return subprocess.run([sys.executable, "-m", "parsph", *map(str, args)], cwd=cwd, env=ENV,
                          capture_output=True, text=True, timeout=timeout)


# --------------------------------------------------------------------------- the cases
# id -> (template change, extra command-line arguments, words the one message must hold).
# "{ckpt:NAME}" in the arguments is replaced by a restart file the fixture below provides.
BAD = {
    "unknown physics": (dict(physics='["heat", "magnetism"]'), [], ["physics", "magnetism", "heat"]),
    "material without k": (dict(props="rho=1.0, cp=1.0"), [],
                           ["material 'unit'", "property 'k'", "physics 'heat'"]),
    "material without rho": (dict(props="cp=1.0, k=1.0"), [], ["material 'unit'", "property 'rho'"]),
    "dx = 0 in the case": (dict(dx="0.0"), [], ["dx", "> 0"]),
    "dx < 0 by --set": ({}, ["--set", "dx=-0.125"], ["dx", "> 0", "-0.125"]),
    "particles outside the domain": (dict(domain="((-w, -w, -w), (L, L, L))"), [],
                                     ["block 'walls'", "inside the domain", "outside"]),
    "overlapping blocks": (dict(walls="Box((-w, -w, -w), (L + w, L + w, L + w))"), [],
                           ["blocks 'body' and 'walls'", "do not overlap"]),
    "initial value of an unknown field": (dict(extra_initial=", u=0.0"), [],
                                          ["block 'body'.u", "field of the declared physics", "T"]),
    "restart: missing file": ({}, ["--restart", "{ckpt:missing}"], ["--restart", "checkpoint", "nothere.h5"]),
    "restart: garbage file": ({}, ["--restart", "{ckpt:garbage}"], ["--restart", "checkpoint", "garbage.h5"]),
    "restart: foreign HDF5 file": ({}, ["--restart", "{ckpt:foreign}"],
                                   ["--restart", "parsph checkpoint", "foreign.h5"]),
    "restart: output snapshot": ({}, ["--restart", "{ckpt:snapshot}"], ["--restart", "not an output snapshot"]),
    "restart: another case's checkpoint": ({}, ["--restart", "{ckpt:other_case}"],
                                           ["--restart", "case 'bad_input'", "case 'some_other_case'"]),
    "restart: checkpoint without T": ({}, ["--restart", "{ckpt:no_T}"], ["--restart", "without ['T']"]),
    "restart: results folder without checkpoints": ({}, ["--restart", "{ckpt:empty_dir}"],
                                                    ["--restart", "latest.h5"]),
    "--set unknown name": ({}, ["--set", "bogus=1"], ["--set bogus", "a parameter of this case", "dx"]),
    "--set without =": ({}, ["--set", "dx"], ["--set", "NAME=VALUE"]),
    "--set parameter of wrong type": ({}, ["--set", "dx=fine"], ["--set dx", "type float", "fine"]),
    "--set setting of wrong type": ({}, ["--set", "checkpoint_every=often"],
                                    ["--set checkpoint_every", "type int"]),
    # the scene's settings that default to None must still be typed (they used to take any text)
    "--set max_steps not an int": ({}, ["--set", "max_steps=2.5"], ["--set max_steps", "type int"]),
    "--set dt not a number": ({}, ["--set", "dt=small"], ["--set dt", "type float"]),
    # a negative output interval used to loop for ever in the first output
    "--set output_every < 0": ({}, ["--set", "output_every=-0.01"], ["output_every", ">= 0"]),
    "--set checkpoint_keep 0": ({}, ["--set", "checkpoint_keep=0"], ["checkpoint_keep", ">= 1"]),
    "--set checkpoint_wall < 0": ({}, ["--set", "checkpoint_wall=-5.0"], ["checkpoint_wall", ">= 0"]),
    "restart with another dx": ({}, ["--set", "dx=0.0625", "--restart", "{ckpt:real}"],
                                ["--restart", "dx = 0.0625", "dx = 0.125"]),
    "unknown --long-option": ({}, ["--bogus"], ["--bogus", "known options"]),
    "unknown --long-option=value": ({}, ["--bogus=3"], ["--bogus=3", "known options"]),
    "stray positional argument": ({}, ["extra.py"], ["command line", "one case file", "extra.py"]),
    "--end-time 0": ({}, ["--end-time", "0"], ["--end-time", "> 0"]),
    "--max-steps < 0": ({}, ["--max-steps", "-1"], ["--max-steps", ">= 0"]),
    "missing case file": ({}, ["{case:missing}"], ["case", "readable case file", "nosuchcase.py"]),
}


@pytest.fixture(scope="module")
def restart_files(tmp_path_factory):
    """Restart files: real ones from a two-step run of the good case, and broken ones."""
    d = tmp_path_factory.mktemp("restart")
    write_case(d)
    res = run_parsph(["case.py", "--out", "run", "--max-steps", "2", "--quiet"], cwd=d)
    assert res.returncode == 0, res.stderr  # the good case must run, else nothing below means anything
    real = d / "run" / "checkpoints" / "latest.h5"
    files = {"real": real, "missing": d / "nothere.h5", "garbage": d / "garbage.h5",
             "foreign": d / "foreign.h5", "snapshot": d / "run" / "particles_000000.h5",
             "other_case": d / "other_case.h5", "no_T": d / "no_T.h5", "empty_dir": d / "empty_results"}
    files["garbage"].write_bytes(b"this is not HDF5\n" * 64)
    with h5py.File(files["foreign"], "w") as f:  # valid HDF5, but not written by parsph
        f["x"] = [[0.0, 0.0, 0.0]]
        f.attrs["kind"] = "checkpoint"
    shutil.copy(real, files["other_case"])
    with h5py.File(files["other_case"], "r+") as f:
        f.attrs["case"] = json.dumps("some_other_case")
    shutil.copy(real, files["no_T"])
    with h5py.File(files["no_T"], "r+") as f:
        del f["T"]
    files["empty_dir"].mkdir()
    return files


def _expand(args, tmp_path, files):
    out = []
    for a in args:
        if a.startswith("{ckpt:"):
            a = str(files[a[6:-1]])
        elif a == "{case:missing}":
            a = str(tmp_path / "nosuchcase.py")
        out.append(a)
    return out


def test_good_case_is_accepted(tmp_path, restart_files):
    """The template itself is good input (so every bad case below fails for its one change),
    also with a real checkpoint of its own to restart from."""
    write_case(tmp_path)
    out = tmp_path / "out"
    res = run_parsph(["info", "case.py", "--out", out, "--restart", restart_files["real"]], cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "particles = 2744" in res.stdout  # (8 + 2*3)^3 lattice points: cube and 3 wall layers
    assert res.stderr == ""
    assert not out.exists()  # info writes nothing


def _run_bad(name, d, files):
    change, extra, _ = BAD[name]
    case = write_case(d, **change)
    out = d / "out" / "nested"
    extra = _expand(extra, d, files)
    first = [] if extra[:1] and extra[0].endswith("nosuchcase.py") else [case.name]
    # the case's own arguments come last, so that they win over the defaults in front
    res = run_parsph(first + ["--out", out, "--max-steps", "3"] + extra, cwd=d)
    return res, out


@pytest.fixture(scope="module")
def bad_runs(tmp_path_factory, restart_files):
    """All bad runs, a few at a time (each is mostly start-up: imports and MPI init)."""
    dirs = {name: tmp_path_factory.mktemp("bad") for name in BAD}
    with ThreadPoolExecutor(max_workers=max(2, 2 * (os.cpu_count() or 1))) as pool:
        futures = {name: pool.submit(_run_bad, name, d, restart_files) for name, d in dirs.items()}
        return {name: (dirs[name],) + fut.result() for name, fut in futures.items()}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_input(name, bad_runs):
    d, res, out = bad_runs[name]
    words = BAD[name][2]
    assert res.returncode == 2, f"exit status {res.returncode}, stderr:\n{res.stderr}"
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    # one message, not a traceback or a log: the user must see exactly what to fix
    assert len(lines) == 1, res.stderr
    msg = lines[0]
    assert msg.startswith("parsph: error: ") and "expected" in msg, msg
    for w in words:
        assert w in msg, f"{w!r} missing from the message: {msg}"
    assert res.stdout == ""  # nothing was run, so no progress lines either
    # nothing written: not the --out folder (nor its parent), not a default results/ folder
    assert not out.exists() and not out.parent.exists()
    assert sorted(p.name for p in d.iterdir()) == ["case.py"]


def test_restart_files_are_what_they_claim(restart_files):
    """The broken restart files differ from the real checkpoint in the one way intended."""
    import parsph.io as pio

    real = pio.read_attrs(str(restart_files["real"]))
    assert real["kind"] == "checkpoint" and real["case"] == "bad_input"
    assert pio.read_attrs(str(restart_files["other_case"]))["case"] == "some_other_case"
    assert "T" in real["fields"] and "T" not in pio.read_attrs(str(restart_files["no_T"]))["fields"]
    assert pio.read_attrs(str(restart_files["snapshot"])).get("kind") is None
    with pytest.raises(KeyError):
        pio.read_attrs(str(restart_files["foreign"]))
    assert not restart_files["missing"].exists()
