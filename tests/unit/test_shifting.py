"""Particle shifting (Lind et al. 2012, parsph/physics/flow.py ``_shift``) on a block of liquid
with free faces: which particles move, and in which direction.

The block is 10 x 10 x 10 spacings, h = 1.5 dx, its lattice perturbed by up to 0.1 dx, and it
moves at a uniform 1 m/s.  The shift is called directly on one rank (no ghosts), with the flow
term the scene builds.
"""
from types import SimpleNamespace

import numpy as np
import pytest

from parsph import Box, Scene, materials
from parsph.errors import InputError
from parsph.kernels.neighbours import NeighbourList
from parsph.kernels.operators import NEIGHBOURS_LIQUID, raw_normals, smooth_normals
from parsph.particles import Particles
from parsph.physics.flow import IncompressibleFlow, full_support, lattice_shepard, shepard_split

DX, HDX, N = 1e-3, 1.5, 10


def scene(**settings):
    s = Scene("block", physics=["flow"], dx=DX, h_over_dx=HDX, end_time=1.0, **settings)
    s.add("block", Box((0, 0, 0), (N * DX,) * 3), species="liquid",
          material=materials.Constant("liquid", rho=1000.0, eta=1e-3))
    return s


def lattice():
    return (np.indices((N, N, N)).reshape(3, -1).T + 0.5) * DX


def shift(x0, **settings):
    """One call of the flow's shift on positions ``x0`` (velocity 1 m/s along x, dt = 0.1 ms):
    (positions after, full-support mask, the smoothed liquid normals at ``x0``)."""
    flow = IncompressibleFlow(scene(shifting=2.0, **settings))
    p = Particles()
    for name, (dt, comps) in flow.fields.items():
        p.add_field(name, dt, comps)
    n = len(x0)
    data = {k: np.zeros((n,) if c == 1 else (n, c), dt) for k, (dt, c) in p.spec.items()}
    data.update(x=x0.copy(), gid=np.arange(n), vol=np.full(n, DX ** 3))
    data["u"][:, 0] = 1.0
    p.set_owned(data)
    h = HDX * DX
    nb = NeighbourList(p["x"], n, 2 * h)
    S, Sl = p.owned("shepard"), p.owned("shepard_l")
    shepard_split(p["x"], p["vol"], p["species"], nb.indptr, nb.indices, h, 3, S, Sl)
    ctx = SimpleNamespace(h=h, dim=3, particles=p, refresh=lambda names: None,
                          reduce=SimpleNamespace(max=lambda v: v))
    flow._shift(ctx, p, nb, np.ones(n, bool), S, dt=1e-4)
    nraw = np.empty((n, 3))
    raw_normals(x0, p["vol"], p["species"], NEIGHBOURS_LIQUID, True, nb.indptr, nb.indices, h, 3,
                nraw)
    nhat, nmag = np.empty((n, 3)), np.empty(n)
    smooth_normals(x0, p["vol"], p["species"], nraw, NEIGHBOURS_LIQUID, 0.0, nb.indptr,
                   nb.indices, h, 3, nhat, nmag)
    return p.owned("x").copy(), full_support(S, lattice_shepard(HDX)), nhat


def perturbed():
    g = lattice()
    return g + np.random.default_rng(3).uniform(-0.1, 0.1, g.shape) * DX


def test_fixed_shifting_moves_only_particles_with_full_support():
    x0 = perturbed()
    x1, full, _ = shift(x0)
    moved = np.linalg.norm(x1 - x0, axis=1)
    assert 0 < full.sum() < len(x0)
    assert np.all(moved[~full] == 0.0)
    # D |grad C| with D = A h |u| dt = 3e-7 m and |grad C| ~ 0.1-1/h on the perturbed lattice
    assert 1e-4 * DX < np.median(moved[full]) < 0.05 * DX


def test_tangential_shifting_moves_the_surface_along_itself():
    """Without full support the shift loses its component along the smoothed liquid normal:
    the outer particles move (on a lattice perturbed by 0.1 dx they are as disordered as the
    inside), but not out of or into the block; the inside moves as with "fixed"."""
    x0 = perturbed()
    x1, full, nhat = shift(x0, shifting_surface="tangential")
    xf = shift(x0)[0]
    d = x1 - x0
    edge = ~full
    moved = np.linalg.norm(d[edge], axis=1)
    assert np.median(moved) > 1e-4 * DX
    normal = np.abs(np.sum(d[edge] * nhat[edge], axis=1))
    assert normal.max() < 1e-9 * moved.max()          # round-off of the projection
    assert np.array_equal(x1[full], xf[full])


def test_pairing_factor_pushes_a_close_pair_apart():
    """Monaghan's factor 1 + R (W_ab / W(dx))^4 weights close neighbours up: two particles of
    the inside brought to 0.3 dx of each other separate faster with R = 0.2 than without."""
    g = lattice()
    c = np.argmin(np.linalg.norm(g - N * DX / 2, axis=1))
    d = np.linalg.norm(g - g[c], axis=1)
    d[c] = np.inf
    j = np.argmin(d)
    x0 = g.copy()
    x0[j] = g[c] + 0.3 * (g[j] - g[c])

    def pair_gap(R):
        x = shift(x0, shifting_pairing=R)[0]
        return np.linalg.norm(x[j] - x[c])

    plain, paired = pair_gap(0.0), pair_gap(0.2)
    # measured: 0.022 dx apart more without the factor, 0.133 dx with it (six times)
    assert plain > 0.3 * DX                    # the plain gradient separates them too
    assert paired - 0.3 * DX > 3 * (plain - 0.3 * DX)


@pytest.mark.parametrize("settings, name", [
    ({"shifting_surface": "normal"}, "shifting_surface"),
    ({"shifting_pairing": -0.1}, "shifting_pairing"),
    ({"shifting_pairing": 2.0}, "shifting_pairing"),
])
def test_shifting_settings_are_checked(settings, name):
    flow = IncompressibleFlow(scene(shifting=2.0, **settings))
    with pytest.raises(InputError, match=name):
        flow.check(flow.scene, {"species": np.zeros(1, np.int8)})


def test_tangential_shift_allocates_its_normals_only_when_on():
    assert "shift_n" not in IncompressibleFlow(scene()).fields
    assert "shift_n" not in IncompressibleFlow(scene(shifting_surface="tangential")).fields
    on = IncompressibleFlow(scene(shifting=2.0, shifting_surface="tangential"))
    assert "shift_n" in on.fields
