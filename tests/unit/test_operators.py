"""Discrete operators of thesis Sec. 4.1: the corrected gradient (Eqs. 4.13, 4.25-4.27) and the
Laplacians (Eqs. 4.16-4.19), on lattice blocks with free surfaces and on jittered lattices.

Predicted values are computed here with plain numpy from the equations as printed in the thesis
(lattice offsets, Eq. 4.19 written out), independently of ``parsph.kernels``.
"""
import math

import numpy as np
import pytest

from parsph.kernels import SUPPORT, build_neighbours, operators
from tests.helpers import ROOT

DX = 0.1
NO_L = np.zeros((0, 3, 3))  # ask gradient() for the uncorrected form


# ---------------------------------------------------------------- helpers
def dw_ref(r, h):
    """dW/dr of Eq. 4.22 in numpy (3-D)."""
    a = 21.0 / (16.0 * math.pi * h ** 3)
    q = np.asarray(r, dtype=float) / h
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return -5.0 * a / h * q * t ** 3


def f_ref(r, h):
    """|F_ab| of Eq. 4.19: r dW/dr / (r^2 + 0.01 h^2), sign dropped (F <= 0)."""
    return np.abs(r * dw_ref(r, h) / (r * r + 0.01 * h * h))


def lattice(n, dx=DX):
    g = np.arange(n) * dx
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)


def lattice_offsets(h, dx=DX):
    """All non-zero lattice offsets d = x_b - x_a inside the support."""
    k = np.arange(-int(math.ceil(SUPPORT * h / dx)), int(math.ceil(SUPPORT * h / dx)) + 1)
    d = np.stack(np.meshgrid(k, k, k, indexing="ij"), -1).reshape(-1, 3) * dx
    r = np.linalg.norm(d, axis=1)
    return d[(r > 0) & (r < SUPPORT * h)]


def margin(x, h):
    """Distance of each particle from the block's nearest face, per axis (n, 3)."""
    lo, hi = x.min(axis=0), x.max(axis=0)
    return np.minimum(x - lo, hi - x)


def interior(x, h):
    return np.all(margin(x, h) >= SUPPORT * h - 1e-9, axis=1)


def outer_layer(x):
    return np.any(margin(x, 0.0) < 1e-9, axis=1)


def setup(n, hdx, jitter=0.0, seed=0):
    h = hdx * DX
    x0 = lattice(n)
    x = x0.copy()
    if jitter:
        x += np.random.default_rng(seed).uniform(-jitter, jitter, x.shape) * DX
    vol = np.full(len(x), DX ** 3)
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    return x0, x, vol, ip, ind, h


def pairs(ip):
    return np.repeat(np.arange(len(ip) - 1), np.diff(ip))


# ---------------------------------------------------------------- F_ab
def test_f_ab_is_eq_4_19():
    h = 0.2
    for r in (0.0, 0.05, 0.2, 0.39, 0.4, 0.5):
        d = float(dw_ref(r, h))
        assert operators.f_ab(r, d, h) == pytest.approx(r * d / (r * r + 0.01 * h * h),
                                                        rel=1e-15, abs=0)
    assert operators.f_ab(0.0, 0.0, h) == 0.0   # finite at r = 0 thanks to the 0.01 h^2 term


# ---------------------------------------------------------------- gradient
GRAD = np.array([2.0, -3.0, 0.5])


@pytest.mark.parametrize("hdx", [1.2, 1.5])
@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_corrected_gradient_of_linear_field_is_exact(hdx, jitter):
    """With L of Eq. 4.27 the gradient of a linear field is exact on any arrangement that has
    non-coplanar neighbours: interior, face, edge and corner particles, lattice or jittered.
    Tolerance 1e-10 relative: round-off of ~60-term sums amplified by cond(L), measured at
    most 2.4 (lattice) / 3.5 (jittered); the measured error is <= 1.7e-15 relative.

    The uncorrected gradient (L = I) is visibly wrong on the outer layer (it is the truncated
    kernel sum, roughly S_a times the true gradient in the normal direction); measured relative
    errors on the lattice 0.22-0.49 (face) to 0.59-0.81 (corner), asserted > 0.1 at every
    outer-layer particle and > 0.5 at corners.
    """
    x0, x, vol, ip, ind, h = setup(10, hdx, jitter, seed=21)
    phi = 1.5 + x @ GRAD
    L = operators.correction_matrix(x, vol, ip, ind, h, 3)
    g = operators.gradient(x, vol, phi, ip, ind, h, 3, L)
    err = np.linalg.norm(g - GRAD, axis=1) / np.linalg.norm(GRAD)
    surf = outer_layer(x0)
    corners = np.all(margin(x0, 0.0) < 1e-9, axis=1)
    assert corners.sum() == 8 and surf.sum() == 10 ** 3 - 8 ** 3
    assert err.max() < 1e-10
    g0 = operators.gradient(x, vol, phi, ip, ind, h, 3, NO_L)
    err0 = np.linalg.norm(g0 - GRAD, axis=1) / np.linalg.norm(GRAD)
    assert err0[corners].min() > 0.5
    if jitter == 0.0:
        assert err0[surf].min() > 0.1
        # on the lattice the uncorrected interior error is the lattice-sum error of the
        # kernel's first moment (measured 1.5 % at h/dx = 1.2, 0.06 % at 1.5)
        assert err0[interior(x0, h)].max() < 0.02
    else:
        # jitter can move a surface particle inwards, so assert the typical value
        # (median measured 0.38 / 0.42); in the jittered bulk the uncorrected error is also
        # large (measured 0.15 / 0.10 at most), another reason for the correction
        assert np.median(err0[surf]) > 0.2
        assert err0[interior(x0, h)].max() > 0.05


