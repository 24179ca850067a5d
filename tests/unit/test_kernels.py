"""The Wendland C2 kernel (thesis Eqs. 4.21, 4.22) and the kernel normalisation on a lattice:
the Shepard sum (Eq. 4.23) and the Shepard-corrected interpolation (Eq. 4.24).

Expected values are computed here with plain numpy from the equations as printed in the
thesis, independently of ``parsph.kernels``.
"""
import math

import numpy as np
import pytest

from parsph.kernels import SUPPORT, alpha, build_neighbours, dw, operators, w

DX = 0.1


# ---------------------------------------------------------------- independent references
def w_ref(r, h):
    """Eq. 4.21 in numpy, 3-D normalisation 21/(16 pi h^3)."""
    a = 21.0 / (16.0 * math.pi * h ** 3)
    q = np.asarray(r, dtype=float) / h
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return a * t ** 4 * (2.0 * q + 1.0)


def lattice(n, dx=DX):
    g = np.arange(n) * dx
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)


def offsets(h, dx, dims=(0, 1, 2)):
    """Lattice offsets n*dx (n integer) inside the support; non-listed axes held at 0."""
    k = np.arange(-int(math.ceil(SUPPORT * h / dx)) - 1, int(math.ceil(SUPPORT * h / dx)) + 2)
    axes = [k if d in dims else np.zeros(1, int) for d in range(3)]
    m = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3) * dx
    return m


def lattice_sum(h, dx, dims=(0, 1, 2)):
    """dx^3 sum_n W(|n dx|) over the sub-lattice spanned by ``dims`` (self term included)."""
    m = offsets(h, dx, dims)
    return float(np.sum(dx ** 3 * w_ref(np.linalg.norm(m, axis=1), h)))


def index(n, i, j, k):
    return (i * n + j) * n + k


# ---------------------------------------------------------------- the kernel itself
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_kernel_integrates_to_one(dim):
    """int W dV = 1 by radial Gauss-Legendre quadrature.

    The integrand r^(dim-1) W(r) is a polynomial of degree <= 7 on [0, 2h], so a 12-point
    Gauss rule is exact; the tolerance 1e-13 is round-off of 12 terms of order 1.
    """
    h = 0.37
    xg, wg = np.polynomial.legendre.leggauss(12)
    r = h * (xg + 1.0)          # maps [-1, 1] onto [0, 2h]
    jac = h
    a = alpha(h, dim)
    wr = np.array([w(ri, h, a) for ri in r])
    shell = {1: 2.0, 2: 2.0 * math.pi * r, 3: 4.0 * math.pi * r ** 2}[dim]
    integral = float(np.sum(wg * jac * shell * wr))
    assert abs(integral - 1.0) < 1e-13
    if dim == 3:  # the module's kernel is Eq. 4.21 as printed (reference in numpy)
        np.testing.assert_allclose(wr, w_ref(r, h), rtol=1e-14, atol=0)


def test_kernel_derivative_matches_finite_difference():
    """dW/dr of Eq. 4.22 against a central difference of W.

    Step delta = 1e-5 h: truncation delta^2 W'''/6 ~ 1e-10 a/h and round-off
    eps W / delta ~ 1e-11 a/h, so 1e-8 (relative to the scale a/h of dW/dr) has a wide margin
    while a wrong factor or power in Eq. 4.22 would be off by O(1).
    """
    h = 0.25
    a = alpha(h, 3)
    d = 1e-5 * h
    for r in np.linspace(0.01 * h, 1.99 * h, 57):
        fd = (w(r + d, h, a) - w(r - d, h, a)) / (2 * d)
        assert abs(dw(r, h, a) - fd) < 1e-8 * a / h, r
        assert dw(r, h, a) < 0.0
    assert dw(0.0, h, a) == 0.0
    assert dw(2.0 * h, h, a) == 0.0


def test_kernel_vanishes_beyond_support():
    """W = 0 and dW/dr = 0 for r >= 2h (exactly, no tolerance); W > 0 and continuous
    (W ~ (2h - r)^4) just inside."""
    h = 0.3
    a = alpha(h, 3)
    assert w(0.0, h, a) == pytest.approx(a, rel=1e-15)   # W(0) = alpha_K (Eq. 4.21)
    for r in (2.0 * h, 2.0 * h * (1 + 1e-12), 2.5 * h, 3.0 * h, 100.0 * h):
        assert w(r, h, a) == 0.0
        assert dw(r, h, a) == 0.0
    r = 2.0 * h * (1 - 1e-3)
    assert 0.0 < w(r, h, a) < 1e-10 * a   # (1e-3)^4 * (2*2+1) = 5e-12 of alpha
    assert SUPPORT == 2.0


# ---------------------------------------------------------------- Shepard sum on a lattice
N = 12  # 12^3 lattice: r_max <= 3 dx leaves interior particles 3 layers from every face


def _shepard_block(hdx):
    h = hdx * DX
    x = lattice(N)
    vol = np.full(len(x), DX ** 3)
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    return x, vol, ip, ind, h, operators.shepard(x, vol, ip, ind, h, 3)


def _interior(x, h):
    lo, hi = x.min(axis=0), x.max(axis=0)
    return np.all((x - lo >= SUPPORT * h - 1e-9) & (hi - x >= SUPPORT * h - 1e-9), axis=1)


