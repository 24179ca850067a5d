"""Wetting forces at the three-phase contact line for the free-surface CSF (thesis Sec. 6.2.1).

Physics ``wetting`` works with ``csf`` (it sets ``terms["csf"].wetting``, and CSF then takes
its normals and curvature from :meth:`Wetting.curvature`); it has no step of its own.  Scene
settings: ``contact_angle`` Theta_inf (degrees, required, strictly between 0 and 180),
``contact_angle_solid`` Theta_inf^s (degrees, used for Theta_inf <= 90 only; None: Theta_inf;
Table 6.1 lists the thesis's calibration) and ``normal_threshold`` epsilon_n (units of 1/h).

Common to both branches (Eqs. 6.33-6.36, 6.38-6.41):

* solid normals n^sf_a = -sum_{b in s} V_b grad W_ab (6.33) on every particle, smoothed over
  the solid neighbours with 1/S^s_a (6.34, 6.35) and normalised: they point out of the solid,
  into the liquid.  "Solid" is every particle that is not liquid (species solid and wall).
  Scene setting ``solid_normals`` (default "smoothed"): "raw" takes 6.33 at the liquid
  particle, normalised, the n^sf that 6.36-6.43 write.  On a plane both are the wall's
  normal; half a spacing above a 90-degree edge the smoothed one turns by at most about 50
  degrees beyond it, the raw one on towards the second face (74 degrees 3.5 dx beyond it,
  tests/unit/test_solid_normals.py); it holds a drop at an edge better at r0/dx = 6-8, not at
  12, and lets a thin film over a substrate's rim (docs/wetting.md).
* contact-line particles Omega^slg (6.41): liquid particles with a kept normal (|n~| > eps)
  that have a solid particle within the kernel support (S^s_a > 0) and whose normal is not
  (anti)parallel to n^sf: |n^lg . n^sf| <= 0.995 (the thesis's guard n^lg . n^sf <= 0.995 of
  Sec. 6.2.1.1; below -0.995 the tangent t^sf of 6.36 is undefined too, which happens only
  for the liquid-only normals of the non-wetting branch, on the flat base of the drop).
* tangent t^sf = n^lg - (n^lg . n^sf) n^sf, normalised (6.36, 6.47);
* the target normal, **with the sign corrected**:

      n_inf = t^sf sin(Theta_inf) + n^sf cos(Theta_inf)          (6.37, 6.49 as corrected)

  The printed "- n^sf cos" gives the supplement angle: with n^sf pointing out of the solid
  (6.33) and Theta measured inside the liquid, Theta -> 0 is a film whose liquid-gas normal
  points away from the wall (+n^sf) and Theta -> 180 a ball whose normal at the contact point
  points into the wall (-n^sf).  The sessile drop confirms it (docs/wetting.md): asked for 60
  degrees, the drop spreads through 60 with this sign; with the printed one it does not spread
  and turns back past 90 (101 degrees at 50 ms at r0/dx = 8, rising towards 120).
* the blend with the distance to the wall, n^slg = (f n^lg + (1 - f) n_inf)/|...| (6.38, 6.48)
  with f = clip(d^s / r_max, 0, 1) (6.39) and d^s = min_{b in s} (r_a - r_b) . n^sf - dx
  (6.40), so the first liquid layer on a plane wall takes n_inf and the layers r_max above it
  keep their own normal.  It replaces the normal of the Omega^slg particles (6.42, 6.50).

Wetting branch, Theta_inf <= 90 degrees (Sec. 6.2.1.1):

* liquid normals from all neighbours, n^lg_a = -sum_b V_b grad W_ab (6.31; the solid rows are
  not computed and count as zero in the smoothing), smoothed with 1/S_a over all neighbours
  (6.32), kept where |n~| > epsilon_n;
* curvature (6.44-6.46), in one pass per liquid particle a with a kept normal:
  kappa_a = -1/2 sum_{b in l, kept} V_b (n_a - n_b) . L_a grad W_ab
            -1/2 sum_{b in s, selected} V_b (n_a - n^s_inf,a) . L_a grad W_ab,
  where the solid neighbours b "selected" are those on the liquid side of a's tangent plane,
  r_ab . n_a > 0, when a is in Omega^slg; they carry, for this a only, the temporary normal
  n^s_inf,a = t^sf_a sin(Theta^s) + n^sf_a cos(Theta^s) (6.43, same sign correction as 6.37).
  Liquid neighbours with a discarded normal and solid neighbours not selected are left out of
  the sum (summing their zero normals overestimates the curvature 2.5-3.3 fold).  L_a is the
  correction matrix over all neighbours (6.46), or over the liquid ones only (L^l, 6.9) where
  S_a < 0.6 (Sec. 6.2.1.1; only L changes, the selected solid neighbours stay in the sum).
  The temporary solid normals do not count in S^n (6.29).

Non-wetting branch, Theta_inf > 90 degrees (Sec. 6.2.1.2): the liquid-only normals n^lg,1 of
Eqs. 6.4-6.6 (as plain CSF) are corrected at the contact line (6.47-6.50) and the curvature is
the liquid-only divergence of Eq. 6.51 (CSF's own kernel).

``nonwetting_normals`` (scene; not in the thesis): "liquid" (the default) is Eq. 6.47's n^lg,1
as above; "all" takes the non-wetting branch's normals from all neighbours, as Eq. 6.31 does for
the wetting branch, and keeps the rest (6.47-6.51).  With the liquid-only normals the drop's
base, whose liquid neighbours are all above it, has kept normals pointing into the wall: the
base is a free surface to the CSF, the contact-line correction turns its outer annulus to
6.49's n_inf, a field that diverges over the base (a convex curvature that lifts the base and
draws it in), and the drops overshoot (105 degrees measured 135 at r0/dx = 8 and 118 at 12).
With the wall's particles in the sum the base's normal is that of an interior particle and is
dropped by epsilon_n; only the contact line and the free surface carry a force
(docs/wetting.md, "The base of a non-wetting drop").

After :meth:`Wetting.curvature` the fields ``n_hat``/``n_mag`` hold the corrected normals (their
ghosts refreshed) and ``shared["liquid"]`` is set, so later interface terms (Marangoni's
n^lg of Eq. 6.54) use the same normals.
"""
import math
import time