@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_correction_matrix_satisfies_eq_4_25(jitter):
    """sum_b V_b (r_b - r_a) (x) (L_a grad W_ab) = I at every particle (Eq. 4.25), evaluated in
    numpy from the neighbour list with grad W_ab = (r_a - r_b)/r dW/dr.  Tolerance 1e-10:
    round-off, as in the gradient test."""
    x0, x, vol, ip, ind, h = setup(8, 1.2, jitter, seed=4)
    L = operators.correction_matrix(x, vol, ip, ind, h, 3)
    a, b = pairs(ip), ind
    d = x[a] - x[b]
    r = np.linalg.norm(d, axis=1)
    gw = d * (dw_ref(r, h) / r)[:, None]
    lgw = np.einsum("pij,pj->pi", L[a], gw)
    terms = vol[b, None, None] * np.einsum("pi,pj->pij", -d, lgw)
    total = np.zeros((len(x), 3, 3))
    np.add.at(total, a, terms)
    assert np.abs(total - np.eye(3)).max() < 1e-10
    # and the correction is not the identity at the surface (else the test would be vacuous)
    assert np.abs(L[outer_layer(x0)] - np.eye(3)).max() > 0.5


def test_correction_matrix_falls_back_to_identity():
    """A flat sheet (coplanar neighbours: singular moment matrix) and an isolated particle get
    L = I exactly; the isolated particle's gradient is 0."""
    g = np.arange(6) * DX
    sheet = np.stack(np.meshgrid(g, g, [0.0], indexing="ij"), -1).reshape(-1, 3)
    lone = np.array([[5.0, 5.0, 5.0]])
    x = np.concatenate([sheet, lone])
    vol = np.full(len(x), DX ** 3)
    h = 1.2 * DX
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    L = operators.correction_matrix(x, vol, ip, ind, h, 3)
    assert np.array_equal(L, np.broadcast_to(np.eye(3), L.shape))
    grad = operators.gradient(x, vol, x[:, 0].copy(), ip, ind, h, 3, L)
    assert np.array_equal(grad[-1], np.zeros(3))


# ---------------------------------------------------------------- Laplacian, interior
C = np.array([1.0, 2.0, 3.0])  # Phi = sum_i C_i x_i^2 + linear + cross terms: Lap = 2 sum C = 12


def quad(x):
    return x ** 2 @ C + 0.4 * x[:, 0] * x[:, 1] - 0.3 * x[:, 1] * x[:, 2] + x @ GRAD + 1.0


def moment(h):
    """M = sum_b V_b d_x^2 |F_ab| over the full lattice (numpy), d = x_b - x_a.

    Its continuum value without the 0.01 h^2 term is 1 (integration by parts:
    int x^2 |W'|/r dV = 1/3 int r |W'| dV = int W dV = 1).  On the lattice, Eq. 4.16 with
    kappa = rho = 1 gives 2 sum_b V_b (Phi_b - Phi_a) |F_ab| = 2 sum_i C_i M = M Lap(Phi) for
    Phi = sum_i C_i x_i^2 (+ linear and cross terms, which cancel by symmetry): the relative
    bias is M - 1."""
    d = lattice_offsets(h)
    r = np.linalg.norm(d, axis=1)
    return float(np.sum(DX ** 3 * d[:, 0] ** 2 * f_ref(r, h)))


