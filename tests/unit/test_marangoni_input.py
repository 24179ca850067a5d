"""Bad input to the Marangoni physics (Sec. 6.2.2): stopped before the first step with a message
that names it (in the style of tests/unit/test_bad_input.py)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from parsph import Box, Scene, materials
from parsph.errors import InputError
from parsph.simulation import Prepared

REPO = Path(__file__).resolve().parents[2]
ENV = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
ENV["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [os.environ.get("PYTHONPATH")] if p])

DX = 1e-5


def _scene(physics, props=None, layer=None, delta=None):
    """A liquid slab 8 x 8 x 4 dx on a wall 4 dx thick; one thing changed per test."""
    if props is None:
        props = dict(rho=4318.0, eta=3.3e-3, k=100.0, cp=100.0, sigma_T=-5e-5)
    mat = materials.Constant("melt", **props)
    w = 4 * DX
    s = Scene("marangoni_input", physics=physics, dx=DX, h_over_dx=2.0, end_time=1e-4,
              gravity=(0, 0, -9.81), domain=((0, 0, -w), (8 * DX, 8 * DX, 6 * DX)))
    if layer is not None:
        s.marangoni_layer = layer
    if delta is not None:
        s.marangoni_delta = delta
    s.add("melt", Box((0, 0, 0), (8 * DX, 8 * DX, 4 * DX)), species="liquid", material=mat,
          T=lambda x: 300.0 + 1e6 * x[:, 0])
    s.add("floor", Box((0, 0, -w), (8 * DX, 8 * DX, 0)), species="wall", material=mat, T=300.0)
    return s


def test_good_scene_is_accepted():
    Prepared(_scene(["flow", "heat", "marangoni"]), {}, "x.py")


@pytest.mark.parametrize("physics, words", [
    (["flow", "marangoni"], ["'heat' declared with 'marangoni'",
                             "Marangoni declared without a temperature field"]),
    (["heat", "marangoni"], ["'flow' declared with 'marangoni'",
                             "Marangoni declared without a flow"]),
    (["marangoni"], ["Marangoni declared without a temperature field"]),
])
def test_missing_physics(physics, words):
    with pytest.raises(InputError) as err:
        Prepared(_scene(physics), {}, "x.py")
    for w in words:
        assert w in str(err.value)


def test_material_without_sigma_T():
    with pytest.raises(InputError) as err:
        Prepared(_scene(["flow", "heat", "marangoni"],
                        props=dict(rho=4318.0, eta=3.3e-3, k=100.0, cp=100.0)), {}, "x.py")
    assert "property 'sigma_T'" in str(err.value) and "physics 'marangoni'" in str(err.value)


@pytest.mark.parametrize("layer, words", [("two", "marangoni_layer"),
                                          ("mesh", "without physics 'laser'")])
def test_bad_layer(layer, words):
    with pytest.raises(InputError) as err:
        Prepared(_scene(["flow", "heat", "marangoni"], layer=layer), {}, "x.py")
    assert words in str(err.value)


def test_bad_delta():
    with pytest.raises(InputError) as err:
        Prepared(_scene(["flow", "heat", "marangoni"], delta="2/dx"), {}, "x.py")
    assert "marangoni_delta" in str(err.value) and "'2/dx'" in str(err.value)


CASE = '''\
from parsph import Box, Scene, materials

PARAMETERS = dict(dx=1e-5)


def build(p):
    dx = p.dx
    mat = materials.Constant("melt", rho=4318.0, eta=3.3e-3, k=100.0, cp=100.0, sigma_T=-5e-5)
    s = Scene("marangoni_input", physics=["flow", "marangoni"], dx=dx, h_over_dx=2.0,
              end_time=1e-4, domain=((0, 0, -4 * dx), (8 * dx, 8 * dx, 6 * dx)))
    s.add("melt", Box((0, 0, 0), (8 * dx, 8 * dx, 4 * dx)), species="liquid", material=mat)
    s.add("floor", Box((0, 0, -4 * dx), (8 * dx, 8 * dx, 0)), species="wall", material=mat)
    return s
'''


def test_without_heat_on_the_command_line(tmp_path):
    """Through ``python -m parsph``: exit status 2, one line, nothing written."""
    (tmp_path / "case.py").write_text(CASE)
    out = tmp_path / "out" / "nested"
    res = subprocess.run([sys.executable, "-m", "parsph", "case.py", "--out", str(out),
                          "--max-steps", "3"], cwd=tmp_path, env=ENV, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("parsph: error: ")
    assert "Marangoni declared without a temperature field" in lines[0]
    assert res.stdout == ""
    assert not out.parent.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.py"]
