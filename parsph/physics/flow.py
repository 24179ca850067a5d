"""Incompressible flow: the ISPH projection of thesis Secs. 4.2.1, 4.2.2, 4.3 and 4.4.

Predictor-corrector step (Eqs. 4.58-4.61):

    r*      = r^n + u^n dt                                                         (4.58)
    u*      = u^n + (f_eta(u^n) + f_g + f_other) dt        at r*                    (4.59)
    PPE for p* at r*                                     (4.48, 4.49, 4.68)
    u^{n+1} = u* - (1/rho) grad p* dt                    (4.35 / 4.36 by 4.37)     (4.60)
    r^{n+1} = r^n + (u^n + u^{n+1})/2 dt                                           (4.61)

* Viscosity (4.38): f_eta,a = sum_b m_b (eta_a + eta_b)/(rho_a rho_b) F_ab u_ab (or, with the
  scene setting ``viscosity="4.41"``, divided by S_a S_b at free-surface particles), with the wall
  particles' velocity replaced by Adami's extrapolation u~_w = 2 u_w - (1/S^l_a) sum_l V_l u_l W
  (4.70, 4.71), so walls are no-slip.  With ``viscosity="stress"`` (not in the thesis) the
  liquid pairs take the divergence of the Newtonian stress instead (``viscous_stress``,
  ``stress_divergence``: exact dissipation, traction-free free surfaces; docs/flow.md), the
  wall particles within the liquid's reach joining it at the odd image of the velocity
  (``wall_image``) and other solid neighbours keeping the sum above; ``stress_stabilisation``
  adds a stabiliser to ``stress_divergence``, which damps the form's layer-to-layer zig-zag.
* PPE rows, each multiplied by -1 so that the diagonal is positive:
  - liquid, S_a > threshold (bulk):  sum_b c_ab (p_a - p_b) = -sum_b (m_b/rho_a) u*_ab . grad W_ab / dt
    with c_ab = V_b 4/(rho_a + rho_b) F_ab                                            (4.48)
  - liquid, S_a <= threshold (free surface): the missing neighbours carry the external pressure
    p_o:  beta_a p_a - sum_b c_ab p_b = RHS(4.48) + p_o (beta_a - sum_b c_ab), where beta_a is
    the full-support sum (constant for a density-invariant material, here the lattice sum at
    the scene's h/dx)                                                                  (4.49)
  - solid with S^l_a > 1e-3 (wall rows): (4.48) over liquid neighbours only           (4.68)
  - solid with S^l_a <= 1e-3 and S_a <= threshold (outer wall layers): (4.49), p_o = 0
  - other solid particles: (4.48).
  With ``free_surface_hysteresis`` = delta > 0 (scene setting, not in the thesis) a liquid
  free-surface row of the last step stays one while S_a <= threshold + delta; a bulk row
  becomes one at S_a <= threshold, as without it.  The rows' classification is then the field
  ``shepard_row`` (S_a, or the threshold itself for a held row; :meth:`row_shepard`), which
  the PPE rows, the pressure gradient, the outer pressure and the interface terms' free-surface
  rows read; the flag ``free_surface`` carries it to the next step.  At the thesis's 0.95 and
  h = 2 dx a flat face's second layer has S = 0.933: the CSF body force (6.28) compacts the
  band until that layer sits at the threshold, and then it changes type at every step, the
  pressure of the liquid alternating between two levels (a CSF drop at r0/dx = 10: 17-25 Pa
  from one step to the next; docs/surface_tension.md, "The free-surface rows chatter").
* Pressure acceleration (4.35) in the bulk, (4.36) with p_o at the free surface (4.37).  Where
  an interface term sets p_o (surface tension's Young-Laplace pressure), the bulk form (4.35)
  takes the pressures relative to the outer pressure p_out,a that the particle's free-surface
  neighbours carry (scene setting ``pressure_gradient``, default "outer"):
  -sum_b m_b ((p_a - p_out,a)/rho_a^2 + (p_b - p_out,a)/rho_b^2) grad W_ab, with p_out,a the
  Shepard average of p_o over the free-surface liquid neighbours (0 without any).  In full
  support sum_b V_b grad W_ab = 0 and this is (4.35); next to a free surface, whose missing
  neighbours carry p_o, it removes the spurious force (p_a + p_o) sum_b V_b grad W_ab / rho of
  (4.35) as printed, which for p_o != 0 pushes the layers under the surface outwards (a drop at
  rest under a uniform p_o = 20 Pa ejected particles within 0.05 s; docs/surface_tension.md).
  "4.35" keeps the printed form.  Without an external pressure p_out = 0 and nothing changes.
* Walls (scene setting ``wall_pressure``, default "hydrostatic"): the wall rows (4.68) balance
  the body force and the walls' predicted velocity is u_w + g dt (see ``ppe_assemble``), so a
  liquid at rest stays at rest; "4.68" gives the rows as printed.  ``wall_relaxation`` (0.5)
  makes wall rows resist liquid that comes closer than the lattice spacing.
* Particle shifting (``shifting`` = A, default 0 = off as in the thesis): delta r = -A h |u|_max
  dt grad C after Lind et al. (2012), for particles with full kernel support; with
  ``shifting_surface`` "tangential" the others move along the surface, ``shifting_pairing``
  (R, default 0) adds Lind et al.'s anti-pairing factor (see ``_shift``).
* Time step (4.66): 0.25 min(sqrt(h/|a|), h/|u|, h^2 rho/(2 eta), 2h/sqrt(max|p|/rho)) over
  liquid particles (the factor is the scene's ``cfl``; the last limit is not in the thesis:
  it keeps the pressure stiffness of Eq. 4.35 stable, see ``dt_limit``).

The external pressure ``p_ext`` is a per-particle field: the hook through which later physics
(surface tension's Young-Laplace pressure, recoil pressure) set p_o.  It is zero unless a term
writes it.  Solid and wall particles do not move.

Interface physics (surface tension, wetting, Marangoni: :mod:`parsph.physics.surface_tension`)
register with :meth:`IncompressibleFlow.add_interface_term`.  Each step, at r* and after the
viscous acceleration, the flow zeroes ``p_ext`` and calls every registered term's
``interface(ctx, nb, S, Sl, acc, shared)``: a term adds its accelerations to ``acc`` (the
f_sigma of Eq. 4.59) and/or writes p_o into ``p_ext`` (Eq. 6.16); ``shared`` is a dict the
terms of one step share (the interface normals are computed once).  Without such a term
nothing of this is done.
"""
import math

import numpy as np

from ..errors import InputError, SimulationError
from ..jit import njit, prange
from ..kernels.operators import (NEIGHBOURS_ALL, NEIGHBOURS_LIQUID, _inv3, f_ab, raw_normals,
                                 shifting_gradient, smooth_normals)
from ..kernels.wendland import alpha, dw, separation, w
from ..scene import SPECIES
from ..solvers.csr import RowScratch, compact, merge_row
from ..solvers.krylov import SolveFailed
from .base import RetryStep, Term

