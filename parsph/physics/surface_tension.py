"""Surface tension, wetting and Marangoni forces at free surfaces (thesis Chapter 6).

Each model is a physics a scene declares on its own; all of them need ``flow`` and hand it
their work through :meth:`~parsph.physics.flow.IncompressibleFlow.add_interface_term`: at r*,
after the viscous acceleration of Eq. 4.59, a term adds accelerations to f_sigma or writes the
external pressure p_o of free-surface particles (Eq. 6.16).  The gas is not represented by
particles.

* ``young_laplace`` (Sec. 6.1): liquid normals n^lg,1 = -sum_{b in l} V_b grad W_ab (6.4),
  smoothed with 1/S^l (6.5), discarded below ``normal_threshold`` epsilon_n (in units of 1/h,
  default 0.1) and normalised (6.6); the curvature tensor K = sum_{b in l} V_b (n_a - n_b) (x)
  L^l grad W_ab (6.7-6.9) is projected onto the tangent plane spanned by t1, t2 (6.10-6.14) and
  the mean curvature is half the sum of its eigenvalues, i.e. half the trace of the projected
  2x2 tensor (with the sign that makes a sphere of radius R have +1/R: K as printed is -grad n).
  The Laplace pressure sigma kappa (1 + 1/S^l) (6.15) becomes p_o = p_amb + Delta p' (6.16) of
  every liquid particle with S_a <= ``free_surface_shepard``.  No force is applied.  With
  ``laplace_smoothing`` (True, the default; not in the thesis) p_o is the Shepard average of
  Delta p' over the particle's free-surface liquid neighbours (self included): the free-surface
  band is two to three particles deep and Delta p' differs between its layers (through the
  (1 + 1/S) of 6.15 and the curvature of the layer's own level set); unsmoothed, the layers are
  pushed against each other and pair up (docs/surface_tension.md, "Free-surface clumping").
* ``csf`` (Sec. 6.2): the curvature is the divergence of the unit normals with the liquid-only
  corrected gradient, kappa = -1/2 sum_{b in l} V_b (n_a - n_b) . L^l grad W_ab (6.51), and the
  force f = -(1 + 1/S^n) (sigma/rho) kappa n^ |n~| (6.28, 6.29) acts on liquid particles with a
  kept normal.  The printed 6.24-6.28 give +; with n^ pointing out of the liquid and kappa > 0
  on a convex surface that force would point outwards (a drop's inside pressure would be
  negative), so the sign here is the one that pulls a convex surface in.  |n~| is the smoothed
  normal's length (zero where discarded), the delta function of Eq. 6.26.
* ``wetting`` (Sec. 6.2.1, with ``csf``): contact angles ``contact_angle`` Theta_inf and, for
  Theta_inf <= 90 degrees, ``contact_angle_solid`` Theta_inf^s (Table 6.1; both in degrees).
  See :mod:`parsph.physics.wetting`.
* ``marangoni`` (Sec. 6.2.2, with ``heat``): f = sigma_T/(rho dx) (grad T - (grad T . n^) n^)
  (6.54-6.56) on the interfacial layer, off where S^s_a > 0.5: :mod:`parsph.physics.marangoni`.

The surface-tension limit of Eq. 4.66, sqrt(h^3 rho / (2 pi sigma)), joins the CFL of every
term that uses sigma.
"""
import math
import time

import numpy as np

from ..errors import InputError
from ..jit import njit, prange
from ..kernels.operators import (NEIGHBOURS_ALL, NEIGHBOURS_LIQUID,  # noqa: F401 (re-exported)
                                 NEIGHBOURS_SOLID, _inv3, raw_normals, smooth_normals)
from ..kernels.wendland import alpha, dw, separation, w
from ..scene import SPECIES
from .flow import lattice_shepard, surface_average
from .base import Term

LIQUID = SPECIES["liquid"]
# what the normal models of Eqs. 6.4-6.14 / 6.51 allocate (young_laplace, csf, wetting)
NORMAL_FIELDS = {"n_raw": (np.float64, 3), "n_hat": (np.float64, 3), "n_mag": (np.float64, 1),
                 "curvature": (np.float64, 1), "shepard_n": (np.float64, 1)}



