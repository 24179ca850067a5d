"""The viscous stress divergence between liquid particles (``viscosity="stress"``, docs/flow.md).

A lattice ball (free surface all round, no walls) with a linear velocity u = E x, E not
symmetric: the corrected velocity gradient is exact for a linear field on any arrangement
(Eqs. 4.13, 4.26), so the stress is eta (E + E^T) everywhere, and the divergence form is the
adjoint of that gradient, so its work is exactly minus the dissipation sum_a V_a sigma_a : E.
"""
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import prepare_case
from parsph.kernels import SUPPORT, build_neighbours
from parsph.physics.flow import stress_divergence, viscous_stress
from tests.helpers import ROOT, load_benchmark

E = np.array([[2.0, 0.3, 0.0], [0.1, -1.0, 0.2], [0.0, 0.4, -1.0]])    # trace 0


def _ball(R=6, dx=1.0, h=2.0, jitter=0.0):
    g = np.arange(-R, R + 1) * dx
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3).astype(float)
    x = x[np.linalg.norm(x, axis=1) <= R * dx]
    x += np.random.default_rng(1).uniform(-jitter, jitter, x.shape) * dx
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    n = len(x)
    return x, ip, ind, np.full(n, dx ** 3), np.zeros(n, np.int8), h


def _apply(x, ip, ind, vol, species, h, eta=1.0, rho=1.0):
    n = len(x)
    u = x @ E.T
    M = np.zeros((n, 9))
    viscous_stress(x, vol, np.full(n, eta), u, species, ip, ind, h, 3, M)
    f = np.zeros((n, 3))
    stress_divergence(x, vol, np.full(n, rho), species, M, ip, ind, h, 3, f)
    return u, M, f


def test_stress_divergence_does_exactly_the_work_of_the_dissipation():
    """sum_a V_a u_a . f_a = -sum_a V_a eta (E + E^T) : E to round-off, on the lattice and on a
    jittered one (+-0.2 dx): the gradient is exact at the surface too (a missing correction
    matrix, a transposed gradient or a divergence that is not the gradient's adjoint each miss
    this by per cents or more).  Inside, where every neighbour has full support, the stress
    is uniform and its divergence vanishes (to 1e-9 of the surface force)."""
    for jitter in (0.0, 0.2):
        x, ip, ind, vol, sp, h = _ball(jitter=jitter)
        u, M, f = _apply(x, ip, ind, vol, sp, h)
        power = float(np.sum(vol[:, None] * u * f))
        dissipation = float(np.sum(vol) * np.sum((E + E.T) * E))
        assert abs(power + dissipation) < 1e-9 * dissipation, (jitter, power, dissipation)
    x, ip, ind, vol, sp, h = _ball(R=10)
    u, M, f = _apply(x, ip, ind, vol, sp, h)
    inner = np.linalg.norm(x, axis=1) < 10 - 2 * SUPPORT * h - 0.01
    assert inner.sum() >= 1
    assert np.abs(f[inner]).max() < 1e-9 * np.abs(f).max()


def test_stress_divergence_leaves_a_rigid_motion_alone():
    """A rigid rotation has no rate of strain: no stress, no force, on a jittered ball with its
    free surface (the Morris sum of Eq. 4.38 at a truncated support is not zero for it)."""
    x, ip, ind, vol, sp, h = _ball(jitter=0.2)
    n = len(x)
    W = np.array([[0.0, -1.0, 0.5], [1.0, 0.0, -0.2], [-0.5, 0.2, 0.0]])
    M = np.zeros((n, 9))
    viscous_stress(x, vol, np.ones(n), x @ W.T, sp, ip, ind, h, 3, M)
    assert np.abs(M).max() < 1e-10


def test_stress_form_allocates_its_field_only_when_declared():
    osc = ROOT / "cases" / "validation" / "drop_oscillation.py"
    for form in ("4.38", "stress"):
        prep = prepare_case(osc, MPI.COMM_SELF, sets={"resolution": 4.0, "viscosity": form})
        fields = prep.initial_particles(0, 1).fields
        for name in ("visc_stress", "wall_depth", "wall_normal", "wall_imaged"):
            assert (name in fields) == (form == "stress"), name
        assert (prep.terms[0]._wall_geometry is not None) == (form == "stress")


def test_static_marangoni_column_with_the_morris_sum():
    """The steady profile of a static lattice column of 10 layers under a surface shear
    (benchmarks/viscous_static_column.py): 4.38 gives it to 4.4 % (the top layer 1.24 times too
    fast, the truncated support transmitting too little shear); bound 6 %, while 20 layers
    give 1.2 %.  The smallest eigenvalue of its operator is 0.024 eta/(rho dx^2)."""
    r = load_benchmark("viscous_static_column").study(10, "4.38")
    assert r["error"] < 0.06 and r["eig_min"] > 0.01


@pytest.mark.xfail(strict=True, reason="the stress form's two first-derivative passes do not "
                   "see a velocity alternating from layer to layer: its steady column is that "
                   "zig-zag (187 % at 10 layers, 295 % at 20; smallest eigenvalue 0.00088 "
                   "at 10), docs/flow.md")
def test_static_marangoni_column_with_the_stress_form():
    r = load_benchmark("viscous_static_column").study(10, "stress")
    assert r["error"] < 0.1


def test_static_column_with_the_blend():
    """Half the Morris sum (``stress_blend=0.5``) damps the zig-zag: 3.2 % at 10 layers and
    0.8 % at 20, the top layer 1.09 / 1.02 times the exact speed (4.38 alone: 4.4 % / 1.2 %,
    1.24 / 1.12).  Bounds halfway to 4.38's errors."""
    b = load_benchmark("viscous_static_column")
    r10, r20 = b.study(10, "stress:0.5"), b.study(20, "stress:0.5")
    assert r10["error"] < 0.038 and r20["error"] < 0.01
    assert r10["eig_min"] > 0.01


@pytest.mark.parametrize("sets", [{"viscosity": "stress", "stress_blend": 1.5},
                                  {"viscosity": "stress", "stress_blend": -0.1},
                                  {"viscosity": "4.38", "stress_blend": 0.5}])
def test_bad_stress_blend(sets):
    from parsph.errors import InputError

    osc = ROOT / "cases" / "validation" / "drop_oscillation.py"
    with pytest.raises(InputError, match="stress_blend"):
        prepare_case(osc, MPI.COMM_SELF, sets=dict(sets, resolution=4.0))