LIQUID = SPECIES["liquid"]
WALL_SHEPARD = 1e-3  # S^l above which a solid particle is a wall particle (Sec. 4.4.1)


@njit(parallel=True)
def shepard_split(x, vol, species, indptr, indices, h, dim, S, Sl):
    """S_a over all neighbours (4.23) and S^l_a over liquid neighbours (4.69), self included."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    for i in prange(n):
        s = vol[i] * w0
        sl = vol[i] * w0 if species[i] == 0 else 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d0, d1, d2, r = separation(x, i, j)
            wij = vol[j] * w(r, h, a)
            s += wij
            if species[j] == 0:
                sl += wij
        S[i] = s
        Sl[i] = sl


@njit(parallel=True)
def wall_velocity(x, vol, u, species, Sl, indptr, indices, h, dim, out):
    """u~ of Eqs. 4.70-4.71 for solid particles with S^l > 1e-3; u itself elsewhere."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        out[i, 0] = u[i, 0]
        out[i, 1] = u[i, 1]
        out[i, 2] = u[i, 2]
        if species[i] == 0 or Sl[i] <= 1e-3:
            continue
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if species[j] != 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            wij = vol[j] * w(r, h, a)
            s0 += wij * u[j, 0]
            s1 += wij * u[j, 1]
            s2 += wij * u[j, 2]
        out[i, 0] = 2.0 * u[i, 0] - s0 / Sl[i]
        out[i, 1] = 2.0 * u[i, 1] - s1 / Sl[i]
        out[i, 2] = 2.0 * u[i, 2] - s2 / Sl[i]


@njit(parallel=True)
def viscous_accel(x, vol, rho, eta, u, uw, species, S, thr, numerical_density, liquid_pairs,
                  indptr, indices, h, dim, out):
    """f_eta of Eq. 4.38 for liquid particles, wall neighbours at their velocity u~ (4.71).

    With ``numerical_density``, particles with S_a <= thr use Eq. 4.41 (rho = S rho_0, Eq. 4.40),
    which damps the motion next to a free surface.  Without ``liquid_pairs`` only the wall
    neighbours are summed (the liquid pairs are then :func:`stress_divergence`'s)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        out[i, 0] = 0.0
        out[i, 1] = 0.0
        out[i, 2] = 0.0
        if species[i] != 0:
            continue
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if not liquid_pairs and species[j] == 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            c = vol[j] * (eta[i] + eta[j]) / rho[i] * f_ab(r, dw(r, h, a), h)
            if numerical_density and S[i] <= thr:
                c /= S[i] * S[j]                                                  # (4.41)
            if species[j] == 0:
                out[i, 0] += c * (u[i, 0] - u[j, 0])
                out[i, 1] += c * (u[i, 1] - u[j, 1])
                out[i, 2] += c * (u[i, 2] - u[j, 2])
            else:
                out[i, 0] += c * (u[i, 0] - uw[j, 0])
                out[i, 1] += c * (u[i, 1] - uw[j, 1])
                out[i, 2] += c * (u[i, 2] - uw[j, 2])


@njit(parallel=True)
def viscous_stress(x, vol, eta, u, species, indptr, indices, h, dim, out, grad, corr):
    """M_a = sigma_a L_a for liquid particles (zero for others), flattened row-major into
    ``out`` (n, 9): the velocity gradient G_a = sum_b V_b (u_b - u_a) (x) L_a grad W_ab over
    liquid neighbours (Eqs. 4.13, 4.26: exact for a linear field at any arrangement, free
    surfaces included), the viscous stress sigma_a = eta_a (G_a + G_a^T) of a Newtonian
    incompressible liquid, and the correction matrix L_a (4.27) over the same neighbours.
    G itself goes into ``grad`` (n, 9) and L into ``corr`` (n, 9), row-major, unless ``grad``
    has no rows."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    keep = grad.shape[0] > 0
    for i in prange(n):
        for k in range(9):
            out[i, k] = 0.0
            if keep:
                grad[i, k] = 0.0
        if species[i] != 0:
            continue
        m = np.zeros((3, 3))
        g = np.zeros((3, 3))      # sum_b V_b (u_b - u_a) (x) grad W_ab, uncorrected
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if species[j] != 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0:
                continue
            c = vol[j] * dw(r, h, a) / r       # grad W_ab = c (x_a - x_b) / V_b
            w0, w1, w2 = c * d0, c * d1, c * d2
            for q in range(3):
                dq = -(d0 if q == 0 else (d1 if q == 1 else d2))     # (x_b - x_a)_q
                duq = u[j, q] - u[i, q]
                m[0, q] += w0 * dq
                m[1, q] += w1 * dq
                m[2, q] += w2 * dq
                g[q, 0] += duq * w0
                g[q, 1] += duq * w1
                g[q, 2] += duq * w2
        L = np.empty((3, 3))
        _inv3(m, L)
        G = np.zeros((3, 3))      # G_qk = sum_l g_ql L_kl: the corrected d u_q / d x_k
        for q in range(3):
            for k in range(3):
                G[q, k] = g[q, 0] * L[k, 0] + g[q, 1] * L[k, 1] + g[q, 2] * L[k, 2]
        for q in range(3):        # M = eta (G + G^T) L
            for k in range(3):
                acc = 0.0
                for l in range(3):
                    acc += (G[q, l] + G[l, q]) * L[l, k]
                out[i, 3 * q + k] = eta[i] * acc
                if keep:
                    grad[i, 3 * q + k] = G[q, k]
                    corr[i, 3 * q + k] = L[q, k]