@njit(inline="always")
def _tangent_trace(n0, n1, n2, K):
    """t1.K t1 + t2.K t2 with t1, t2 of Eqs. 6.10-6.12: the trace of K' = T^T K T (6.13, 6.14)
    without its normal row and column, i.e. the sum of the principal curvatures' eigenvalues."""
    # t1 = n x (0, 1, 0) = (-n2, 0, n0), or n x (1, 0, 0) = (0, n2, -n1)
    t0, t1_, t2 = -n2, 0.0, n0
    if math.sqrt(t0 * t0 + t2 * t2) <= 0.01:
        t0, t1_, t2 = 0.0, n2, -n1
    m = math.sqrt(t0 * t0 + t1_ * t1_ + t2 * t2)
    t0 /= m
    t1_ /= m
    t2 /= m
    # t2 = n x t1
    s0 = n1 * t2 - n2 * t1_
    s1 = n2 * t0 - n0 * t2
    s2 = n0 * t1_ - n1 * t0
    m = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    s0 /= m
    s1 /= m
    s2 /= m
    tr = 0.0
    for (u0, u1, u2) in ((t0, t1_, t2), (s0, s1, s2)):
        tr += (u0 * (K[0, 0] * u0 + K[0, 1] * u1 + K[0, 2] * u2)
               + u1 * (K[1, 0] * u0 + K[1, 1] * u1 + K[1, 2] * u2)
               + u2 * (K[2, 0] * u0 + K[2, 1] * u1 + K[2, 2] * u2))
    return tr