@pytest.mark.parametrize("hdx", [1.2, 1.5])
def test_laplacian_quadratic_interior(hdx):
    """Eq. 4.16 with constant kappa, rho is (kappa/rho) Lap(Phi) up to a lattice bias that is
    predicted here: on the lattice the linear and cross terms cancel by symmetry and the result
    is (kappa/rho) * 2 M * sum_i C_i with M from :func:`moment`.

    Measured: M = 0.97634 at h/dx = 1.2 (-2.37 %; without the 0.01 h^2 term the lattice sum
    alone gives 0.9852), M = 0.99060 at 1.5 (-0.94 %; lattice alone 1.0006).
    Asserted: the operator equals the prediction to 1e-10 relative (round-off of ~60-term
    sums of differences of O(10) field values), and the prediction is within 3 % of the exact
    Laplacian (the acceptance bound; it is a property of Eq. 4.19 and the lattice, not a fit).
    """
    x0, x, vol, ip, ind, h = setup(12, hdx)
    inner = interior(x0, h)
    assert inner.sum() >= 6 ** 3
    phi = quad(x)
    kappa, rho = 2.5, 0.8
    lap = operators.laplacian_arith(x, vol, np.full(len(x), rho), np.full(len(x), kappa),
                                    phi, ip, ind, h)
    exact = kappa / rho * 2.0 * C.sum()
    M = moment(h)
    predicted = exact * M
    np.testing.assert_allclose(lap[inner], predicted, rtol=1e-10, atol=0)
    assert abs(predicted / exact - 1.0) < 0.03
    expected_bias = {1.2: -0.0237, 1.5: -0.0094}[hdx]
    assert abs((M - 1.0) - expected_bias) < 5e-4   # the measured numbers quoted above

    # Eq. 4.17 equals Eq. 4.16 for constant kappa (4 k k/(2k) = 2k); Eq. 4.18 equals Eq. 4.16
    # with kappa = 1 for constant rho (4/(2 rho) = 2/rho).  Round-off only: 1e-14 relative.
    harm = operators.laplacian_harm(x, vol, np.full(len(x), rho), np.full(len(x), kappa),
                                    phi, ip, ind, h)
    np.testing.assert_allclose(harm, lap, rtol=1e-14, atol=1e-14 * np.abs(lap).max())
    one = np.ones(len(x))
    lap_k1 = operators.laplacian_arith(x, vol, np.full(len(x), rho), one, phi, ip, ind, h)
    lap_rho = operators.laplacian_rho(x, vol, np.full(len(x), rho), phi, ip, ind, h)
    np.testing.assert_allclose(lap_rho, lap_k1, rtol=1e-14, atol=1e-14 * np.abs(lap).max())
    np.testing.assert_allclose(lap_k1[inner], exact * M / kappa, rtol=1e-10, atol=0)

    # not vacuous: with a varying kappa the two means differ
    kv = np.random.default_rng(8).uniform(1.0, 5.0, len(x))
    a = operators.laplacian_arith(x, vol, one, kv, phi, ip, ind, h)
    b = operators.laplacian_harm(x, vol, one, kv, phi, ip, ind, h)
    assert np.abs(a - b).max() > 1e-2 * np.abs(a).max()


def test_laplacian_jittered_lattice_change_is_first_order():
    """Off the lattice the form of Eqs. 4.16/4.19 is not consistent: the first moment
    sum_b V_b F_ab (x_b - x_a), zero on the lattice, becomes O(eps) for a jitter of eps dx and
    multiplies grad Phi_a.  So the change of the interior result is first order in eps.
    Field centred on the block (|grad Phi| <= 2 * 3 * 0.25 = 1.5 at interior particles).
    Measured at h/dx = 1.2 for eps = 0.02: max relative change 0.056 (2.8 eps), rms 0.016
    (0.82 eps), mean -0.0009.  Asserted: max < 4 eps, rms < 1.2 eps (about 40 % above the
    measurement: the bound is on this fixed seed), |mean| < 0.1 eps (the errors average out),
    and doubling eps doubles the change within 20 % (first order, not a jump).
    """
    n, hdx = 12, 1.2
    h = hdx * DX
    x0 = lattice(n)
    vol = np.full(len(x0), DX ** 3)
    one = np.ones(len(x0))
    centre = x0.mean(axis=0)
    noise = np.random.default_rng(1).uniform(-1.0, 1.0, x0.shape)
    inner = interior(x0, h)
    exact = 2.0 * C.sum()

    def lap(x):
        ip, ind = build_neighbours(x, len(x), SUPPORT * h)
        return operators.laplacian_arith(x, vol, one, one, (x - centre) ** 2 @ C, ip, ind, h)

    base = lap(x0)
    changes = {}
    for eps in (0.02, 0.04):
        rel = (lap(x0 + eps * DX * noise) - base)[inner] / exact
        assert np.abs(rel).max() < 4.0 * eps
        assert np.sqrt(np.mean(rel ** 2)) < 1.2 * eps
        assert abs(rel.mean()) < 0.1 * eps
        changes[eps] = np.sqrt(np.mean(rel ** 2))
    assert 1.6 < changes[0.04] / changes[0.02] < 2.4
    assert changes[0.02] > 0.2 * 0.02   # the jitter does change the result