@njit(parallel=True)
def stress_divergence(x, vol, rho, eta, u, species, M, grad, corr, s, indptr, indices, h, dim,
                      out):
    """Adds (1/rho_a) sum_b V_b (M_a + M_b) grad W_ab over liquid neighbours to ``out``: the
    divergence of the viscous stress in the form whose work is exactly -sum_a V_a
    sigma_a : G_a (M = sigma L from :func:`viscous_stress`), so the discrete dissipation is
    2 eta e:e and a free surface, whose missing neighbours carry no stress, is traction-free.

    With s > 0 (``stress_stabilisation``, docs/flow.md) it then adds s (D_a - T_a), in the
    same pair loop: two Laplacians of the velocity, both exact (zero) for a linear field at
    any arrangement, free surfaces included, that differ in what they see of a
    layer-to-layer zig-zag, the stress form's near-null mode.  D_a is the Morris sum 4.38
    made exact for linear fields with the gradient G (``grad``, ghosts included) and the
    correction matrix L (``corr``, owned rows) of :func:`viscous_stress`,
    sum_b V_b (eta_a + eta_b) / rho_a F_ab ((u_a - u_b) + G_a (x_b - x_a)) (F_ab of Eq. 4.19),
    which damps the zig-zag as 4.38 does; T_a is the corrected divergence (4.26-4.27) of
    eta G over the same neighbours, (1/rho_a) sum_b V_b ((eta G)_b - (eta G)_a) L_a grad W_ab,
    which, like the stress form's two derivative passes, barely sees it.  In the bulk both
    tend to div(eta grad u).  With s = 0, ``eta``, ``u``, ``grad`` and ``corr`` are not read."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    stab = s > 0.0
    for i in prange(n):
        if species[i] != 0:
            continue
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        t0 = 0.0                  # sum_b ((eta G)_b - (eta G)_a)_qk (L_a V_b grad W_ab)_k
        t1 = 0.0
        t2 = 0.0
        ms0 = 0.0                 # sum_b K_ab ((u_a - u_b) + G_a (x_b - x_a))
        ms1 = 0.0
        ms2 = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if species[j] != 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0:
                continue
            dwr = dw(r, h, a)
            c = vol[j] * dwr / r
            w0, w1, w2 = c * d0, c * d1, c * d2
            f0 += (M[i, 0] + M[j, 0]) * w0 + (M[i, 1] + M[j, 1]) * w1 + (M[i, 2] + M[j, 2]) * w2
            f1 += (M[i, 3] + M[j, 3]) * w0 + (M[i, 4] + M[j, 4]) * w1 + (M[i, 5] + M[j, 5]) * w2
            f2 += (M[i, 6] + M[j, 6]) * w0 + (M[i, 7] + M[j, 7]) * w1 + (M[i, 8] + M[j, 8]) * w2
            if not stab:
                continue
            g0 = c * (corr[i, 0] * d0 + corr[i, 1] * d1 + corr[i, 2] * d2)     # L_a grad W
            g1 = c * (corr[i, 3] * d0 + corr[i, 4] * d1 + corr[i, 5] * d2)
            g2 = c * (corr[i, 6] * d0 + corr[i, 7] * d1 + corr[i, 8] * d2)
            t0 += ((eta[j] * grad[j, 0] - eta[i] * grad[i, 0]) * g0
                   + (eta[j] * grad[j, 1] - eta[i] * grad[i, 1]) * g1
                   + (eta[j] * grad[j, 2] - eta[i] * grad[i, 2]) * g2)
            t1 += ((eta[j] * grad[j, 3] - eta[i] * grad[i, 3]) * g0
                   + (eta[j] * grad[j, 4] - eta[i] * grad[i, 4]) * g1
                   + (eta[j] * grad[j, 5] - eta[i] * grad[i, 5]) * g2)
            t2 += ((eta[j] * grad[j, 6] - eta[i] * grad[i, 6]) * g0
                   + (eta[j] * grad[j, 7] - eta[i] * grad[i, 7]) * g1
                   + (eta[j] * grad[j, 8] - eta[i] * grad[i, 8]) * g2)
            k_ab = vol[j] * (eta[i] + eta[j]) / rho[i] * f_ab(r, dwr, h)
            # x_b - x_a = -(d0, d1, d2)
            ms0 += k_ab * (u[i, 0] - u[j, 0] - grad[i, 0] * d0 - grad[i, 1] * d1
                           - grad[i, 2] * d2)
            ms1 += k_ab * (u[i, 1] - u[j, 1] - grad[i, 3] * d0 - grad[i, 4] * d1
                           - grad[i, 5] * d2)
            ms2 += k_ab * (u[i, 2] - u[j, 2] - grad[i, 6] * d0 - grad[i, 7] * d1
                           - grad[i, 8] * d2)
        out[i, 0] += f0 / rho[i]
        out[i, 1] += f1 / rho[i]
        out[i, 2] += f2 / rho[i]
        if stab:
            out[i, 0] += s * (ms0 - t0 / rho[i])
            out[i, 1] += s * (ms1 - t1 / rho[i])
            out[i, 2] += s * (ms2 - t2 / rho[i])


@njit(inline="always")
def predicted(u, species, i, g, dt, hydrostatic):
    """u* of particle i in the PPE: u* itself for liquid; for solids u_w, or u_w + g dt when
    the walls balance the body force (see ppe_assemble)."""
    if hydrostatic and species[i] != 0:
        return u[i, 0] + g[0] * dt, u[i, 1] + g[1] * dt, u[i, 2] + g[2] * dt
    return u[i, 0], u[i, 1], u[i, 2]


@njit(parallel=True)
def ppe_assemble(x, vol, rho, u, p_ext, species, S, Sl, pidx, indptr, indices, h, dim, dt,
                 thr, beta0, g, hydrostatic, s_ref, relax, cols, vals):
    """CSR rows of the PPE (global columns), multiplied by -1; returns (ptr, cols, vals, rhs, kind).

    ``cols``, ``vals``: scratch rows of at least ``indptr[-1] + n`` entries
    (:class:`~parsph.solvers.csr.RowScratch`, kept by the caller between steps).

    ``kind``: 0 liquid bulk (4.48), 1 liquid free surface (4.49), 2 wall (4.68), 3 outer wall
    layer (4.49, p_o = 0), 4 other solid (4.48).  Duplicate columns (a particle reached twice
    through periodic images) are summed.

    With ``hydrostatic`` the walls take part as if they had been given the body force ``g`` in
    the prediction and were then held by their own pressure: their predicted velocity is
    u_w + g dt in every divergence, and the wall row (4.68) balances p_w - p_l against the
    body force, sum_l c_wl (p_w - p_l - rho_l g.(r_w - r_l)), as Adami et al. (2012) extrapolate
    wall pressures.  A liquid at rest then has no divergence at the wall and a linear pressure
    across it, and its pressure gradient cancels g.  ``relax`` > 0 lets a wall row resist
    compression: where liquid has come closer than the lattice spacing its Shepard sum S_w
    exceeds ``s_ref`` (the lattice value plus 0.01, a margin that a liquid at rest never
    reaches) and the row gains -relax (S_w - s_ref) / dt^2 (the
    density-invariance source of Hu & Adams (2007), applied to walls only and only to
    compression), a pressure that pushes the liquid back out of the wall."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    if cols.shape[0] < indptr[n] + n or vals.shape[0] < indptr[n] + n:
        raise ValueError("ppe_assemble: scratch rows too short")
    # row i is built in cols[indptr[i] + i : indptr[i+1] + i+1]
    length = np.zeros(n, np.int64)
    rhs = np.zeros(n)
    kind = np.zeros(n, np.int8)
    for i in prange(n):
        k = indptr[i] + i
        liquid_i = species[i] == 0
        if liquid_i:
            kd = 0 if S[i] > thr else 1
        elif Sl[i] > 1e-3:
            kd = 2
        elif S[i] <= thr:
            kd = 3
        else:
            kd = 4
        kind[i] = kd
        start = k
        cols[k] = pidx[i]
        vals[k] = 0.0
        k += 1
        diag = 0.0
        csum = 0.0
        div = 0.0
        body = 0.0
        ui0, ui1, ui2 = predicted(u, species, i, g, dt, hydrostatic)
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            if kd == 2 and species[j] != 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            dwr = dw(r, h, a)
            c = vol[j] * 4.0 / (rho[i] + rho[j]) * f_ab(r, dwr, h)
            csum += c
            if kd == 2 and hydrostatic:
                body += c * rho[j] * (g[0] * d0 + g[1] * d1 + g[2] * d2)
            if r > 0.0:
                uj0, uj1, uj2 = predicted(u, species, j, g, dt, hydrostatic)
                div += vol[j] * rho[j] / rho[i] * dwr / r * (
                    (ui0 - uj0) * d0 + (ui1 - uj1) * d1 + (ui2 - uj2) * d2)
            cols[k] = pidx[j]
            vals[k] = c  # -(-c): the row is negated
            k += 1
        b = -div / dt
        if kd == 2:
            b += body
            if S[i] > s_ref:
                b -= relax * (S[i] - s_ref) / (dt * dt)
        if kd == 1 or kd == 3:
            beta = 2.0 * beta0 / rho[i]
            po = p_ext[i] if kd == 1 else 0.0
            diag = beta
            b += po * (beta - csum)
        else:
            diag = csum
        vals[start] = -diag
        rhs[i] = -b
        length[i] = merge_row(cols, vals, start, k)   # sorted by column, duplicates summed
    ptr, out_c, out_v = compact(indptr[:n] + np.arange(n), length, cols, vals)
    return ptr, out_c, out_v, rhs, kind