import numpy as np

from ..errors import InputError
from ..jit import njit, prange
from ..kernels.operators import _inv3
from ..kernels.wendland import alpha, dw, separation, w
from ..scene import SPECIES
from .base import Term
from .surface_tension import (NEIGHBOURS_ALL, NEIGHBOURS_SOLID, NORMAL_FIELDS, _angle,
                              liquid_curvature, raw_normals, smooth_normals)

LIQUID = SPECIES["liquid"]
PARALLEL_GUARD = 0.995     # |n^lg . n^sf| above which no correction is applied (Sec. 6.2.1.1)
L_SWITCH_SHEPARD = 0.6     # S_a below which L^l replaces L of Eq. 6.46 (Sec. 6.2.1.1)


@njit(parallel=True)
def unit_rows(v, species, out):
    """``out[a]`` = v_a / |v_a| for the liquid rows with v_a != 0, else 0 (Eq. 6.33's hat)."""
    for i in prange(out.shape[0]):
        m = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
        if species[i] != LIQUID or m == 0.0:
            out[i, 0] = 0.0
            out[i, 1] = 0.0
            out[i, 2] = 0.0
        else:
            out[i, 0] = v[i, 0] / m
            out[i, 1] = v[i, 1] / m
            out[i, 2] = v[i, 2] / m