# ---------------------------------------------------------------- Laplacian, free surface
def test_laplacian_conserves_on_closed_block():
    """The pair terms are antisymmetric, so over a closed block without ghosts
    sum_a V_a rho_a Lap_a = 0 for Eqs. 4.16 and 4.17 and sum_a V_a Lap_a = 0 for Eq. 4.18, for
    ANY field, kappa, rho and volumes: an insulated body conserves heat (and the PPE's
    discrete divergence sums to zero).  Tolerance 1e-13 relative to sum |V_a rho_a Lap_a|
    (round-off of ~1e5 pair terms that cancel)."""
    x0, x, _, ip, ind, h = setup(10, 1.2, jitter=0.3, seed=9)
    rng = np.random.default_rng(2)
    vol = DX ** 3 * rng.uniform(0.9, 1.1, len(x))
    rho = rng.uniform(0.5, 2.0, len(x))
    kappa = rng.uniform(1.0, 3.0, len(x))
    phi = rng.normal(size=len(x))
    for name, weight in (("arith", vol * rho), ("harm", vol * rho), ("rho", vol)):
        if name == "rho":
            lap = operators.laplacian_rho(x, vol, rho, phi, ip, ind, h)
        else:
            lap = getattr(operators, "laplacian_" + name)(x, vol, rho, kappa, phi, ip, ind, h)
        total = np.sum(weight * lap)
        scale = np.sum(np.abs(weight * lap))
        assert scale > 0
        assert abs(total) < 1e-13 * scale, name
    # not vacuous: a wrong weight (V_a only) does not conserve Eq. 4.16 with varying rho
    lap = operators.laplacian_arith(x, vol, rho, kappa, phi, ip, ind, h)
    assert abs(np.sum(vol * lap)) > 1e-3 * np.sum(np.abs(vol * lap))


@pytest.mark.parametrize("hdx", [1.2, 1.5])
def test_laplacian_at_free_surface(hdx):
    """What holds at a free-surface particle (top face z = z_s of a lattice block, away from the
    edges), kappa = rho = 1:

    * The truncated sum has no neighbours above z_s; for a field whose normal derivative
      vanishes at the surface, Phi = (z - z_s)^2 + x^2 + y^2 (Lap = 6), it approximates
      S_a * Lap, so Lap_a / S_a approximates Lap.  It does not reproduce it: by mirror symmetry
      the face result is exactly 2 M_z/2 + 2 (M + M_plane) = 3 M + 2 M_plane (M_plane the
      particle's own plane's share of the tangential moment, which has no normal share) and
      S_a = (S_3 + S_2)/2.  Measured Lap_a/S_a = 4.98 (-17 %) at h/dx = 1.2 and 5.26 (-12 %) at
      1.5; without the division by S_a, 4.12 and 3.96 (-31 %, -34 %).  The own-layer weight is
      O(dx/h) (kernel truncation at the particle itself), so the error shrinks as h/dx grows.
      Asserted: equality with the prediction to 1e-10, |Lap_a/S_a - 6| < 20 % of 6, better
      than without the division, and better at 1.5 than at 1.2 (checked in the 1.5 run).
    * A tangential linear field gives 0 (symmetry, round-off).
    * A linear field with a non-zero normal gradient, Phi = z, gives a NON-zero result
      although Lap = 0: the truncated sum is -2 dPhi/dn sum_{b below} V_b |z_ab| |F_ab|, the
      Neumann flux term (the operator treats the surface as insulated, so a normal gradient
      appears as a source).  Measured 1.15/h at h/dx = 1.2, 1.27/h at 1.5; asserted equal to
      the numpy lattice prediction to 1e-10 and larger than 0.5/h in magnitude, while at
      interior particles it is 0 to round-off.
    """
    n = 12
    x0, x, vol, ip, ind, h = setup(n, hdx)
    one = np.ones(len(x))
    top = x0[:, 2].max()
    m = margin(x0, h)
    face = (np.abs(x0[:, 2] - top) < 1e-9) & np.all(m[:, :2] >= SUPPORT * h - 1e-9, axis=1)
    assert face.sum() >= 16
    S = operators.shepard(x, vol, ip, ind, h, 3)

    d = lattice_offsets(h)
    r = np.linalg.norm(d, axis=1)
    f = DX ** 3 * f_ref(r, h)
    a_k = 21.0 / (16.0 * math.pi * h ** 3)
    wgt = DX ** 3 * a_k * np.clip(1 - r / (2 * h), 0, None) ** 4 * (2 * r / h + 1)
    M = np.sum(f * d[:, 0] ** 2)
    M_plane = np.sum((f * d[:, 0] ** 2)[d[:, 2] == 0])
    s3 = np.sum(wgt) + DX ** 3 * a_k
    s2 = np.sum(wgt[d[:, 2] == 0]) + DX ** 3 * a_k
    np.testing.assert_allclose(S[face], (s3 + s2) / 2, rtol=1e-12)

    phi = (x[:, 2] - top) ** 2 + x[:, 0] ** 2 + x[:, 1] ** 2
    lap = operators.laplacian_arith(x, vol, one, one, phi, ip, ind, h)
    pred = 3 * M + 2 * M_plane
    np.testing.assert_allclose(lap[face], pred, rtol=1e-10)
    ratio = lap[face] / S[face]
    err = np.abs(ratio / 6.0 - 1.0)
    assert err.max() < 0.2
    assert err.max() < np.abs(lap[face] / 6.0 - 1.0).min()
    if hdx == 1.5:
        p12 = _face_ratio_error(1.2)
        assert err.max() < p12

    lap_x = operators.laplacian_arith(x, vol, one, one, x[:, 0].copy(), ip, ind, h)
    assert np.abs(lap_x[face]).max() < 1e-10 / h

    lap_z = operators.laplacian_arith(x, vol, one, one, x[:, 2].copy(), ip, ind, h)
    flux = -2.0 * np.sum((f * np.abs(d[:, 2]))[d[:, 2] < 0])
    np.testing.assert_allclose(lap_z[face], flux, rtol=1e-10)
    assert np.all(lap_z[face] < -0.5 / h)
    assert np.abs(lap_z[interior(x0, h)]).max() < 1e-10 / h