@njit(parallel=True)
def surface_average(x, vol, v, species, S, thr, indptr, indices, h, dim, out):
    """The Shepard average sum_b V_b W_ab v_b / sum_b V_b W_ab of ``v`` over the free-surface
    liquid particles b (S_b <= thr) among each liquid particle's neighbours, itself included
    where it is one; 0 where there is none.  For a bulk particle next to the surface and
    v = p_o it is p_out,a of the outer-pressure gradient (module docstring); for a free-surface
    particle, the band average of the Young-Laplace pressure (``laplace_smoothing``).  Reads
    ``v`` and ``S`` of ghosts: both must be fresh."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    for i in prange(n):
        out[i] = 0.0
        if species[i] != 0:
            continue
        num = 0.0
        den = 0.0
        if S[i] <= thr:
            num = vol[i] * w0 * v[i]
            den = vol[i] * w0
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            if species[j] != 0 or S[j] > thr:
                continue
            d0, d1, d2, r = separation(x, i, j)
            c = vol[j] * w(r, h, a)
            num += c * v[j]
            den += c
        if den > 0.0:
            out[i] = num / den


@njit(parallel=True)
def pressure_accel(x, vol, rho, p, p_ext, pref, species, S, thr, indptr, indices, h, dim, out):
    """-(1/rho) grad p for liquid particles: Eq. 4.35 in the bulk with the pressures relative to
    ``pref`` (the outer pressure p_out, :func:`surface_average` of p_o, or zeros for 4.35 as
    printed), 4.36 with p_o at the surface (4.37; ``pref`` is not read there)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        out[i, 0] = 0.0
        out[i, 1] = 0.0
        out[i, 2] = 0.0
        if species[i] != 0:
            continue
        surface = S[i] <= thr
        pa = (p[i] - pref[i]) / (rho[i] * rho[i])
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0:
                continue
            mb = rho[j] * vol[j]
            if surface:
                c = mb * (p[j] - p_ext[i]) / (rho[j] * rho[j])
            else:
                c = mb * (pa + (p[j] - pref[i]) / (rho[j] * rho[j]))
            g = -c * dw(r, h, a) / r
            out[i, 0] += g * d0
            out[i, 1] += g * d1
            out[i, 2] += g * d2


def _lattice_q(h_over_dx, flat_face=False):
    """q = r/h of the neighbours of a site of a full cubic lattice within the support 2h (with
    ``flat_face``: of a site in the outermost layer of a flat face, the sites with z <= 0)."""
    m = int(np.ceil(2 * h_over_dx)) + 1
    g = np.arange(-m, m + 1, dtype=float)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    q = np.sqrt(X ** 2 + Y ** 2 + Z ** 2) / h_over_dx
    keep = (q > 0) & (q < 2.0)
    if flat_face:
        keep &= Z <= 0
    return q[keep]


def lattice_beta(h_over_dx, dx, dim=3):
    """sum_b V_b F_ab over a full cubic lattice (the full-support sum in beta of Eq. 4.49)."""
    h = h_over_dx * dx
    r = _lattice_q(h_over_dx) * h
    q = r / h
    a = 21.0 / (16.0 * np.pi * h ** 3)
    dwdr = a / h * (-5.0 * q * (1.0 - 0.5 * q) ** 3)
    return float(np.sum(dx ** 3 * r * dwdr / (r * r + 0.01 * h * h)))


def lattice_shepard(h_over_dx, flat_face=False):
    """S_a of Eq. 4.23 (self included) on a full cubic lattice at the given h/dx (with
    ``flat_face``: in the outermost layer of a flat lattice face)."""
    q = _lattice_q(h_over_dx, flat_face)
    a = 21.0 / (16.0 * np.pi * h_over_dx ** 3)   # alpha_K in units of dx (V_b = dx^3)
    return float(a * (1.0 + np.sum((1 - 0.5 * q) ** 4 * (2 * q + 1))))


def full_support(S, s_lattice):
    """Particles whose kernel support is full: S_a above 0.99 of the lattice value (a free
    surface and the layers just below it fall short)."""
    return S > 0.99 * s_lattice


def bulk_compression(run, h_over_dx):
    """(mean, largest) relative excess of the Shepard sum over its lattice value among the
    liquid particles with full support, over all ranks of a case's ``report(run)``.  The
    liquid's volume is its particle count times the particle volume, so a compressed liquid
    shows as S above the lattice value."""
    S = run.field("shepard", "liquid")
    s0 = lattice_shepard(h_over_dx)
    full = full_support(S, s0)
    mean = run.sum(np.sum(S[full] - s0)) / max(run.sum(np.sum(full)), 1) / s0
    largest = run.max(np.max(S[full] - s0) if full.any() else 0.0) / s0
    return mean, largest


