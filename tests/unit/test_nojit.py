"""Every kernel also runs as plain Python (``NUMBA_DISABLE_JIT=1``) and gives the JIT's result.

numba reads ``NUMBA_DISABLE_JIT`` once, at import, so this cannot be checked in the test
process (its kernels are already compiled): a tiny heat-conduction cube (modelled on
``cases/validation/heat_cube.py``) runs in subprocesses, once with and once without the JIT,
and the checkpoints are compared.
"""
import json
import os
import subprocess
import sys
import textwrap

import h5py
import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

CASE = textwrap.dedent('''\
    """Tiny heat cube for the no-JIT test: 8^3 solid particles in 3 layers of T = 0 walls."""
    import math

    import numpy as np

    from parsph import Box, Scene, materials

    PARAMETERS = dict(L=1.0, dx=1.0 / 8, h_over_dx=1.2, end_time=0.01, cfl=0.25)


    def build(p):
        n_wall = math.ceil(2.0 * p.h_over_dx - 1e-9)
        w = n_wall * p.dx
        unit = materials.Constant("unit", rho=1.0, cp=1.0, k=1.0)
        scene = Scene("nojit_cube", physics=["heat"], dx=p.dx, h_over_dx=p.h_over_dx,
                      cfl=p.cfl, end_time=p.end_time,
                      domain=((-w, -w, -w), (p.L + w, p.L + w, p.L + w)))
        cube = Box((0, 0, 0), (p.L, p.L, p.L))
        scene.add("body", cube, species="solid", material=unit,
                  T=lambda x: np.prod(np.sin(math.pi * x / p.L), axis=1))
        scene.add("walls", Box((-w, -w, -w), (p.L + w, p.L + w, p.L + w)) - cube,
                  species="wall", material=unit, T=0.0)
        return scene
''')

# Imports every module that defines kernels and prints how many numba dispatchers it finds.
PROBE = textwrap.dedent('''\
    import importlib, numba
    n = 0
    for name in ("parsph.kernels.wendland", "parsph.kernels.neighbours",
                 "parsph.kernels.operators", "parsph.physics.heat"):
        mod = importlib.import_module(name)
        n += sum(isinstance(v, numba.core.dispatcher.Dispatcher) for v in vars(mod).values())
    print("DISPATCHERS", n)
''')


def _env(jit):
    env = dict(os.environ)
    env.update(OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               NUMBA_DISABLE_JIT="0" if jit else "1")
    return env


def _run(args, jit, timeout=300):
    return subprocess.run([sys.executable] + args, cwd=REPO, env=_env(jit), timeout=timeout,
                          capture_output=True, text=True)


def _dispatchers(jit):
    r = _run(["-c", PROBE], jit, timeout=120)
    assert r.returncode == 0, r.stderr
    return int(r.stdout.split("DISPATCHERS")[-1])


def test_kernels_are_plain_python_without_jit():
    """With NUMBA_DISABLE_JIT=1 no kernel is a numba dispatcher (they are the Python functions);
    with the JIT they are (so the probe can tell the two apart)."""
    assert _dispatchers(jit=True) >= 10
    assert _dispatchers(jit=False) == 0


def _read(path):
    with h5py.File(path, "r") as f:
        order = np.argsort(f["gid"][:])
        return {k: f[k][:][order] for k in ("gid", "x", "T")}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("nojit")
    case = tmp / "nojit_cube.py"
    case.write_text(CASE)
    out = {}
    for jit in (True, False):
        d = tmp / ("jit" if jit else "nojit")
        r = _run(["-m", "parsph", str(case), "--out", str(d), "--quiet", "--max-steps", "3"], jit)
        assert r.returncode == 0, f"jit={jit}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
        with open(d / "summary.json") as f:
            out[jit] = (json.load(f), _read(d / "checkpoints" / "latest.h5"))
    return out


def test_nojit_run_matches_jit_run(runs):
    """The case exits 0 both ways, summary.json records the JIT state, and the temperatures
    after 3 steps agree to 1e-12 relative to max |T| (plain Python and LLVM evaluate the same
    IEEE operations in the same order, fastmath is off; 1e-12 leaves room for a libm
    difference in the last bits, far below any real discrepancy)."""
    (s_jit, a), (s_py, b) = runs[True], runs[False]
    assert s_jit["numba_jit"] is True
    assert s_py["numba_jit"] is False
    assert s_jit["steps"] == s_py["steps"] == 3
    assert s_jit["particles"] == s_py["particles"] == 14 ** 3
    assert np.array_equal(a["gid"], b["gid"])
    assert np.array_equal(a["x"], b["x"])
    scale = np.abs(a["T"]).max()
    np.testing.assert_allclose(b["T"], a["T"], rtol=0, atol=1e-12 * scale)
    # not vacuous: the 3 steps did change T (the initial field is prod sin(pi x))
    t0 = np.where(np.all((a["x"] > 0) & (a["x"] < 1), axis=1),
                  np.prod(np.sin(np.pi * a["x"]), axis=1), 0.0)
    assert np.abs(a["T"] - t0).max() > 1e-3 * scale