@njit(parallel=True)
def liquid_curvature(x, vol, species, nhat, nmag, tangent, indptr, indices, h, dim, kappa, Sn):
    """Mean curvature of liquid particles with a kept normal, from liquid neighbours only.

    K = sum_{b in l} V_b (n^_a - n^_b) (x) L^l grad W_ab (6.7, 6.8) with L^l of Eq. 6.9; with
    ``tangent`` kappa = -1/2 (t1.K t1 + t2.K t2) (6.10-6.14, Young-Laplace), else the
    divergence kappa = -1/2 tr K (6.51, CSF).  A sphere of radius R gives +1/R.  ``Sn`` is
    S^n_a, the Shepard sum over particles with a kept normal (6.29), self included.

    The divergence sums over the liquid neighbours with a kept normal, b in Omega^n (their
    zero normals would add a radial jump), and its correction matrix is taken over the same
    neighbours, L^n = (sum_{b in Omega^n} V_b (x_b - x_a) (x) grad W_ab)^-1: the sum is then
    exact for a linear normal field on the set it runs over.  With L^l over every liquid
    neighbour, as Eq. 6.9 reads, the inner layers of the band, whose kept neighbours lie on
    the outer side only, got 0.47-0.72 / R at depth 1.5 dx and the band's mean fell with
    resolution (0.89, 0.78, 0.75 / R at r0/dx = 10, 15, 20, h = 2 dx, epsilon_n = 0.3/h);
    with L^n 1.12, 1.04, 1.01 / R (docs/surface_tension.md)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    for i in prange(n):
        kappa[i] = 0.0
        Sn[i] = 0.0
        if species[i] != 0 or nmag[i] == 0.0:
            continue
        M = np.zeros((3, 3))
        G = np.zeros((3, 3))
        sn = vol[i] * w0
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            if species[j] != 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            if nmag[j] > 0.0:
                sn += vol[j] * w(r, h, a)
            if r == 0.0:
                continue
            c = vol[j] * dw(r, h, a) / r
            g = (c * d0, c * d1, c * d2)              # V_b grad W_ab
            e = (nhat[i, 0] - nhat[j, 0], nhat[i, 1] - nhat[j, 1], nhat[i, 2] - nhat[j, 2])
            d = (d0, d1, d2)
            if not (tangent or nmag[j] > 0.0):
                continue        # CSF: the divergence and its L over Omega^n only (docstring)
            for r_ in range(3):
                for s_ in range(3):
                    M[r_, s_] -= d[r_] * g[s_]        # (x_b - x_a) (x) V grad W  (6.9)
                    G[r_, s_] += e[r_] * g[s_]
        L = np.empty((3, 3))
        _inv3(M, L)
        K = np.zeros((3, 3))                          # K = G L^T (L is symmetric)
        for r_ in range(3):
            for s_ in range(3):
                acc = 0.0
                for k in range(3):
                    acc += G[r_, k] * L[s_, k]
                K[r_, s_] = acc
        if tangent:
            kappa[i] = -0.5 * _tangent_trace(nhat[i, 0], nhat[i, 1], nhat[i, 2], K)
        else:
            kappa[i] = -0.5 * (K[0, 0] + K[1, 1] + K[2, 2])
        Sn[i] = sn


def flat_face_shepard(h_over_dx):
    """S^l of a particle in the outermost layer of a flat face of a cubic lattice (the sites
    with z <= 0 around it, itself included): 0.650 at h = 2.5 dx, 0.688 at 2 dx."""
    return lattice_shepard(h_over_dx, flat_face=True)


def _angle(scene, key, default=None):
    val = getattr(scene, key, default)
    if val is None:
        return None
    try:
        v = float(val)
    except (TypeError, ValueError):
        v = float("nan")
    if not (np.isfinite(v) and 0.0 < v < 180.0):
        raise InputError(key, "a contact angle in degrees strictly between 0 and 180", val)
    return v


class _Interface(Term):
    """A term that works at the free surface inside the flow step (see the module docstring)."""

    requires = ("flow",)
    material_species = ("liquid", "fluid")   # walls and solids need no sigma
    SHEPARD_SCALING = True   # the (1 + 1/S) factor of Eqs. 6.15 / 6.28 (scene: shepard_scaling)
    steps = False            # the flow calls interface() inside its step (and times it)
    sets_outer_pressure = False   # writes p_o into p_ext (Eq. 6.16): the flow's outer pressure

    def __init__(self, scene):
        super().__init__(scene)
        self.flow = None
        eps = getattr(scene, "normal_threshold", 0.1)
        try:
            self.eps_h = float(eps)
        except (TypeError, ValueError):
            self.eps_h = float("nan")
        if not (np.isfinite(self.eps_h) and self.eps_h > 0.0):
            raise InputError("normal_threshold", "epsilon_n > 0 in units of 1/h (Eqs. 6.5, 6.29; "
                             "the thesis uses 0.1-0.3)", eps)
        self.eps = self.eps_h / scene.h
        scaling = getattr(scene, "shepard_scaling", None)
        if scaling is None:
            scaling = self.SHEPARD_SCALING
        if not (isinstance(scaling, (bool, np.bool_)) or scaling == "flat"):
            raise InputError("shepard_scaling", "True (the (1 + 1/S) of Eqs. 6.15 / 6.28), False "
                             "(2, Eq. 6.2) or 'flat' (2 where S^l is at least a flat lattice "
                             "face's, 1 + S_flat/S^l below)", repr(scaling))
        self.shepard_scaling = scaling if scaling == "flat" else bool(scaling)
        self.s_flat = flat_face_shepard(scene.h / scene.dx) if scaling == "flat" else None
        self.smoothing = bool(getattr(scene, "laplace_smoothing", True))
        self.stats = {"calls": 0, "time_s": 0.0, "surface_max": 0, "kept_normals_max": 0}

    def attach(self, terms):
        if "flow" not in terms:
            raise InputError("physics", f"'flow' declared with '{self.name}' (it acts on the "
                             "liquid's free surface)", repr(list(terms)))
        self.flow = terms["flow"]
        self.flow.add_interface_term(self)

    def sigma(self, particles):
        """sigma_a of the owned particles (the material's, at T where the scene has heat)."""
        blocks = particles.owned("block")
        T = particles.owned("T") if "T" in particles else None
        out = np.zeros(particles.n_own)
        for bi, b in enumerate(self.scene.blocks):
            sel = blocks == bi
            if sel.any() and b.material.has("sigma"):
                out[sel] = b.material.value("sigma", None if T is None else T[sel],
                                            n=int(sel.sum()))
        return out

    def dt_limit(self, particles):
        liquid = particles.owned("species") == LIQUID
        if not liquid.any():
            return np.inf
        sig = self.sigma(particles)[liquid]
        rho = particles.owned("rho")[liquid]
        pos = sig > 0
        if not pos.any():
            return np.inf
        h = self.scene.h
        return float(np.min(np.sqrt(h ** 3 * rho[pos] / (2.0 * np.pi * sig[pos]))))   # (4.66)

    def liquid_normals(self, ctx, nb, shared):
        """n^lg,1 (6.4-6.6) of the liquid from liquid neighbours, once per step: (n^, |n~|)."""
        if "liquid" not in shared:
            p = ctx.particles
            n = p.n_own
            raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_LIQUID, True, nb.indptr,
                        nb.indices, ctx.h, ctx.dim, p["n_raw"][:n])
            ctx.refresh(["n_raw"])
            smooth_normals(p["x"], p["vol"], p["species"], p["n_raw"], NEIGHBOURS_LIQUID,
                           self.eps, nb.indptr, nb.indices, ctx.h, ctx.dim, p["n_hat"][:n],
                           p["n_mag"][:n])
            ctx.refresh(["n_hat", "n_mag"])
            shared["liquid"] = True
        return ctx.particles["n_hat"], ctx.particles["n_mag"]

    def factor(self, S_model, Sl):
        """The Shepard factor of the Laplace pressure: 1 + 1/S (Eqs. 6.15, 6.28, with the
        model's own S), 2 (Eq. 6.2) or, with ``shepard_scaling="flat"``,
        1 + max(1, S_flat / S^l): 2 wherever the liquid Shepard sum is at least that of the
        outermost layer of a flat lattice face, larger where the kernel sees fewer liquid
        neighbours than a flat face (corners, edges, threads thinner than the kernel)."""
        if self.shepard_scaling is True:
            return 1.0 + 1.0 / np.where(S_model > 0, S_model, 1.0)
        if self.shepard_scaling is False:
            return np.full(np.shape(S_model), 2.0)
        return 1.0 + np.maximum(1.0, self.s_flat / np.where(Sl > 0, Sl, self.s_flat))

    def _boundary_pressure(self, ctx, nb, dp):
        """p_o = p_amb + Delta p' on the owned free-surface liquid rows (the flow's
        :meth:`row_shepard` <= its threshold; Eq. 6.16), from ``dp`` (Delta p' per owned
        particle); with ``laplace_smoothing`` the Shepard average of ``dp`` over each row's
        free-surface neighbours (module docstring).  Needs the field ``laplace``.  Returns the
        row mask."""
        p = ctx.particles
        n = p.n_own
        rows = self.flow.row_shepard(p)      # the flow's free-surface rows (4.49)
        surface = (p.owned("species") == LIQUID) & (rows[:n] <= self.flow.thr)
        if self.smoothing:        # Delta p' averaged over the free-surface band (module doc)
            p.owned("laplace")[:] = np.where(surface, dp, 0.0)
            ctx.refresh(["laplace"])
            dp = np.empty(n)
            surface_average(p["x"], p["vol"], p["laplace"], p["species"], rows,
                            self.flow.thr, nb.indptr, nb.indices, ctx.h, ctx.dim, dp)
        p.owned("p_ext")[surface] += dp[surface]                                     # (6.16)
        return surface

    def _record(self, ctx, t0, surface, kept):
        self.stats["calls"] += 1
        self.stats["time_s"] += time.perf_counter() - t0
        self.stats["surface_max"] = max(self.stats["surface_max"], int(surface))
        self.stats["kept_normals_max"] = max(self.stats["kept_normals_max"], int(kept))

    def report(self):
        return dict(self.stats)


