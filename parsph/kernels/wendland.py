"""Wendland C2 smoothing kernel (thesis Eqs. 4.21, 4.22).

The kernel has compact support ``r_max = 2 h``:

    W(r, h)  = alpha_K (1 - r/(2h))^4 (2 r/h + 1)                  for r <= 2h   (4.21)
    dW/dr    = alpha_K / h * (-5 (r/h) (1 - r/(2h))^3)               for r <= 2h   (4.22)

so that grad W_ab = (r_a - r_b)/r_ab * dW/dr.  The normalisation constant is
alpha_K = 3/(4h) in one dimension and 21/(16 pi h^3) in three (both from the thesis);
in two dimensions it is 7/(4 pi h^2) (Wendland 1995), provided for completeness.
"""
import math

from ..jit import njit

SUPPORT = 2.0  # r_max / h


@njit
def alpha(h, dim):
    """Normalisation constant alpha_K of Eq. 4.21 for dimension ``dim``."""
    if dim == 1:
        return 3.0 / (4.0 * h)
    if dim == 2:
        return 7.0 / (4.0 * math.pi * h * h)
    return 21.0 / (16.0 * math.pi * h * h * h)


@njit
def w(r, h, a):
    """W(r, h) of Eq. 4.21 with the normalisation ``a = alpha(h, dim)``."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return a * t * t * t * t * (2.0 * q + 1.0)


@njit
def dw(r, h, a):
    """dW/dr of Eq. 4.22 (negative inside the support, zero outside)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return -5.0 * a / h * q * t * t * t


@njit(inline="always")
def separation(x, i, j):
    """(r_a - r_b) components and |r_a - r_b| for particles ``i`` and ``j`` of ``x`` (Eq. 4.20)."""
    d0 = x[i, 0] - x[j, 0]
    d1 = x[i, 1] - x[j, 1]
    d2 = x[i, 2] - x[j, 2]
    return d0, d1, d2, math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