class IncompressibleFlow(Term):
    name = "flow"
    material_properties = ("rho", "eta")
    fields = {"u": (np.float64, 3), "u0": (np.float64, 3),
              "p": (np.float64, 1), "p_ext": (np.float64, 1), "rho": (np.float64, 1),
              "eta": (np.float64, 1), "shepard": (np.float64, 1), "shepard_l": (np.float64, 1),
              "u_wall": (np.float64, 3), "pidx": (np.int64, 1)}
    reads = ()          # refreshes its own ghosts between its phases
    writes = ("x", "u", "p")
    output = ("u", "p", "shepard")
    moves_particles = True
    manages_layout = True
    can_retry = True

    # BoomerAMG as hypre recommends for 3D problems with wide stencils (HMIS coarsening, ext+i
    # interpolation truncated to 4 entries, one level of aggressive coarsening, strength
    # threshold 0.5), smoothed by Jacobi sweeps instead of hybrid Gauss-Seidel: at 28k
    # unknowns (113 per row) HMIS/ext+i take a third of the time of hypre's defaults for one
    # or two more iterations, and the threshold with Jacobi sweeps takes 0.4-0.8 of the
    # solve time that is left at 80-360 entries per row (h = 1.5 and 2 dx; set-up plus solve
    # 4-39 % less; docs/performance.md).  Options apply only to the hypre PC.
    PPE_DEFAULTS = {"ksp_type": "bcgs", "pc_type": "hypre", "ksp_rtol": 1e-8, "ksp_max_it": 1000,
                    "pc_hypre_boomeramg_coarsen_type": "HMIS",
                    "pc_hypre_boomeramg_interp_type": "ext+i",
                    "pc_hypre_boomeramg_P_max": 4, "pc_hypre_boomeramg_agg_nl": 1,
                    "pc_hypre_boomeramg_strong_threshold": 0.5,
                    "pc_hypre_boomeramg_relax_type_all": "Jacobi"}

    def __init__(self, scene):
        super().__init__(scene)
        self.rows = RowScratch()      # the PPE assembly's scratch rows, kept between steps
        gravity = getattr(scene, "gravity", (0.0, 0.0, 0.0))
        self.gravity_of_t = gravity if callable(gravity) else None
        self.g = np.asarray(gravity(0.0) if callable(gravity) else gravity, float)
        self.thr = float(getattr(scene, "free_surface_shepard", 0.95))
        self.hysteresis = getattr(scene, "free_surface_hysteresis", 0.0)
        self.hysteresis = self.hysteresis if self.hysteresis is not None else 0.0
        # "4.41" given on the command line arrives as a number
        self.viscosity = str(getattr(scene, "viscosity", "4.38"))
        self.numerical_density = self.viscosity == "4.41"
        self.stress_form = self.viscosity == "stress"
        self.stress_blend = getattr(scene, "stress_blend", 0.0)
        self.stress_stabilisation = getattr(scene, "stress_stabilisation", 0.0)
        self.beta0 = lattice_beta(scene.h_over_dx, float(scene.dx), scene.dim)
        self.s_lattice = lattice_shepard(scene.h_over_dx)
        self.s_ref = self.s_lattice + 0.01
        self.hydrostatic_walls = getattr(scene, "wall_pressure", "hydrostatic") == "hydrostatic"
        self.wall_relaxation = float(getattr(scene, "wall_relaxation", 0.5))
        self.shifting = float(getattr(scene, "shifting", 0.0))
        self.shifting_surface = getattr(scene, "shifting_surface", "fixed")
        self.shifting_pairing = float(getattr(scene, "shifting_pairing", 0.0))
        self.dx = float(scene.dx)
        if self.shifting > 0 and self.shifting_surface == "tangential":
            # the liquid normals of the tangential shift (their ghosts are smoothed over)
            self.fields = dict(type(self).fields, shift_n=(np.float64, 3))
        if self.stress_form:      # sigma L of the stress divergence, the walls' odd image
            self.fields = dict(self.fields, visc_stress=(np.float64, 9),
                               wall_depth=(np.float64, 1), wall_normal=(np.float64, 3),
                               wall_imaged=(np.int8, 1))
            if self._stabilised():      # the velocity gradient G for the stabiliser
                self.fields = dict(self.fields, visc_grad=(np.float64, 9))
        self._wall_geometry = None
        if self._held():          # the rows' classification and the last step's free surface
            self.fields = dict(self.fields, shepard_row=(np.float64, 1),
                               free_surface=(np.int8, 1))
        self.pressure_gradient = getattr(scene, "pressure_gradient", "outer")
        # energy budget (scene setting ``energy_budget``): the work of each acceleration
        self.budget = bool(getattr(scene, "energy_budget", False))
        self.work = dict.fromkeys(self.BUDGET, 0.0) if self.budget else None
        self.relative_to_outer = self.pressure_gradient == "outer"
        self.solver = None
        self.interface_terms = []
        self.sets_p_o = False         # a registered term writes p_o (p_ext): the outer pressure
        self.a_max = float(np.linalg.norm(self.g))
        self.last = {}
        self.last_closed = False
        self.last_surface_rows = 0
        self.stats = {"solves": 0, "iterations": 0, "iterations_max": 0, "assemble_s": 0.0,
                      "solve_s": 0.0, "retries": 0, "closed_solves": 0}
        if self._held():
            self.stats["held_rows_max"] = 0

    def _held(self):
        """Whether free-surface rows are held with a hysteresis (``free_surface_hysteresis``)."""
        h = self.hysteresis
        return isinstance(h, (int, float)) and not isinstance(h, bool) and h > 0

    def row_shepard(self, particles):
        """The Shepard sums the rows are classified by, owned and ghosts: a liquid particle
        with a value <= the threshold ``thr`` is a free-surface row (4.49).  ``shepard``
        itself, or with ``free_surface_hysteresis`` the field ``shepard_row`` (module
        docstring).  Valid after the flow's Shepard sums of the step, at r*."""
        return particles["shepard_row"] if self._held() else particles["shepard"]

    def _classify(self, p, S, liquid):
        """The step's free-surface rows with the hysteresis: ``shepard_row`` is S, or the
        threshold for a liquid particle that was a free-surface row in the last step and whose
        S is at most ``thr`` + delta now; ``free_surface`` keeps the rows for the next step."""
        row = p.owned("shepard_row")
        fs = p.owned("free_surface")
        row[:] = S
        held = liquid & (fs == 1) & (S > self.thr) & (S <= self.thr + self.hysteresis)
        row[held] = self.thr
        fs[:] = (liquid & (row <= self.thr)).astype(np.int8)
        self.stats["held_rows_max"] = max(self.stats["held_rows_max"], int(held.sum()))
        return row

    # the energy budget: the work of 4.38 (or the stress form), of the interface terms
    # (f_sigma of 4.59), of the body force and of the pressure (4.35-4.37), and the kinetic
    # energy of the liquid
    BUDGET = ("viscous_J", "interface_J", "body_J", "pressure_J", "kinetic_J")

    def add_interface_term(self, term):
        """Register a term whose ``interface(ctx, nb, S, Sl, acc, shared)`` adds surface
        accelerations to ``acc`` and/or writes ``p_ext`` at r* in every step (module docstring);
        a term that writes ``p_ext`` says so with ``sets_outer_pressure``."""
        self.interface_terms.append(term)
        self.sets_p_o = self.sets_p_o or bool(getattr(term, "sets_outer_pressure", False))

    def initialise(self, particles, scene):
        if self._wall_geometry is not None:      # by gid: the index in the generated lattice
            gid = particles.owned("gid")
            particles.owned("wall_depth")[:] = self._wall_geometry[0][gid]
            particles.owned("wall_normal")[:] = self._wall_geometry[1][gid]
        blocks = particles.owned("block")
        for bi, b in enumerate(scene.blocks):
            sel = blocks == bi
            if sel.any():
                for prop in ("rho", "eta"):
                    particles.owned(prop)[sel] = b.material.value(prop, n=int(sel.sum()))

    def check(self, scene, generated):
        if not np.any(generated["species"] == LIQUID):
            raise InputError("blocks", "at least one liquid block for physics 'flow'",
                             "only solid and wall particles")
        if self.viscosity not in ("4.38", "4.41", "stress"):
            raise InputError("viscosity", "'4.38' (the default), '4.41' (numerical density at "
                             "the free surface) or 'stress' (the stress divergence between "
                             "liquid particles)", repr(scene.viscosity))
        if getattr(scene, "wall_pressure", "hydrostatic") not in ("hydrostatic", "4.68"):
            raise InputError("wall_pressure", "'hydrostatic' (the default: wall rows balance the "
                             "body force) or '4.68' (the thesis's wall rows as printed)",
                             repr(scene.wall_pressure))
        if getattr(scene, "energy_budget", False) not in (True, False):
            raise InputError("energy_budget", "True or False", repr(scene.energy_budget))
        if self.pressure_gradient not in ("outer", "4.35"):
            raise InputError("pressure_gradient", "'outer' (the default: the bulk gradient 4.35 "
                             "relative to the free surface's p_o) or '4.35' (as printed)",
                             repr(self.pressure_gradient))
        if not (np.isfinite(self.wall_relaxation) and 0.0 <= self.wall_relaxation <= 1.0):
            raise InputError("wall_relaxation", "a number in [0, 1]", self.wall_relaxation)
        if not (np.isfinite(self.shifting) and 0.0 <= self.shifting <= 6.0):
            raise InputError("shifting", "Lind's coefficient A in [0, 6] (0 = off)", self.shifting)
        if self.shifting_surface not in ("fixed", "tangential"):
            raise InputError("shifting_surface", "'fixed' (the default: particles without full "
                             "support keep their place) or 'tangential' (they move along the "
                             "surface)", repr(self.shifting_surface))
        if not (np.isfinite(self.shifting_pairing) and 0.0 <= self.shifting_pairing <= 1.0):
            raise InputError("shifting_pairing", "the anti-pairing factor R in [0, 1] (0 = off; "
                             "Lind et al. use 0.2)", self.shifting_pairing)
        if not 0.0 < self.thr < 1.5:
            raise InputError("free_surface_shepard", "a Shepard threshold between 0 and 1.5",
                             self.thr)
        hy = self.hysteresis
        if (isinstance(hy, bool) or not isinstance(hy, (int, float)) or not np.isfinite(hy)
                or not 0.0 <= hy < 1.0):
            raise InputError("free_surface_hysteresis", "a Shepard margin in [0, 1) (0 = off, "
                             "the thesis)", repr(hy))
        if self.g.shape != (3,) or not np.all(np.isfinite(self.g)):
            raise InputError("gravity", "three finite components (or a function of t giving "
                             "them)", tuple(np.ravel(self.g)))
        for name, what in (("stress_blend", "a share in [0, 1] of the Morris sum 4.38 mixed "
                                            "into the stress form"),
                           ("stress_stabilisation", "a weight in [0, 1] of the stress form's "
                                                    "stabiliser (0 = off)")):
            c = getattr(self, name)
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not 0.0 <= c <= 1.0:
                raise InputError(name, what, repr(c))
            if c > 0 and not self.stress_form:
                raise InputError(name, "0 unless viscosity = 'stress' (it modifies the stress "
                                 "form)", repr(c))
        if self.stress_form:
            from .wall_image import wall_geometry

            try:
                self._wall_geometry = wall_geometry(scene, generated)
            except ValueError as exc:
                raise InputError("viscosity", "'stress' with particles on the scene's lattice "
                                 "(the walls' depth comes from it)", str(exc)) from exc
        self._check_petsc_options()

    def _check_petsc_options(self):
        """Options PETSc rejects (an unknown solver type, say) stop the run before its first
        step; the KSP is created on one process only, so no rank can hang here."""
        from ..solvers.options import apply_defaults, command_line, petsc

        PETSc = petsc()
        apply_defaults("ppe_", self.PPE_DEFAULTS)
        ksp = PETSc.KSP().create(comm=PETSc.COMM_SELF)
        try:
            ksp.setOptionsPrefix("ppe_")
            A = PETSc.Mat().createAIJ(size=(1, 1), nnz=1, comm=PETSc.COMM_SELF)
            A.setValue(0, 0, 1.0)
            A.assemble()
            ksp.setOperators(A)
            ksp.setFromOptions()
            ksp.setUp()
            A.destroy()
        except PETSc.Error as exc:
            given = " ".join(a for a in command_line() if a.startswith("-ppe_") or not a.startswith("-"))
            raise InputError("PETSc options (prefix ppe_)", "options PETSc accepts",
                             f"PETSc error {exc.ierr} for '{given}'") from exc
        finally:
            ksp.destroy()

    def dt_limit(self, particles):
        liquid = particles.owned("species") == LIQUID
        if not liquid.any():
            return np.inf
        h = self.scene.h
        rho = particles.owned("rho")[liquid]
        eta = particles.owned("eta")[liquid]
        lim = float(np.min(h * h * rho / (2.0 * eta)))
        umax = float(np.max(np.linalg.norm(particles.owned("u")[liquid], axis=1)))
        if umax > 0:
            lim = min(lim, h / umax)
        if self.a_max > 0:
            lim = min(lim, math.sqrt(h / self.a_max))
        # The conservative gradient (4.35) turns a pressure level p into a stiffness between
        # neighbours, (p_a + p_b) grad W: explicit in time, it needs dt below 2h / sqrt(p/rho)
        # (times cfl), or a deep column oscillates at its floor (docs/flow.md).
        pr = float(np.max(np.abs(particles.owned("p")[liquid]) / rho))
        if pr > 0:
            lim = min(lim, 2.0 * h / math.sqrt(pr))
        return lim

    def step(self, ctx, dt):
        if self.solver is None:
            self.solver = ctx.linear_solver("ppe_", self.PPE_DEFAULTS)
        if self.gravity_of_t is not None:      # the body force of this step, at its start
            g = np.asarray(self.gravity_of_t(ctx.time), float)
            if g.shape != (3,) or not np.all(np.isfinite(g)):
                raise SimulationError(f"gravity({ctx.time:g}) gave {g!r}: expected three "
                                      "finite numbers")
            self.g = g
        p = ctx.particles
        liquid = p.owned("species") == LIQUID
        p.owned("u0")[:] = p.owned("u")
        x = p.owned("x")
        x[liquid] += dt * p.owned("u0")[liquid]                                    # (4.58)
        nb = ctx.update_layout()
        p = ctx.particles
        n = p.n_own
        liquid = p.owned("species") == LIQUID
        ctx.refresh(["species", "rho", "eta", "u"])
        h, dim = ctx.h, ctx.dim
        S, Sl = p.owned("shepard"), p.owned("shepard_l")
        shepard_split(p["x"], p["vol"], p["species"], nb.indptr, nb.indices, h, dim, S, Sl)
        held = self._held()
        S_row = self._classify(p, S, liquid) if held else S      # the rows' classification
        # the interface terms and the outer pressure classify neighbours by their S
        ctx.refresh((["shepard_l", "shepard"] + (["shepard_row"] if held else []))
                    if self.numerical_density or self.interface_terms else ["shepard_l"])
        wall_velocity(p["x"], p["vol"], p["u"], p["species"], p["shepard_l"], nb.indptr,
                      nb.indices, h, dim, p["u_wall"][:n])
        ctx.refresh(["u_wall"])
        acc = np.empty((n, 3))
        if not self.stress_form:
            viscous_accel(p["x"], p["vol"], p["rho"], p["eta"], p["u"], p["u_wall"],
                          p["species"], p["shepard"], self.thr, self.numerical_density, True,
                          nb.indptr, nb.indices, h, dim, acc)
        else:
            c = float(self.stress_blend)
            if c > 0.0:     # (1 - c) stress form + c 4.38 (docs/flow.md, a zig-zag); 4.38
                # first, while u_wall holds u~ (the stress form writes the walls' image there)
                morris = np.empty((n, 3))
                viscous_accel(p["x"], p["vol"], p["rho"], p["eta"], p["u"], p["u_wall"],
                              p["species"], p["shepard"], self.thr, self.numerical_density,
                              True, nb.indptr, nb.indices, h, dim, morris)
            with ctx.timers("viscous_stress"):     # its own timer (also inside "flow")
                self._stress_form(ctx, p, nb, n, h, dim, acc)
            if c > 0.0:
                acc *= 1.0 - c
                acc += c * morris
        acc_visc = acc.copy() if self.budget else None
        if self.interface_terms:
            p.owned("p_ext")[:] = 0.0
            shared = {}
            for term in self.interface_terms:
                with ctx.timers(term.name):     # the term's own timer (also inside "flow")
                    term.interface(ctx, nb, S, Sl, acc, shared)
        acc_int = acc - acc_visc if self.budget else None
        u = p.owned("u")
        u[liquid] = p.owned("u0")[liquid] + dt * (acc[liquid] + self.g)             # (4.59)
        ctx.refresh(["u"])
        offset, n_global = ctx.numbering(n)
        p.owned("pidx")[:] = offset + np.arange(n)
        ctx.refresh(["pidx", "p_ext"])
        ptr, cols, vals, rhs, kind = ppe_assemble(
            p["x"], p["vol"], p["rho"], p["u"], p["p_ext"], p["species"], S_row, Sl, p["pidx"],
            nb.indptr, nb.indices, h, dim, dt, self.thr, self.beta0, self.g, self.hydrostatic_walls,
            self.s_ref, self.wall_relaxation,
            *self.rows.for_rows(nb.indptr, self.solver.index_dtype))
        # A liquid without any free-surface row, enclosed by walls whose rows (4.68) see only
        # liquid, is a pure Neumann problem: its pressure is fixed only up to a constant.
        # Then the right-hand side is projected onto the range (zero mean over the block), the
        # constant is declared as the matrix's null space, and the level is set so that the
        # lowest pressure of the block is p_o = 0 (a positive pressure field keeps the
        # conservative gradient of Eq. 4.35 free of tensile clumping).
        block = (kind == 0) | (kind == 2)
        surface_rows = ctx.reduce.isum(int(np.sum(kind == 1)))    # liquid rows of 4.49
        closed = surface_rows == 0
        nullspace = None
        if closed:
            nb_block = ctx.reduce.isum(int(block.sum()))
            rhs[block] -= ctx.reduce.sum(float(rhs[block].sum())) / nb_block
            nullspace = block
        try:
            sol, info = self.solver.solve(n, n_global, ptr, cols, vals, rhs, p.owned("p"),
                                          nullspace=nullspace)
        except SolveFailed as exc:
            self.stats["retries"] += 1
            raise RetryStep(str(exc)) from exc
        if closed:
            low = ctx.reduce.min(float(sol[block].min()) if block.any() else np.inf)
            sol[block] -= low
        p.owned("p")[:] = sol
        self.last = info
        self.last_closed = closed
        self.last_surface_rows = int(surface_rows)
        self.stats["closed_solves"] += int(closed)
        st = self.stats
        st["solves"] += 1
        st["iterations"] += info["iterations"]
        st["iterations_max"] = max(st["iterations_max"], info["iterations"])
        st["assemble_s"] += info["assemble_s"]
        st["solve_s"] += info["solve_s"]
        ctx.refresh(["p"])
        # p_out: zero unless a term sets p_o (p_ext itself is then zero: no allocation, no
        # pair loop)
        p_out = p.owned("p_ext")
        if self.sets_p_o:
            p_out = np.zeros(n)
            if self.relative_to_outer:
                surface_average(p["x"], p["vol"], p["p_ext"], p["species"],
                                self.row_shepard(p), self.thr, nb.indptr, nb.indices, h, dim,
                                p_out)
        pressure_accel(p["x"], p["vol"], p["rho"], p["p"], p["p_ext"], p_out, p["species"],
                       S_row, self.thr, nb.indptr, nb.indices, h, dim, acc)
        u[liquid] += dt * acc[liquid]                                                # (4.60)
        if self.budget:
            self._add_work(ctx, p, liquid, dt, acc_visc, acc_int, acc)
        # (4.61) r^{n+1} = r^n + (u^n + u^{n+1}) dt/2 = r* + (u^{n+1} - u^n) dt/2, written from
        # r* so that positions wrapped on periodic axes by update_layout stay wrapped
        x = p.owned("x")
        x[liquid] += 0.5 * dt * (u[liquid] - p.owned("u0")[liquid])
        if self.shifting > 0:
            self._shift(ctx, p, nb, liquid, S, dt)
        du = (u[liquid] - p.owned("u0")[liquid]) / dt
        local = float(np.max(np.linalg.norm(du, axis=1))) if len(du) else 0.0
        self.a_max = max(float(np.linalg.norm(self.g)), ctx.reduce.max(local))
        if not np.all(np.isfinite(sol)):
            raise SimulationError("the pressure solution is not finite")

    def _stress_form(self, ctx, p, nb, n, h, dim, acc):
        """The viscous acceleration of ``viscosity="stress"``: the stress divergence over the
        liquid and the wall particles that carry the odd image of its velocity
        (:mod:`parsph.physics.wall_image`); the Morris sum 4.38 with u~ over the other
        non-liquid neighbours (solid particles, walls out of the liquid's reach); with
        ``stress_stabilisation`` = s > 0, plus the stabiliser of :func:`stress_divergence` (its
        gradient G in the field ``visc_grad``, whose ghosts it refreshes)."""
        from .wall_image import wall_image

        wall_image(p["x"], p["vol"], p["u"], p["species"], p["wall_depth"], p["wall_normal"],
                   nb.indptr, nb.indices, h, dim, self.dx, p["u_wall"][:n],
                   p["wall_imaged"][:n])
        ctx.refresh(["u_wall", "wall_imaged"])
        imaged = p["wall_imaged"] == 1
        # the imaged walls join the liquid in the stress form and leave the Morris sum
        sp = np.where(imaged, np.int8(LIQUID), p["species"]).astype(np.int8)
        u_mix = np.where(imaged[:, None], p["u_wall"], p["u"])
        viscous_accel(p["x"], p["vol"], p["rho"], p["eta"], p["u"], p["u_wall"], sp,
                      p["shepard"], self.thr, self.numerical_density, False,
                      nb.indptr, nb.indices, h, dim, acc)
        s = float(self.stress_stabilisation)           # checked: 0 <= s <= 1
        grad = p["visc_grad"] if s > 0 else np.empty((0, 9))
        corr = np.empty((n, 9)) if s > 0 else grad        # L, owned rows only
        viscous_stress(p["x"], p["vol"], p["eta"], u_mix, sp, nb.indptr, nb.indices, h, dim,
                       p["visc_stress"][:n], grad[:n], corr)
        ctx.refresh(["visc_stress"] + (["visc_grad"] if s > 0 else []))
        stress_divergence(p["x"], p["vol"], p["rho"], p["eta"], u_mix, sp, p["visc_stress"],
                          grad, corr, s, nb.indptr, nb.indices, h, dim, acc)

    def _stabilised(self):
        """Whether the stress form takes the stabiliser of :func:`stress_divergence` (a
        number > 0; a bad value is left for ``check`` to reject)."""
        s = self.stress_stabilisation
        return (self.stress_form and isinstance(s, (int, float)) and not isinstance(s, bool)
                and s > 0)

    def _add_work(self, ctx, p, liquid, dt, a_visc, a_int, a_p):
        """The step's work of each acceleration, m_a u_mid,a . a dt summed over the liquid with
        u_mid = (u^n + u^{n+1}) / 2, added to the run's sums: the four add up to the change of
        the kinetic energy (``kinetic_J``, the liquid's at the step's end) exactly, since
        u^{n+1} - u^n is dt times their sum (Eqs. 4.59, 4.60)."""
        m = (p.owned("vol") * p.owned("rho"))[liquid][:, None]
        u1 = p.owned("u")[liquid]
        um = 0.5 * (p.owned("u0")[liquid] + u1) * m * dt
        local = [float(np.sum(um * a)) for a in (a_visc[liquid], a_int[liquid], self.g[None, :],
                                                  a_p[liquid])]
        local.append(float(np.sum(0.5 * m * u1 ** 2)))
        total = ctx.reduce.sum(np.array(local))                 # one reduction for all five
        for key, v in zip(self.BUDGET[:4], total[:4]):          # the works, summed over steps
            self.work[key] += float(v)
        self.work["kinetic_J"] = float(total[4])

    def _shift(self, ctx, p, nb, liquid, S, dt):
        """Particle shifting after Lind et al. (2012), not in the thesis: delta r = -D grad C
        with D = A h |u|_max dt (A = the scene's ``shifting``, |u|_max the largest liquid speed)
        and grad C = sum_b V_b (1 + R (W_ab/W(dx))^4) grad W_ab over liquid and wall
        neighbours (R = ``shifting_pairing``, Monaghan's anti-pairing factor that Lind et al.
        add; 0 by default).  It keeps a sheared lattice from buckling (the Poiseuille channel
        goes unstable at t = 32 s without it, docs/flow.md).  Particles with full support
        (S_a above 0.99 of the lattice value) move by the whole delta r.  The others, a free
        surface and the layers below it, keep their positions (``shifting_surface`` "fixed")
        or move along the surface ("tangential", Lind et al.'s free-surface treatment): the
        component of delta r along their Shepard-smoothed liquid normal n~ (Eqs. 6.4-6.5,
        without a threshold) is removed, so that the surface neither moves out nor in."""
        ctx.refresh(["x"])
        n = p.n_own
        grad = np.empty((n, 3))
        shifting_gradient(p["x"], p["vol"], p["species"], NEIGHBOURS_ALL, nb.indptr, nb.indices,
                          ctx.h, ctx.dim, self.dx, self.shifting_pairing, grad)
        u = p.owned("u")
        local = float(np.max(np.linalg.norm(u[liquid], axis=1))) if liquid.any() else 0.0
        umax = ctx.reduce.max(local)
        D = self.shifting * ctx.h * umax * dt
        bulk = liquid & full_support(S, self.s_lattice)
        x = p.owned("x")
        if self.shifting_surface == "tangential":
            nraw = p["shift_n"]
            raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_LIQUID, True, nb.indptr,
                        nb.indices, ctx.h, ctx.dim, nraw[:n])                         # (6.4)
            ctx.refresh(["shift_n"])
            nhat = np.empty((n, 3))
            nmag = np.empty(n)
            smooth_normals(p["x"], p["vol"], p["species"], nraw, NEIGHBOURS_LIQUID, 0.0,
                           nb.indptr, nb.indices, ctx.h, ctx.dim, nhat, nmag)        # (6.5)
            edge = liquid & ~bulk & (nmag > 0)
            g = grad[edge]
            t = nhat[edge]
            x[edge] -= D * (g - np.sum(g * t, axis=1)[:, None] * t)
        x[bulk] -= D * grad[bulk]

    def state(self):
        if self.budget:
            return {"a_max": self.a_max, "work": dict(self.work)}
        return {"a_max": self.a_max}

    def restore(self, state):
        self.a_max = float(state.get("a_max", self.a_max))
        if self.budget:
            self.work.update(state.get("work", {}))

    def report(self):
        st = dict(self.stats)
        st["iterations_mean"] = st["iterations"] / st["solves"] if st["solves"] else 0.0
        st["pc_builds"] = self.solver.builds if self.solver is not None else 0
        st["pc_reused"] = self.solver.reused if self.solver is not None else 0
        st["a_max"] = self.a_max
        if self.budget:
            st.update(self.work)
        return st

    def step_record(self):
        if not self.last:
            return None
        i = self.last
        return {"iterations": i["iterations"], "residual": i["residual"],
                "converged_reason": i["reason"], "assemble_s": i["assemble_s"],
                "solve_s": i["solve_s"], "pc_rebuilt": int(i["pc_rebuilt"]),
                "closed_block": int(self.last_closed), "retries_total": self.stats["retries"],
                "surface_rows": self.last_surface_rows, **(self.work if self.budget else {})}

    def log_line(self):
        if not self.last:
            return ""
        i = self.last
        return (f"ppe: {i['iterations']} it, residual {i['residual']:.2e}, "
                f"assemble {i['assemble_s'] * 1e3:.1f} ms, solve {i['solve_s'] * 1e3:.1f} ms")