class YoungLaplace(_Interface):
    """Surface tension as the Young-Laplace boundary pressure (thesis Sec. 6.1, Eqs. 6.1-6.16)."""

    name = "young_laplace"
    material_properties = ("sigma",)
    # Eq. 6.15's (1 + 1/S^l) is kept by default: without it (2 sigma kappa, scene
    # shepard_scaling=False) a cube's corners do not come in (docs/surface_tension.md).
    fields = dict(NORMAL_FIELDS, laplace=(np.float64, 1))
    output = ("curvature", "n_hat", "p_ext")
    sets_outer_pressure = True

    def interface(self, ctx, nb, S, Sl, acc, shared):
        t0 = time.perf_counter()
        p = ctx.particles
        n = p.n_own
        nhat, nmag = self.liquid_normals(ctx, nb, shared)
        liquid_curvature(p["x"], p["vol"], p["species"], nhat, nmag, True, nb.indptr,
                         nb.indices, ctx.h, ctx.dim, p["curvature"][:n], p["shepard_n"][:n])
        kappa = p.owned("curvature")
        sig = self.sigma(p)
        dp = sig * kappa * self.factor(Sl, Sl)                                 # (6.15)
        surface = self._boundary_pressure(ctx, nb, dp)
        self._record(ctx, t0, surface.sum(), (nmag[:n] > 0).sum())