@njit(parallel=True)
def contact_normals(x, species, nhat, nmag, nsf, cos_t, sin_t, guard, dx, rmax, indptr, indices,
                    h, dim, slg, tan):
    """Corrected normals at the contact line (Eqs. 6.36-6.42 and 6.47-6.50, sign of 6.37/6.49
    corrected, see the module docstring).

    Reads ``x``, ``species`` (ghosts), ``nhat``, ``nmag``, ``nsf`` (owned rows: the smoothed
    unit solid normal n^sf of 6.34).  For every owned liquid particle a with a kept normal, a
    solid neighbour within the support (S^s_a > 0, 6.41) and |n^lg . n^sf| <= ``guard``:
    t^sf (6.36), n_inf = t sin + n^sf cos (6.37), f = clip((min_b (r_a - r_b) . n^sf - dx) /
    r_max, 0, 1) (6.39, 6.40) and n^slg = (f n + (1 - f) n_inf)/|...| (6.38), written into
    ``nhat[a]``; ``slg[a]`` = 1 marks Omega^slg and ``tan[a]`` holds t^sf (else 0)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        slg[i] = 0
        tan[i, 0] = 0.0
        tan[i, 1] = 0.0
        tan[i, 2] = 0.0
        if species[i] != 0 or nmag[i] == 0.0:
            continue
        s0, s1, s2 = nsf[i, 0], nsf[i, 1], nsf[i, 2]
        if s0 * s0 + s1 * s1 + s2 * s2 == 0.0:
            continue
        dmin = np.inf
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            if species[j] == 0:
                continue
            d0, d1, d2, r = separation(x, i, j)
            if w(r, h, a) <= 0.0:
                continue
            dn = d0 * s0 + d1 * s1 + d2 * s2
            if dn < dmin:
                dmin = dn
        if dmin == np.inf:                                   # S^s_a = 0: not at a wall (6.41)
            continue
        n0, n1, n2 = nhat[i, 0], nhat[i, 1], nhat[i, 2]
        dot = n0 * s0 + n1 * s1 + n2 * s2
        if abs(dot) > guard:
            continue
        t0 = n0 - dot * s0                                   # (6.36)
        t1 = n1 - dot * s1
        t2 = n2 - dot * s2
        m = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if m == 0.0:
            continue
        t0 /= m
        t1 /= m
        t2 /= m
        i0 = t0 * sin_t + s0 * cos_t                         # (6.37), sign corrected
        i1 = t1 * sin_t + s1 * cos_t
        i2 = t2 * sin_t + s2 * cos_t
        d = dmin - dx                                        # (6.40)
        f = d / rmax                                         # (6.39)
        if f < 0.0:
            f = 0.0
        elif f > 1.0:
            f = 1.0
        b0 = f * n0 + (1.0 - f) * i0                         # (6.38)
        b1 = f * n1 + (1.0 - f) * i1
        b2 = f * n2 + (1.0 - f) * i2
        m = math.sqrt(b0 * b0 + b1 * b1 + b2 * b2)
        if m == 0.0:
            continue
        nhat[i, 0] = b0 / m
        nhat[i, 1] = b1 / m
        nhat[i, 2] = b2 / m
        slg[i] = 1
        tan[i, 0] = t0
        tan[i, 1] = t1
        tan[i, 2] = t2


@njit(parallel=True)
def wetting_curvature(x, vol, species, S, nhat, nmag, nsf, slg, tan, cos_s, sin_s, s_switch,
                      indptr, indices, h, dim, kappa, Sn, n_solid):
    """Mean curvature of the wetting branch (Eqs. 6.43-6.46), for owned liquid rows with a kept
    normal; a sphere of radius R gives +1/R.

    Reads ``x``, ``vol``, ``species``, ``nhat``, ``nmag`` (ghosts: the corrected normals of
    6.42), ``S`` (S_a over all neighbours), ``nsf``, ``slg``, ``tan`` (owned rows).
    kappa_a = -1/2 tr(G L^T) with G = sum_{b in l, kept} V_b (n_a - n_b) (x) grad W_ab +
    sum_{b in s, r_ab . n_a > 0, a in slg} V_b (n_a - n^s_inf,a) (x) grad W_ab, n^s_inf,a =
    t_a sin(Theta^s) + n^sf_a cos(Theta^s) (6.43, sign corrected), and L_a = M^-1 with M =
    sum_b V_b (x_b - x_a) (x) grad W_ab over all neighbours (6.46) or over the liquid ones
    where S_a < ``s_switch`` (L^l, 6.9; the selected solid neighbours still enter G).
    Writes ``kappa``, ``Sn`` (S^n of 6.29: liquid neighbours with a kept normal, self
    included) and ``n_solid`` (how many temporary solid normals a used)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    w0 = w(0.0, h, a)
    for i in prange(n):
        kappa[i] = 0.0
        Sn[i] = 0.0
        n_solid[i] = 0
        if species[i] != 0 or nmag[i] == 0.0:
            continue
        all_l = S[i] >= s_switch
        at_line = slg[i] == 1
        ni0, ni1, ni2 = nhat[i, 0], nhat[i, 1], nhat[i, 2]
        e_s = (ni0 - (tan[i, 0] * sin_s + nsf[i, 0] * cos_s),
               ni1 - (tan[i, 1] * sin_s + nsf[i, 1] * cos_s),
               ni2 - (tan[i, 2] * sin_s + nsf[i, 2] * cos_s))
        M = np.zeros((3, 3))
        G = np.zeros((3, 3))
        sn = vol[i] * w0
        cnt = 0
        for q in range(indptr[i], indptr[i + 1]):
            j = indices[q]
            d0, d1, d2, r = separation(x, i, j)
            liquid_j = species[j] == 0
            if liquid_j and nmag[j] > 0.0:
                sn += vol[j] * w(r, h, a)
            if r == 0.0:
                continue
            c = vol[j] * dw(r, h, a) / r
            g = (c * d0, c * d1, c * d2)                      # V_b grad W_ab
            d = (d0, d1, d2)
            use = False
            e = (0.0, 0.0, 0.0)
            if liquid_j:
                if nmag[j] > 0.0:
                    use = True
                    e = (ni0 - nhat[j, 0], ni1 - nhat[j, 1], ni2 - nhat[j, 2])
            elif at_line and d0 * ni0 + d1 * ni1 + d2 * ni2 > 0.0 and c != 0.0:
                use = True                                    # (6.43): liquid side of the plane
                e = e_s
                cnt += 1
            in_l = liquid_j or all_l                          # L (6.46) or L^l (6.9)
            for r_ in range(3):
                for s_ in range(3):
                    if in_l:
                        M[r_, s_] -= d[r_] * g[s_]
                    if use:
                        G[r_, s_] += e[r_] * g[s_]            # (6.44)
        L = np.empty((3, 3))
        _inv3(M, L)
        tr = 0.0                                              # tr(G L^T), L symmetric
        for r_ in range(3):
            for k in range(3):
                tr += G[r_, k] * L[r_, k]
        kappa[i] = -0.5 * tr
        Sn[i] = sn
        n_solid[i] = cnt