def _face_ratio_error(hdx):
    """|Lap_a/S_a / 6 - 1| at the centre of the top face (used to compare h/dx = 1.2 and 1.5)."""
    x0, x, vol, ip, ind, h = setup(12, hdx)
    one = np.ones(len(x))
    top = x0[:, 2].max()
    i = int(np.argmin(np.linalg.norm(x0 - [0.55, 0.55, top], axis=1)))
    phi = (x[:, 2] - top) ** 2 + x[:, 0] ** 2 + x[:, 1] ** 2
    lap = operators.laplacian_arith(x, vol, one, one, phi, ip, ind, h)
    S = operators.shepard(x, vol, ip, ind, h, 3)
    return abs(lap[i] / S[i] / 6.0 - 1.0)


NORMALS_FIRST = """
import numpy as np
from parsph.kernels import NeighbourList
from parsph.kernels.operators import NEIGHBOURS_SOLID, raw_normals
k = np.arange(-4, 4) + 0.5
X, Y, Z = np.meshgrid(k, k, -(np.arange(5) + 0.5), indexing="ij")
x = np.ascontiguousarray(np.c_[X.ravel(), Y.ravel(), Z.ravel()])
sp = np.full(len(x), 2, np.int8)
nb = NeighbourList(x, len(x), 2.4)
out = np.zeros((len(x), 3))
raw_normals(x, np.ones(len(x)), sp, NEIGHBOURS_SOLID, False, nb.indptr, nb.indices, 1.2, 3, out)
top = np.argmin(np.abs(x - (0.5, 0.5, -0.5)).sum(axis=1))
print(out[top][2] > 0 and abs(out[top][0]) < 1e-12)
"""


def test_normals_as_the_first_kernel_of_a_process_from_the_cache():
    """A script whose first parallel kernel is the solid normals (6.33) ran it through a cached
    non-parallel njit wrapper around the parallel loop, and that segfaulted whenever it was
    loaded from numba's on-disk cache (numba issue 8578: the threading layer is not started).
    Two fresh processes: the first may compile and store the kernels, the second loads them;
    both must finish and give the top layer of a wall slab an upward normal."""
    import subprocess
    import sys
    for _ in range(2):
        r = subprocess.run([sys.executable, "-c", NORMALS_FIRST], capture_output=True, text=True,
                           timeout=300, cwd=str(ROOT))
        assert r.returncode == 0, r.stderr[-2000:]
        assert r.stdout.strip() == "True", r.stdout