# |S - 1| at interior lattice particles is the lattice-sum (quadrature) error of the kernel.
# Measured with numpy: 1.0175 at h/dx = 1.2, 1.0031 at h/dx = 1.5.  The bound is that error
# (the code may not add to it beyond round-off) and, for safety against a regression in the
# reference itself, a ceiling just above it: 2 % at 1.2 and 0.5 % at 1.5.
LATTICE_CEILING = {1.2: 0.02, 1.5: 0.005}


@pytest.mark.parametrize("hdx", [1.2, 1.5])
def test_shepard_interior_lattice(hdx):
    x, vol, ip, ind, h, S = _shepard_block(hdx)
    s_lat = lattice_sum(h, DX)
    inner = _interior(x, h)
    assert inner.sum() >= 27
    # round-off: ~100 positive terms summed in another order -> 1e-12 relative is generous
    np.testing.assert_allclose(S[inner], s_lat, rtol=1e-12, atol=0)
    assert abs(s_lat - 1.0) < LATTICE_CEILING[hdx]
    assert np.all(np.abs(S[inner] - 1.0) <= abs(s_lat - 1.0) + 1e-12)


@pytest.mark.parametrize("hdx", [1.2, 1.5])
def test_shepard_free_surface(hdx):
    """Face, edge and corner particles of a block have a truncated kernel: S well below 0.95.

    On a lattice the block is the intersection of half-lattices, so by mirror symmetry and
    inclusion-exclusion the truncated sums are exactly (S_3 interior sum, S_2 sum over the
    particle's own plane, S_1 over its own line, S_0 = dx^3 W(0) self term)

        face   = (S_3 + S_2) / 2
        edge   = (S_3 + 2 S_2 + S_1) / 4
        corner = (S_3 + 3 S_2 + 3 S_1 + S_0) / 8

    i.e. 1/2, 1/4, 1/8 of the full sum plus the share of the particle's own layers, which is
    O(dx/h) (measured: 0.827/0.671/0.543 at h/dx = 1.2, 0.753/0.564/0.423 at 1.5).  Asserted:
    the code equals these to round-off, and each value lies between its continuum fraction
    (1/2, 1/4, 1/8 of S_3, reached as dx/h -> 0) and a ceiling (0.9, 0.75, 0.6) that the own-layer
    share stays below for h/dx >= 1.2, hence below the 0.95 free-surface threshold.
    """
    x, vol, ip, ind, h, S = _shepard_block(hdx)
    s3 = lattice_sum(h, DX)
    s2 = lattice_sum(h, DX, dims=(0, 1))
    s1 = lattice_sum(h, DX, dims=(0,))
    s0 = DX ** 3 * float(w_ref(0.0, h))
    c = N // 2
    cases = {
        "face": ([index(N, c, c, 0), index(N, c, 0, c), index(N, N - 1, c, c)],
                 (s3 + s2) / 2, 1 / 2, 0.9),
        "edge": ([index(N, c, 0, 0), index(N, 0, c, N - 1), index(N, N - 1, N - 1, c)],
                 (s3 + 2 * s2 + s1) / 4, 1 / 4, 0.75),
        "corner": ([index(N, i, j, k) for i in (0, N - 1) for j in (0, N - 1) for k in (0, N - 1)],
                   (s3 + 3 * s2 + 3 * s1 + s0) / 8, 1 / 8, 0.6),
    }
    for name, (ids, expected, frac, ceiling) in cases.items():
        np.testing.assert_allclose(S[ids], expected, rtol=1e-12, atol=0, err_msg=name)
        assert np.all(S[ids] > frac * s3), name
        assert np.all(S[ids] < ceiling), name
        assert np.all(S[ids] < 0.95), name


# ---------------------------------------------------------------- Shepard interpolation
@pytest.mark.parametrize("hdx", [1.2, 1.5])
def test_shepard_interpolation_constant_and_linear(hdx):
    """Eq. 4.24 reproduces a constant everywhere (the weights are normalised by S_a), and a
    linear field at interior particles of a lattice (the first moment sum V_b W_ab (x_b - x_a)
    vanishes by symmetry).  At the surface a linear field is NOT reproduced (one-sided
    neighbourhood): the test asserts that too, so the interior check is not vacuous.
    Tolerances: round-off of ~100-term sums, 1e-13 relative to the field scale.
    """
    x, vol, ip, ind, h, S = _shepard_block(hdx)
    rng = np.random.default_rng(3)
    xj = x + rng.uniform(-0.2, 0.2, x.shape) * DX          # also a disordered cloud
    for xx in (x, xj):
        ipp, indd = build_neighbours(xx, len(xx), SUPPORT * h)
        const = np.full(len(xx), 273.15)
        out = operators.shepard_interpolate(xx, vol, const, ipp, indd, h, 3)
        np.testing.assert_allclose(out, 273.15, rtol=1e-13, atol=0)
    phi = 2.0 + 3.0 * x[:, 0] - 1.5 * x[:, 1] + 0.7 * x[:, 2]
    out = operators.shepard_interpolate(x, vol, phi, ip, ind, h, 3)
    inner = _interior(x, h)
    scale = np.abs(phi).max()
    assert np.abs(out - phi)[inner].max() < 1e-13 * scale
    face = index(N, N // 2, N // 2, 0)
    # measured 0.016 (1.2) / 0.025 (1.5): the kernel-weighted centroid of a face particle's
    # neighbours lies 0.23-0.35 dx inside the block, times the normal slope 0.7
    assert abs(out[face] - phi[face]) > 1e-3 * scale
