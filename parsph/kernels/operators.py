"""Discrete SPH operators of thesis Sec. 4.1 over a CSR neighbour list.

All functions take positions ``x`` of owned + ghost particles, the particle volumes
``vol = m/rho`` and the neighbour list ``(indptr, indices)`` whose rows are the owned particles;
they return values for the owned particles only.  ``h`` is the smoothing length and
``dim`` the spatial dimension (for the kernel normalisation).

* :func:`shepard`             S_a = sum_b V_b W_ab, self term included           (Eq. 4.23)
* :func:`shepard_interpolate` Phi_a = (1/S_a) sum_b V_b Phi_b W_ab                 (Eq. 4.24)
* :func:`correction_matrix`   L_a of Eqs. 4.25-4.27
* :func:`concentration_gradient` grad C_a = sum_b V_b grad W_ab over the neighbours a mode
                              selects (all, liquid, or solid and wall): particle shifting's
                              grad C and, negated, the interface normals of Eqs. 6.4, 6.31, 6.33
* :func:`raw_normals`         -grad C, the interface normals of Eqs. 6.4, 6.31, 6.33
* :func:`smooth_normals`      the Shepard-smoothed, thresholded unit normals of Eqs. 6.5-6.6
* :func:`shifting_gradient`   grad C with Monaghan's anti-pairing factor (Lind et al. 2012)
* :func:`gradient`            grad Phi_a = sum_b V_b (Phi_b - Phi_a) L_a grad W_ab (Eqs. 4.13, 4.26;
                              the difference form with V_b = m_b/rho_b, which equals Eq. 4.13's
                              m_b/rho_a at uniform density and is what makes L exact)
* :func:`laplacian_arith`     div(kappa/rho grad Phi), arithmetic mean of kappa    (Eq. 4.16)
* :func:`laplacian_harm`      the same with the harmonic mean 4 ka kb/(ka+kb)      (Eq. 4.17)
* :func:`laplacian_rho`       div(1/rho grad Phi)                                   (Eq. 4.18)
* :func:`diffusion`           the kernel behind the three, with a row mask and an output array
* :func:`f_ab`                F_ab = r_ab . grad W_ab / (r_ab^2 + 0.01 h^2)        (Eq. 4.19)

Because ``dW/dr <= 0``, F_ab <= 0, and the sums of Eqs. 4.16-4.18 written with
``(Phi_a - Phi_b) F_ab`` are the Laplacian with its proper sign.

Tensor order in Eq. 4.27: the correction matrix is taken as
``L = (sum_b V_b grad W_ab (x) (r_b - r_a))^-1`` so that the corrected gradient
``L grad W_ab`` satisfies Eq. 4.25, ``sum_b V_b (r_b - r_a) (x) (L grad W_ab) = I``, and the
gradient of a linear field is exact on any particle arrangement, free surfaces included.
Where the moment matrix is singular (fewer than four non-coplanar neighbours) L is the
identity.
"""
import math

import numpy as np

from ..jit import njit, prange
from .wendland import alpha, dw, separation, w


@njit
def f_ab(r, dwdr, h):
    """F_ab of Eq. 4.19 given r_ab and dW/dr: r_ab . grad W_ab = r_ab dW/dr."""
    return r * dwdr / (r * r + 0.01 * h * h)


@njit(parallel=True)
def shepard(x, vol, indptr, indices, h, dim):
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    out = np.empty(n)
    for i in prange(n):
        s = vol[i] * w0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r = separation(x, i, j)[3]
            s += vol[j] * w(r, h, a)
        out[i] = s
    return out


@njit(parallel=True)
def shepard_interpolate(x, vol, phi, indptr, indices, h, dim):
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    out = np.empty(n)
    for i in prange(n):
        s = vol[i] * w0
        acc = vol[i] * w0 * phi[i]
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r = separation(x, i, j)[3]
            wij = vol[j] * w(r, h, a)
            s += wij
            acc += wij * phi[j]
        out[i] = acc / s
    return out


# which neighbours concentration_gradient sums over
NEIGHBOURS_LIQUID = 0   # species liquid only
NEIGHBOURS_ALL = 1      # every neighbour
NEIGHBOURS_SOLID = 2    # solid and wall particles


@njit(inline="always")
def counts(mode, species_j):
    """Whether a neighbour of species ``species_j`` belongs to the set ``mode`` selects."""
    if mode == NEIGHBOURS_LIQUID:
        return species_j == 0
    if mode == NEIGHBOURS_SOLID:
        return species_j != 0
    return True


