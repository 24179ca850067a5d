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
import numpy as np

from ..kernels.operators import diffusion
from ..scene import SPECIES
from .base import Term


def heat_rate(x, vol, T, k, rho, cp, active, indptr, indices, h, dim, out):
    """dT/dt of Eq. 4.50 for the owned particles (zero where ``active`` is 0).

    The sum of Eq. 4.50 is the harmonic-mean operator of Eq. 4.17 with kappa = k, divided by
    rho_a (done by :func:`~parsph.kernels.operators.diffusion`) and by c_p,a."""
    diffusion(x, vol, rho, k, T, indptr, indices, h, dim, 1, active, out)
    out /= cp[:len(out)]
    return out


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
        active = (p.owned("species") != SPECIES["wall"]).view(np.uint8)
        heat_rate(p["x"], p["vol"], p["T"], p["k"], p["rho"], self.heat_capacity(p),
                  active, nb.indptr, nb.indices, ctx.h, ctx.dim, self._rate)
        return self._rate

    def step(self, ctx, dt):
        rate = self.rate(ctx)
        T = ctx.particles.owned("T")
        T += dt * rate