class CSF(_Interface):
    """Continuum surface force at a free surface (thesis Sec. 6.2, Eqs. 6.24-6.29, 6.51).

    ``csf_force`` (scene): ``"body"`` (the default, the thesis) applies the force of Eq. 6.28
    to every liquid particle with a kept normal.  ``"boundary"`` (not in the thesis) hands its
    normal part to the free-surface rows as p_o, as the Young-Laplace method does (Eq. 6.16,
    band-averaged with ``laplace_smoothing``): Delta p' = (1 + 1/S^n) sigma kappa (or
    2 sigma kappa without ``shepard_scaling``) with the CSF curvature (6.51, or 6.44 with
    wetting).  The PPE rows (4.49) then carry the pressure jump that the force's divergence
    cannot (docs/surface_tension.md, "CSF as a boundary pressure"), and the band does not
    clump.  A pressure acts along the particles' own normal, so with ``wetting`` the part of
    Eq. 6.28's force across it is kept as a force on the liquid particles with solid
    neighbours (S_a - S^l_a > 1e-3): f - (f . m^) m^, m^ the unit normal of Eq. 6.31 from all
    neighbours (the direction of the p_o term of Eq. 4.36 there).  That part is what the
    wetting normals (6.37-6.50) turn towards Theta_inf.

    ``concave_guard`` (scene, default False; not in the thesis): where a particle's Shepard sum
    over all neighbours (walls included) is below S_flat, that of the outermost layer of a flat
    lattice face (:func:`flat_face_shepard`), its neighbourhood holds less than a half-space
    and cannot be concave, and a negative curvature there is taken as 0.  At the rim of a thin
    wetting film (15 degrees at r0/dx = 6-8) the curvature of such sparse particles came out
    concave, and Eq. 6.28, with its 1 + 1/S of up to 6 there, pushed them off the film
    (docs/wetting.md, "Table 6.1's angles").

    ``csf_delta`` (scene, body force only): the delta function delta_s = |n_a| of Eq. 6.26,
    "the normal vector of a particle before normalization".  ``"smoothed"`` (the default) reads
    it as the smoothed normal n~ of Eq. 6.5 before Eq. 6.6 normalises it; ``"raw"`` as the raw
    normal of Eq. 6.4 (with wetting and ``nonwetting_normals="all"``, Eq. 6.31's).  On a flat
    face at a fixed curvature the raw one gives the jump 2 sigma kappa (20.0-20.7 Pa against
    20) and the smoothed one 70 % of it, but the raw one over-pressures a drop (83-56 % at
    r0/dx = 8-15) and lets its surface particles pair up (docs/surface_tension.md, "The delta
    function of Eq. 6.26").  A probe, not the default."""

    name = "csf"
    material_properties = ("sigma",)
    fields = dict(NORMAL_FIELDS)
    output = ("curvature", "n_hat")
    FORCES = ("body", "boundary")
    DELTAS = ("smoothed", "raw")

    def __init__(self, scene):
        super().__init__(scene)
        self.wetting = None
        self.force = getattr(scene, "csf_force", "body")
        if self.force not in self.FORCES:
            raise InputError("csf_force", "'body' (Eq. 6.28 on the particles with a kept "
                             "normal, the thesis) or 'boundary' (its normal part as the "
                             "free-surface rows' p_o)", repr(self.force))
        self.delta = getattr(scene, "csf_delta", "smoothed")
        if self.delta not in self.DELTAS:
            raise InputError("csf_delta", "'smoothed' (|n~| of Eq. 6.5 as the delta function of "
                             "Eq. 6.26) or 'raw' (|n| of Eq. 6.4)", repr(self.delta))
        guard = getattr(scene, "concave_guard", False)
        if not isinstance(guard, (bool, np.bool_)):
            raise InputError("concave_guard", "True or False", repr(guard))
        self.guard = bool(guard)
        if self.guard:
            if self.s_flat is None:
                self.s_flat = flat_face_shepard(scene.h / scene.dx)
            self.stats["guarded_max"] = 0
        if self.force == "boundary":
            self.fields = dict(NORMAL_FIELDS, laplace=(np.float64, 1))
            self.output = ("curvature", "n_hat", "p_ext")
            self.sets_outer_pressure = True

    def check(self, scene, generated):
        if "young_laplace" in scene.physics:
            raise InputError("physics", "one normal surface-tension model: 'young_laplace' or "
                             "'csf'", repr(list(scene.physics)))

    def interface(self, ctx, nb, S, Sl, acc, shared):
        t0 = time.perf_counter()
        p = ctx.particles
        n = p.n_own
        if self.wetting is not None:
            nhat, nmag = self.wetting.curvature(ctx, nb, shared)
        else:
            nhat, nmag = self.liquid_normals(ctx, nb, shared)
            liquid_curvature(p["x"], p["vol"], p["species"], nhat, nmag, False, nb.indptr,
                             nb.indices, ctx.h, ctx.dim, p["curvature"][:n], p["shepard_n"][:n])
        kappa = p.owned("curvature")
        kept = nmag[:n] > 0
        if self.guard:
            guarded = (S < self.s_flat) & (kappa < 0.0) & kept
            kappa = np.where(guarded, 0.0, kappa)
            self.stats["guarded_max"] = max(self.stats["guarded_max"], int(guarded.sum()))
        Sn = p.owned("shepard_n")
        sig = self.sigma(p)
        scale = np.zeros(n)
        scale[kept] = self.factor(Sn[kept], Sl[kept])                                 # (6.28)
        if self.force == "boundary":
            dp = scale * sig * kappa
            surface = self._boundary_pressure(ctx, nb, dp)
            if self.wetting is not None:
                self._wetting_remainder(ctx, nb, S, Sl, kept, dp, nhat, acc, shared)
            self._record(ctx, t0, surface.sum(), kept.sum())
            return
        f = np.zeros(n)
        rho = p.owned("rho")
        if self.delta == "raw":       # |n| of the unsmoothed normal (6.4 or 6.31) in n_raw
            delta = np.linalg.norm(p["n_raw"][:n], axis=1)
        else:
            delta = nmag[:n]
        f[kept] = -scale[kept] * sig[kept] / rho[kept] * kappa[kept] * delta[kept]  # (6.26)
        acc += f[:, None] * nhat[:n]                                                  # (6.28)
        self._record(ctx, t0, kept.sum(), kept.sum())

    def _wetting_remainder(self, ctx, nb, S, Sl, kept, dp, nhat, acc, shared):
        """With ``csf_force="boundary"`` and wetting: the part of Eq. 6.28's force across the
        all-neighbour normal (6.31) on the liquid particles with solid neighbours (class doc).
        The wetting branch has those normals in ``n_raw`` already (``shared["n_raw_all"]``)."""
        p = ctx.particles
        n = p.n_own
        sel = kept & ((S - Sl) > 1e-3)
        if not sel.any():
            return
        if shared.get("n_raw_all"):
            m = p["n_raw"][:n].copy()
        else:
            m = np.zeros((n, 3))
            raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_ALL, True, nb.indptr,
                        nb.indices, ctx.h, ctx.dim, m)                                  # (6.31)
        mm = np.linalg.norm(m, axis=1)
        m /= np.where(mm > 0, mm, 1.0)[:, None]
        f = np.zeros((n, 3))
        f[sel] = (-dp[sel] / p.owned("rho")[sel] * p.owned("n_mag")[sel])[:, None] * nhat[:n][sel]
        f -= np.sum(f * m, axis=1)[:, None] * m
        acc += f