class Wetting(Term):
    """Contact angles for the free-surface CSF (thesis Sec. 6.2.1, Eqs. 6.30-6.51)."""

    name = "wetting"
    requires = ("csf",)
    steps = False            # CSF calls curvature() inside the flow's step (in csf's timer)
    fields = dict(NORMAL_FIELDS, n_sf=(np.float64, 3))
    output = ("n_sf",)
    NONWETTING_NORMALS = ("liquid", "all")
    SOLID_NORMALS = ("raw", "smoothed")

    def __init__(self, scene):
        super().__init__(scene)
        self.csf = None
        self.theta = None
        self.theta_s = None
        # the sign of n^sf cos(Theta) in Eqs. 6.37/6.43/6.49: +1 (corrected, the default) or -1
        # (as printed); -1 only for the experiment that shows the printed sign's supplement
        # angle (cases/validation/sessile_drop.py ``printed_sign``, docs/wetting.md)
        self.cos_sign = -1.0 if getattr(scene, "wetting_printed_sign", False) else 1.0
        self.solid_normals = getattr(scene, "solid_normals", "smoothed")
        if self.solid_normals not in self.SOLID_NORMALS:
            raise InputError("solid_normals", "'raw' (the normalised Eq. 6.33 at the liquid "
                             "particle, the thesis's n^sf of 6.36-6.43) or 'smoothed' (Eq. "
                             "6.34, the solid's own normals averaged)", repr(self.solid_normals))
        self.nonwetting_normals = getattr(scene, "nonwetting_normals", "liquid")
        if self.nonwetting_normals not in self.NONWETTING_NORMALS:
            raise InputError("nonwetting_normals", "'liquid' (Eq. 6.47's liquid-only normals, "
                             "the thesis) or 'all' (from all neighbours, as Eq. 6.31)",
                             repr(self.nonwetting_normals))
        self.stats = {"calls": 0, "time_s": 0.0, "contact_line_max": 0,
                      "solid_normals_max": 0}

    def attach(self, terms):
        if "csf" not in terms:
            raise InputError("physics", "'csf' declared with 'wetting' (wetting needs csf: it "
                             "corrects the CSF normals and curvature)", repr(list(terms)))
        self.csf = terms["csf"]
        self.csf.wetting = self

    def _angles(self):
        theta = _angle(self.scene, "contact_angle")
        if theta is None:
            raise InputError("contact_angle", "the equilibrium contact angle Theta_inf in "
                             "degrees, strictly between 0 and 180, for physics 'wetting'", None)
        theta_s = _angle(self.scene, "contact_angle_solid")
        self.theta = theta
        self.theta_s = theta if theta_s is None else theta_s

    def check(self, scene, generated):
        self._angles()

    @property
    def wetting_branch(self):
        return self.theta <= 90.0

    @property
    def normals_from_all(self):
        """Liquid normals from all neighbours (6.31): the wetting branch, and the non-wetting
        one with ``nonwetting_normals="all"``."""
        return self.wetting_branch or self.nonwetting_normals == "all"

    def _solid_normals(self, ctx, nb):
        """The unit solid normal n^sf into ``n_sf`` (owned liquid rows, unit or zero): with
        ``solid_normals="raw"`` the normalised 6.33 at the liquid particle itself, the n^sf of
        6.36-6.43 as the thesis writes them; with "smoothed" the normalised 6.34, the wall
        particles' own 6.33 averaged over the particle's solid neighbours (6.35)."""
        p = ctx.particles
        n = p.n_own
        if self.solid_normals == "raw":
            raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_SOLID, True, nb.indptr,
                        nb.indices, ctx.h, ctx.dim, p["n_raw"][:n])
            unit_rows(p["n_raw"][:n], p["species"], p["n_sf"][:n])
            return
        raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_SOLID, False, nb.indptr,
                    nb.indices, ctx.h, ctx.dim, p["n_raw"][:n])
        ctx.refresh(["n_raw"])
        mag = np.empty(n)
        smooth_normals(p["x"], p["vol"], p["species"], p["n_raw"], NEIGHBOURS_SOLID, 0.0,
                       nb.indptr, nb.indices, ctx.h, ctx.dim, p["n_sf"][:n], mag)

    def curvature(self, ctx, nb, shared):
        """Fill ``curvature`` and ``shepard_n`` of the owned rows; return (n_hat, n_mag) with the
        corrected normals (module docstring)."""
        t0 = time.perf_counter()
        if self.theta is None:
            self._angles()
        p = ctx.particles
        n = p.n_own
        h, dim = ctx.h, ctx.dim
        eps = self.csf.eps
        self._solid_normals(ctx, nb)
        if self.normals_from_all:
            raw_normals(p["x"], p["vol"], p["species"], NEIGHBOURS_ALL, True, nb.indptr,
                        nb.indices, h, dim, p["n_raw"][:n])                         # (6.31)
            ctx.refresh(["n_raw"])
            smooth_normals(p["x"], p["vol"], p["species"], p["n_raw"], NEIGHBOURS_ALL, eps,
                           nb.indptr, nb.indices, h, dim, p["n_hat"][:n], p["n_mag"][:n])
            shared["n_raw_all"] = True         # n_raw holds 6.31 for the rest of the step
        else:
            shared.pop("liquid", None)
            self.csf.liquid_normals(ctx, nb, shared)                                 # (6.4-6.6)
        th = math.radians(self.theta)
        slg = np.zeros(n, np.int8)
        tan = np.zeros((n, 3))
        contact_normals(p["x"], p["species"], p["n_hat"], p["n_mag"], p["n_sf"],
                        self.cos_sign * math.cos(th), math.sin(th), PARALLEL_GUARD, ctx.dx, 2.0 * h,
                        nb.indptr, nb.indices, h, dim, slg, tan)                    # (6.36-6.42)
        ctx.refresh(["n_hat", "n_mag"])
        n_solid = np.zeros(n, np.int64)
        if self.wetting_branch:
            ts = math.radians(self.theta_s)
            wetting_curvature(p["x"], p["vol"], p["species"], p.owned("shepard"), p["n_hat"],
                              p["n_mag"], p["n_sf"], slg, tan, self.cos_sign * math.cos(ts),
                              math.sin(ts), L_SWITCH_SHEPARD, nb.indptr, nb.indices, h, dim,
                              p["curvature"][:n], p["shepard_n"][:n], n_solid)      # (6.44)
        else:
            liquid_curvature(p["x"], p["vol"], p["species"], p["n_hat"], p["n_mag"], False,
                             nb.indptr, nb.indices, h, dim, p["curvature"][:n],
                             p["shepard_n"][:n])                                     # (6.51)
        shared["liquid"] = True
        shared["wetting"] = True
        st = self.stats
        st["calls"] += 1
        st["time_s"] += time.perf_counter() - t0
        st["contact_line_max"] = max(st["contact_line_max"], int(slg.sum()))
        st["solid_normals_max"] = max(st["solid_normals_max"], int(n_solid.max()) if n else 0)
        return p["n_hat"], p["n_mag"]

    def report(self):
        out = dict(self.stats)
        out["contact_angle"] = self.theta if self.theta is not None else 0.0
        out["contact_angle_solid"] = (self.theta_s if self.theta is not None
                                      and self.wetting_branch else 0.0)
        return out
