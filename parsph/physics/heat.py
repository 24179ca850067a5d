"""Heat conduction (thesis Sec. 4.2.3, Eq. 4.50) with explicit Euler (Eq. 4.62).

    rho_a c_p,a dT_a/dt = sum_b (m_b / rho_b) 4 k_a k_b / (k_a + k_b) (T_a - T_b) F_ab   (4.50)
    T_a^{n+1} = T_a^n + dt (dT_a/dt)^n                                                   (4.62)

with F_ab of Eq. 4.19 (negative, so heat flows from hot to cold).  The time step obeys the
thermal limit of Eq. 4.66, ``dt <= cfl * rho c_p dx^2 / k`` (cfl = 0.25 as in the thesis).

Boundary conditions: wall particles (species ``wall``) keep their temperature (Dirichlet);
free surfaces are insulated, because the truncated sum has no partner across the surface and
the pair terms are antisymmetric, so no heat leaves through it.

Material properties are constant here; the effective heat capacity with latent heat
(Eqs. 4.52-4.57), implicit Euler (Eq. 4.65) and surface sources (Eq. 4.51) belong to the
thermal issue and attach at :meth:`HeatConduction.heat_capacity` and
:meth:`HeatConduction.rate`.
"""
import math

import numpy as np

from ..jit import njit, prange
from ..kernels.operators import f_ab
from ..kernels.wendland import alpha, dw
from ..scene import SPECIES
from .base import Term


@njit(parallel=True)
def heat_rate(x, vol, T, k, rho, cp, fixed, indptr, indices, h, dim, out):
    """dT/dt of Eq. 4.50 for the owned particles (zero where ``fixed``)."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        if fixed[i]:
            out[i] = 0.0
            continue
        xi0 = x[i, 0]
        xi1 = x[i, 1]
        xi2 = x[i, 2]
        ki = k[i]
        ti = T[i]
        acc = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d0 = xi0 - x[j, 0]
            d1 = xi1 - x[j, 1]
            d2 = xi2 - x[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            kj = k[j]
            acc += vol[j] * (4.0 * ki * kj / (ki + kj)) * (ti - T[j]) * f_ab(r, dw(r, h, a), h)
        out[i] = acc / (rho[i] * cp[i])


class HeatConduction(Term):
    name = "heat"
    material_properties = ("rho", "cp", "k")
    fields = {"T": (np.float64, 1), "rho": (np.float64, 1), "cp": (np.float64, 1),
              "k": (np.float64, 1)}
    reads = ("x", "vol", "T", "k")
    writes = ("T",)
    output = ("T",)

    def __init__(self, scene):
        super().__init__(scene)
        self._rate = None

    def initialise(self, particles, scene):
        blocks = particles.owned("block")
        T = particles.owned("T")
        for bi, b in enumerate(scene.blocks):
            sel = blocks == bi
            if not sel.any():
                continue
            for prop in ("rho", "cp", "k"):
                particles.owned(prop)[sel] = b.material.value(prop, n=int(sel.sum()))

    def heat_capacity(self, particles):
        """c_p of the owned particles (constant here; Eq. 4.52 replaces it with c~_p)."""
        return particles.owned("cp")

    def dt_limit(self, particles):
        """rho c_p dx^2 / k over particles whose temperature evolves (Eq. 4.66, thermal)."""
        free = particles.owned("species") != SPECIES["wall"]
        if not free.any():
            return np.inf
        rho, cp, k = (particles.owned(n)[free] for n in ("rho", "cp", "k"))
        return float(np.min(rho * cp * float(self.scene.dx) ** 2 / k))

    def rate(self, ctx):
        p = ctx.particles
        nb = ctx.neighbours
        if self._rate is None or len(self._rate) != p.n_own:
            self._rate = np.empty(p.n_own)
        fixed = (p.owned("species") == SPECIES["wall"]).view(np.uint8)
        heat_rate(p["x"], p["vol"], p["T"], p["k"], p.owned("rho"), self.heat_capacity(p),
                  fixed, nb.indptr, nb.indices, ctx.h, ctx.dim, self._rate)
        return self._rate

    def step(self, ctx, dt):
        rate = self.rate(ctx)
        T = ctx.particles.owned("T")
        T += dt * rate