@njit(parallel=True)
def pairwise_accel(x, vol, rho, species, s_ll, s_ls, R, indptr, indices, out):
    """Pairwise cohesion and adhesion: F_ab = s_ab cos(3 pi r / (2 R)) (x_a - x_b)/r for
    r < R (repulsive below R/3, attractive beyond), s_ab = s_ll between liquid particles and
    s_ls between a liquid and a solid or wall particle; adds F_ab / m_a to the liquid rows of
    ``out`` (m_a = rho_a V_a)."""
    n = indptr.shape[0] - 1
    k = 1.5 * math.pi / R
    for i in prange(n):
        if species[i] != 0:
            continue
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            d0, d1, d2, r = separation(x, i, j)
            if r == 0.0 or r >= R:
                continue
            s = s_ll if species[j] == 0 else s_ls
            c = s * math.cos(k * r) / r
            g0 += c * d0
            g1 += c * d1
            g2 += c * d2
        m = rho[i] * vol[i]
        out[i, 0] += g0 / m
        out[i, 1] += g1 / m
        out[i, 2] += g2 / m


def pairwise_strength(sigma, dx, R):
    """s_ll of :func:`pairwise_accel` for a surface tension ``sigma`` on a lattice of spacing
    dx with interaction range R, from the Kirkwood-Buff relation of a pair force F(r) (positive
    repulsive) in a liquid of uniform number density n = 1/dx^3,
    sigma = -(pi n^2 / 8) int_0^R r^4 F(r) dr, with F = s cos(3 pi r/(2R)):
    sigma = -(pi / 8) s R^5 J / dx^6, J = int_0^1 x^4 cos(3 pi x / 2) dx."""
    t = np.linspace(0.0, 1.0, 20001)
    f = t ** 4 * np.cos(1.5 * np.pi * t)
    J = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t)))
    return -8.0 * sigma * dx ** 6 / (np.pi * R ** 5 * J)