@njit(parallel=True)
def _concentration_gradient(x, vol, species, mode, liquid_only, indptr, indices, h, dim, dx, R,
                            out):
    """The loop behind :func:`concentration_gradient` and :func:`shifting_gradient`: each term
    V_b grad_a W_ab weighted by 1 + R (W_ab / W(dx))^4 where R > 0."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w_dx = w(dx, h, a) if R > 0.0 else 1.0
    for i in prange(n):
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        if not liquid_only or species[i] == 0:
            for q in range(indptr[i], indptr[i + 1]):
                j = indices[q]
                if not counts(mode, species[j]):
                    continue
                d0, d1, d2, r = separation(x, i, j)
                if r == 0.0:
                    continue
                if R > 0.0:
                    f = w(r, h, a) / w_dx
                    f = f * f
                    c = vol[j] * (1.0 + R * f * f) * dw(r, h, a) / r
                else:
                    c = vol[j] * dw(r, h, a) / r
                g0 += c * d0
                g1 += c * d1
                g2 += c * d2
        out[i, 0] = g0
        out[i, 1] = g1
        out[i, 2] = g2


def concentration_gradient(x, vol, species, mode, liquid_only, indptr, indices, h, dim, out):
    """grad C_a = sum_b V_b grad_a W_ab over the neighbours ``mode`` selects into ``out``
    (owned rows); with ``liquid_only`` only liquid rows are computed (the others are zero).

    A Python wrapper, as :func:`shifting_gradient`: a cached non-parallel njit function that
    calls a parallel one segfaults when it is loaded from numba's cache in a process whose
    threading layer no other parallel kernel has started yet (numba issue 8578; the first
    kernel of a script that computes normals, tests/unit/test_operators.py)."""
    _concentration_gradient(x, vol, species, mode, liquid_only, indptr, indices, h, dim, 1.0,
                            0.0, out)


def raw_normals(x, vol, species, mode, liquid_only, indptr, indices, h, dim, out):
    """n_a = -sum_b V_b grad W_ab over the neighbours ``mode`` selects (Eqs. 6.4, 6.31, 6.33):
    the negated :func:`~parsph.kernels.operators.concentration_gradient`; with ``liquid_only``
    only liquid rows are computed (the others are zero)."""
    concentration_gradient(x, vol, species, mode, liquid_only, indptr, indices, h, dim, out)
    np.negative(out, out=out)


@njit(parallel=True)
def smooth_normals(x, vol, species, nraw, mode, eps, indptr, indices, h, dim, nhat, nmag):
    """n~_a = (1/S_a) sum_b V_b n_b W_ab over the neighbours ``mode`` selects, self included,
    with S_a the Shepard sum over the same set (Eqs. 6.5, 6.32, 6.34); for liquid rows.
    ``nmag`` = |n~_a| where it exceeds ``eps`` (else 0, the normal is discarded) and ``nhat`` the
    unit normal there (Eq. 6.6; zero where discarded)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    for i in prange(n):
        nhat[i, 0] = 0.0
        nhat[i, 1] = 0.0
        nhat[i, 2] = 0.0
        nmag[i] = 0.0
        if species[i] != 0:
            continue
        s = 0.0
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        if counts(mode, species[i]):
            s = vol[i] * w0
            g0 = s * nraw[i, 0]
            g1 = s * nraw[i, 1]
            g2 = s * nraw[i, 2]
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            if not counts(mode, species[j]):
                continue
            d0, d1, d2, r = separation(x, i, j)
            c = vol[j] * w(r, h, a)
            s += c
            g0 += c * nraw[j, 0]
            g1 += c * nraw[j, 1]
            g2 += c * nraw[j, 2]
        if s <= 0.0:
            continue
        g0 /= s
        g1 /= s
        g2 /= s
        m = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if m > eps:
            nmag[i] = m
            nhat[i, 0] = g0 / m
            nhat[i, 1] = g1 / m
            nhat[i, 2] = g2 / m


def shifting_gradient(x, vol, species, mode, indptr, indices, h, dim, dx, R, out):
    """sum_b V_b (1 + R (W_ab / W(dx))^4) grad_a W_ab over the neighbours ``mode`` selects,
    for liquid rows (others zero): Lind et al.'s (2012) concentration gradient with the
    anti-pairing factor of Monaghan (2000) that they add to the shifting (R = 0.2); R = 0 is
    :func:`concentration_gradient`."""
    _concentration_gradient(x, vol, species, mode, True, indptr, indices, h, dim, dx, R, out)


@njit
def _inv3(m, out):
    """Inverse of a 3x3 matrix into ``out``; identity (and False) when near-singular."""
    c00 = m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1]
    c01 = m[1, 2] * m[2, 0] - m[1, 0] * m[2, 2]
    c02 = m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]
    det = m[0, 0] * c00 + m[0, 1] * c01 + m[0, 2] * c02
    scale = 0.0
    for r in range(3):
        for c in range(3):
            scale = max(scale, abs(m[r, c]))
    if scale == 0.0 or abs(det) < 1e-6 * scale * scale * scale:
        for r in range(3):
            for c in range(3):
                out[r, c] = 1.0 if r == c else 0.0
        return False
    inv = 1.0 / det
    out[0, 0] = c00 * inv
    out[1, 0] = c01 * inv
    out[2, 0] = c02 * inv
    out[0, 1] = (m[0, 2] * m[2, 1] - m[0, 1] * m[2, 2]) * inv
    out[1, 1] = (m[0, 0] * m[2, 2] - m[0, 2] * m[2, 0]) * inv
    out[2, 1] = (m[0, 1] * m[2, 0] - m[0, 0] * m[2, 1]) * inv
    out[0, 2] = (m[0, 1] * m[1, 2] - m[0, 2] * m[1, 1]) * inv
    out[1, 2] = (m[0, 2] * m[1, 0] - m[0, 0] * m[1, 2]) * inv
    out[2, 2] = (m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]) * inv
    return True


