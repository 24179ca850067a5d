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
    viscous_stress(x, vol, np.full(n, eta), u, species, ip, ind, h, 3, M, np.empty((0, 9)), np.empty((0, 9)))
    f = np.zeros((n, 3))
    stress_divergence(x, vol, np.full(n, rho), np.full(n, eta), u, species, M, M, M, 0.0, ip,
                      ind, h, 3, f)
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
    viscous_stress(x, vol, np.ones(n), x @ W.T, sp, ip, ind, h, 3, M, np.empty((0, 9)), np.empty((0, 9)))
    assert np.abs(M).max() < 1e-10


def test_stress_form_allocates_its_field_only_when_declared():
    osc = ROOT / "cases" / "validation" / "drop_oscillation.py"
    for form in ("4.38", "stress"):
        prep = prepare_case(osc, MPI.COMM_SELF, sets={"resolution": 4.0, "viscosity": form})
        fields = prep.initial_particles(0, 1).fields
        for name in ("visc_stress", "wall_depth", "wall_normal", "wall_imaged"):
            assert (name in fields) == (form == "stress"), name
        assert (prep.terms[0]._wall_geometry is not None) == (form == "stress")
        assert "visc_grad" not in fields        # the stabiliser's, only when s > 0
    prep = prepare_case(osc, MPI.COMM_SELF, sets={"resolution": 4.0, "viscosity": "stress",
                                                  "stress_stabilisation": 0.1})
    assert "visc_grad" in prep.initial_particles(0, 1).fields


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


def _stabiliser(x, ip, ind, vol, sp, h, u):
    n = len(x)
    M, G, L = np.zeros((n, 9)), np.zeros((n, 9)), np.zeros((n, 9))
    viscous_stress(x, vol, np.ones(n), u, sp, ip, ind, h, 3, M, G, L)
    f0, f1 = np.zeros((n, 3)), np.zeros((n, 3))       # the stress form without and with
    for s, f in ((0.0, f0), (1.0, f1)):
        stress_divergence(x, vol, np.ones(n), np.ones(n), u, sp, M, G, L, s, ip, ind, h, 3, f)
    return f1 - f0


def test_stabiliser_vanishes_for_a_linear_field():
    """The stabiliser of ``stress_stabilisation`` (the Morris sum made exact for linear fields
    less the corrected divergence of the gradient) is zero for u = E x + u_0 on the jittered
    ball with its free surface: below 1e-12 of what a unit zig-zag along z gets in the middle
    (1.7 / dx^2).  Without the G_a (x_b - x_a) term the Morris sum of a linear field is
    O(|E| / dx) at the surface, and with the divergence's correction matrix taken at b, or
    in the sum form of :func:`stress_divergence`, so is the other part: either would add a
    force to a uniform strain, which the stress form leaves traction-free."""
    x, ip, ind, vol, sp, h = _ball(jitter=0.2)
    linear = _stabiliser(x, ip, ind, vol, sp, h, x @ E.T + np.array([0.3, -0.2, 0.1]))
    x0, ip0, ind0, vol0, sp0, h0 = _ball()
    zz = np.zeros_like(x0)
    zz[:, 0] = (-1.0) ** np.rint(x0[:, 2])
    zigzag = _stabiliser(x0, ip0, ind0, vol0, sp0, h0, zz)
    middle = np.linalg.norm(x0, axis=1) < 1.5
    z_mid = float(np.abs(zigzag[middle, 0]).mean())
    assert z_mid > 1.0, z_mid
    assert np.abs(linear).max() < 1e-12 * z_mid


def test_stabiliser_is_almost_dissipative():
    """The stress form is exactly dissipative: the symmetric part of V A (A its operator on
    a jittered ball of radius 4 dx, 257 particles, all of them within reach of the free
    surface) has no positive eigenvalue.  The stabiliser is not a symmetric operator: with s =
    0.1 six eigenvalues, of modes at the surface, are positive, the largest 4.1e-4 of the
    largest negative one (1.49), 3e-3 at s = 0.3.  Bound 1e-3: twice the measured, while an
    error in either Laplacian (a sign, L_b for L_a) gives O(1)."""
    x, ip, ind, vol, sp, h = _ball(R=4, jitter=0.1)
    n = len(x)

    def sym(s):
        A = np.zeros((3 * n, 3 * n))
        for k in range(3 * n):
            u = np.zeros(3 * n)
            u[k] = 1.0
            u = u.reshape(n, 3)
            M, G, L, f = (np.zeros((n, 9)), np.zeros((n, 9)), np.zeros((n, 9)),
                          np.zeros((n, 3)))
            viscous_stress(x, vol, np.ones(n), u, sp, ip, ind, h, 3, M, G, L)
            stress_divergence(x, vol, np.ones(n), np.ones(n), u, sp, M, G, L, s, ip, ind, h, 3,
                              f)
            A[:, k] = f.ravel()
        B = np.repeat(vol, 3)[:, None] * A
        return np.linalg.eigvalsh(0.5 * (B + B.T))

    e0, e1 = sym(0.0), sym(0.1)
    assert e0.max() < 1e-12 * abs(e0.min())
    assert 0 < e1.max() < 1e-3 * abs(e1.min())


def test_static_column_with_the_stabilised_stress_form():
    """With ``stress_stabilisation=0.1`` the stress form's column converges: 5.6 % at 10
    layers and 1.9 % at 20 (the stress form alone 187 / 295 %, 4.38 4.4 / 1.2 %), and its
    smallest eigenvalue is 4.38's, 0.024 at 10.  Bounds: 7 % at 10 layers, at least halved at
    20 (first order or better), and the eigenvalue above 0.01, 11 times the stress form's."""
    b = load_benchmark("viscous_static_column")
    r10, r20 = b.study(10, "stab:0.1"), b.study(20, "stab:0.1")
    assert r10["error"] < 0.07 and r20["error"] < 0.5 * r10["error"]
    assert r10["eig_min"] > 0.01


@pytest.mark.parametrize("name, value, viscosity", [
    ("stress_blend", 1.5, "stress"), ("stress_blend", -0.1, "stress"),
    ("stress_blend", 0.5, "4.38"), ("stress_stabilisation", 1.5, "stress"),
    ("stress_stabilisation", -0.1, "stress"), ("stress_stabilisation", 0.1, "4.38")])
def test_bad_stress_form_settings(name, value, viscosity):
    """Out of [0, 1], or without the stress form they modify: stopped before the first step."""
    from parsph.errors import InputError

    osc = ROOT / "cases" / "validation" / "drop_oscillation.py"
    with pytest.raises(InputError, match=name):
        prepare_case(osc, MPI.COMM_SELF,
                     sets={name: value, "viscosity": viscosity, "resolution": 4.0})
