"""Scene declaration: shapes fill the global lattice, and bad periodic domains are refused."""
import math

import numpy as np
import pytest

from parsph import Box, Cylinder, InputError, Mask, Scene, SDF, Sphere, materials

UNIT = materials.Constant("unit", rho=1.0, cp=1.0, k=1.0)


def _scene(**kw):
    args = dict(physics=["heat"], dx=0.1, end_time=1.0)
    args.update(kw)
    return Scene("s", **args)


def test_shapes_fill_the_lattice():
    s = _scene(domain=((0, 0, 0), (2, 2, 2)))
    s.add("sphere", Sphere((0.5, 0.5, 0.5), 0.3), species="liquid", material=UNIT, T=0.0)
    s.add("cyl", Cylinder((1.5, 0.2, 0.2), (1.5, 0.2, 1.8), 0.15), species="solid", material=UNIT, T=0.0)
    s.add("sdf", SDF(lambda x: np.linalg.norm(x - 1.0, axis=1) - 0.25, (0.7, 0.7, 0.7), (1.3, 1.3, 1.3)),
          species="solid", material=UNIT, T=0.0)
    s.add("mask", Mask(lambda x: x[:, 2] < 0.3, (0.0, 1.5, 0.0), (0.5, 2.0, 1.0)), species="wall",
          material=UNIT, T=0.0)
    g = s.generate()
    # particles sit at (i + 1/2) dx from the domain corner
    assert np.allclose(np.mod(g["x"] / 0.1 - 0.5, 1.0) * (1 - np.mod(g["x"] / 0.1 - 0.5, 1.0)), 0,
                       atol=1e-9)
    counts = np.bincount(g["block"])
    # independent count: every lattice point of the domain, tested with the analytic inequality
    ax = (np.arange(20) + 0.5) * 0.1
    P = np.stack(np.meshgrid(ax, ax, ax, indexing="ij"), -1).reshape(-1, 3)
    sphere = np.sum((P - 0.5) ** 2, axis=1) <= 0.09
    cyl = ((P[:, 0] - 1.5) ** 2 + (P[:, 1] - 0.2) ** 2 <= 0.15 ** 2) & (P[:, 2] >= 0.2) & (P[:, 2] <= 1.8)
    ball = np.linalg.norm(P - 1.0, axis=1) <= 0.25
    assert counts[0] == sphere.sum()
    assert abs(counts[0] - 4 / 3 * math.pi * 0.3 ** 3 / 1e-3) < 0.25 * 113  # lattice rounding
    assert counts[1] == cyl.sum()
    assert counts[2] == ball.sum()
    assert counts[3] == 5 * 5 * 3
    assert set(np.unique(g["species"])) == {0, 1, 2}


def test_difference_and_union():
    s = _scene(domain=((0, 0, 0), (1, 1, 1)))
    outer, inner = Box((0, 0, 0), (1, 1, 1)), Box((0.2, 0.2, 0.2), (0.8, 0.8, 0.8))
    s.add("shell", outer - inner, species="solid", material=UNIT, T=0.0)
    s.add("core", inner, species="solid", material=UNIT, T=0.0)
    g = s.generate()
    assert len(g["x"]) == 1000 and np.bincount(g["block"])[1] == 216
    u = Box((0, 0, 0), (0.5, 1, 1)) | Box((0.5, 0, 0), (1, 1, 1))
    s2 = _scene(domain=((0, 0, 0), (1, 1, 1)))
    s2.add("u", u, species="solid", material=UNIT, T=0.0)
    assert len(s2.generate()["x"]) == 1000


@pytest.mark.parametrize("hi, words", [((1.05, 1, 1), "multiple of dx"), ((0.4, 1, 1), "2 r_max")])
def test_bad_periodic_period(hi, words):
    s = _scene(domain=((0, 0, 0), hi), periodic=(0,))
    s.add("b", Box((0, 0, 0), hi), species="solid", material=UNIT, T=0.0)
    with pytest.raises(InputError, match=words):
        s.generate()


def test_unknown_species_and_bad_box():
    s = _scene()
    with pytest.raises(InputError, match="species"):
        s.add("b", Box((0, 0, 0), (1, 1, 1)), species="plasma", material=UNIT)
    with pytest.raises(InputError, match="hi > lo"):
        Box((0, 0, 0), (1, -1, 1))