@njit(parallel=True)
def correction_matrix(x, vol, indptr, indices, h, dim):
    """L_a of Eq. 4.27 (tensor order as in the module docstring), shape (n, 3, 3)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    out = np.empty((n, 3, 3))
    for i in prange(n):
        m = np.zeros((3, 3))
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0:
                continue
            g = vol[j] * dw(r, h, a) / r  # grad W_ab = (x_a - x_b) * dW/dr / r
            ga0, ga1, ga2 = g * d0, g * d1, g * d2
            # (x_b - x_a) = -(d0, d1, d2)
            m[0, 0] -= ga0 * d0
            m[0, 1] -= ga0 * d1
            m[0, 2] -= ga0 * d2
            m[1, 0] -= ga1 * d0
            m[1, 1] -= ga1 * d1
            m[1, 2] -= ga1 * d2
            m[2, 0] -= ga2 * d0
            m[2, 1] -= ga2 * d1
            m[2, 2] -= ga2 * d2
        _inv3(m, out[i])
    return out


@njit(parallel=True)
def gradient(x, vol, phi, indptr, indices, h, dim, L):
    """grad Phi_a = sum_b V_b (Phi_b - Phi_a) L_a grad W_ab (Eqs. 4.13, 4.26).

    Pass ``L`` from :func:`correction_matrix`, or an array of shape (0, 3, 3) for the
    uncorrected gradient.
    """
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    corrected = L.shape[0] == n and n > 0
    out = np.zeros((n, 3))
    for i in prange(n):
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0:
                continue
            c = vol[j] * (phi[j] - phi[i]) * dw(r, h, a) / r
            g0 += c * d0
            g1 += c * d1
            g2 += c * d2
        if corrected:
            for k in range(3):
                out[i, k] = L[i, k, 0] * g0 + L[i, k, 1] * g1 + L[i, k, 2] * g2
        else:
            out[i, 0] = g0
            out[i, 1] = g1
            out[i, 2] = g2
    return out


@njit(parallel=True)
def diffusion(x, vol, rho, kappa, phi, indptr, indices, h, dim, mode, active, out):
    """The sums of Eqs. 4.16 (``mode`` 0), 4.17 (1) and 4.18 (2) into ``out``.

    Rows with ``active[a] == 0`` are skipped (their ``out`` is set to zero): a term that holds
    some particles fixed (Dirichlet walls) does not pay for them.
    """
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        if active[i] == 0:
            out[i] = 0.0
            continue
        ki = kappa[i]
        pi = phi[i]
        acc = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r = separation(x, i, j)[3]
            kj = kappa[j]
            if mode == 0:    # Eq. 4.16
                coef = ki + kj
            elif mode == 1:  # Eq. 4.17
                s = ki + kj
                coef = 4.0 * ki * kj / s if s != 0.0 else 0.0
            else:            # Eq. 4.18 (kappa is rho here)
                coef = 4.0 * rho[i] / (ki + kj)
            acc += vol[j] * coef * (pi - phi[j]) * f_ab(r, dw(r, h, a), h)
        out[i] = acc / rho[i]
    return out


def _run(x, vol, rho, kappa, phi, indptr, indices, h, dim, mode):
    n = indptr.shape[0] - 1
    return diffusion(x, vol, rho, kappa, phi, indptr, indices, h, dim, mode,
                     np.ones(n, np.uint8), np.empty(n))


def laplacian_arith(x, vol, rho, kappa, phi, indptr, indices, h, dim=3):
    """div(kappa/rho grad Phi) with the arithmetic mean of kappa (Eq. 4.16)."""
    return _run(x, vol, rho, kappa, phi, indptr, indices, h, dim, 0)


def laplacian_harm(x, vol, rho, kappa, phi, indptr, indices, h, dim=3):
    """div(kappa/rho grad Phi) with the harmonic mean 4 ka kb/(ka + kb) (Eq. 4.17)."""
    return _run(x, vol, rho, kappa, phi, indptr, indices, h, dim, 1)


def laplacian_rho(x, vol, rho, phi, indptr, indices, h, dim=3):
    """div(1/rho grad Phi) (Eq. 4.18)."""
    return _run(x, vol, rho, rho, phi, indptr, indices, h, dim, 2)