class PairwiseTension(_Interface):
    """Surface tension and wetting by pairwise forces between particles (for surfaces the
    normals cannot follow, such as powder beds; the thesis's Sec. 7 uses the model of Nair &
    Poeschel (2018), whose formula the text does not give).

    The force is the cosine pair force of Tartakovsky & Meakin (2005) over the range
    ``pairwise_range`` R (in units of h, default 2: the kernel support), cohesive between liquid
    particles with s_ll from the Kirkwood-Buff relation (:func:`pairwise_strength`) so that a
    flat surface has the material's sigma in the mean-field limit; liquid-solid pairs attract
    with s_ls = s_ll (1 + cos Theta) / 2, Young's relation cos Theta = 2 s_ls/s_ll - 1 for pair
    forces (``contact_angle`` Theta, default 90 degrees; solids do not move).  The pair forces
    also carry a cohesive (virial) pressure, so the pressure inside a drop is that plus
    2 sigma / R: a drop's Laplace pressure is measured as the difference between two radii.
    The sigma of the first liquid block is used (constant: the model has no Marangoni term)."""

    name = "pairwise_tension"
    material_properties = ("sigma",)
    fields = {}
    output = ()

    def check(self, scene, generated):
        if {"young_laplace", "csf"} & set(scene.physics):
            raise InputError("physics", "one surface-tension model: 'pairwise_tension' or one "
                             "of 'young_laplace', 'csf'", repr(list(scene.physics)))
        rng = getattr(scene, "pairwise_range", 2.0)
        if not (isinstance(rng, (int, float)) and 0.5 <= rng <= 2.0):
            raise InputError("pairwise_range", "the interaction range in units of h, in "
                             "[0.5, 2] (the neighbour list reaches 2 h)", rng)
        self.R = float(rng) * scene.h
        theta = _angle(scene, "contact_angle")
        theta = 90.0 if theta is None else theta
        liquid = [b for b in scene.blocks if b.species in ("liquid", "fluid")]
        sigma = float(liquid[0].material.value("sigma", n=1)[0])
        self.s_ll = pairwise_strength(sigma, float(scene.dx), self.R)
        self.s_ls = 0.5 * self.s_ll * (1.0 + math.cos(math.radians(theta)))

    def interface(self, ctx, nb, S, Sl, acc, shared):
        t0 = time.perf_counter()
        p = ctx.particles
        pairwise_accel(p["x"], p["vol"], p["rho"], p["species"], self.s_ll, self.s_ls, self.R,
                       nb.indptr, nb.indices, acc)
        self._record(ctx, t0, 0, 0)

    def report(self):
        out = dict(self.stats)
        out.update(s_ll=self.s_ll, s_ls=self.s_ls, range_m=self.R)
        return out
