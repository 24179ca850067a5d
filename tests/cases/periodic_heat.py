"""Test scene: heat diffusion in a fully periodic box (no walls, no free surface).

Physics: heat.  The box [0, 2L] x [0, L] x [0, L/2] is periodic on every axis; the initial
temperature T0 + T1 sin(2 pi x / 2L) decays as exp(-alpha (pi/L)^2 t).  The slab axis (x, the
longest) is periodic, so on two ranks ghosts wrap from the last slab to the first, and the other
axes give periodic images of a rank's own particles.
"""
import math

import numpy as np

from parsph import Box, Scene, materials

PARAMETERS = dict(L=1.0, dx=1.0 / 12, h_over_dx=1.2, T0=1.0, T1=0.5, end_time=0.05, cfl=0.25)


def build(p):
    L = p.L
    unit = materials.Constant("unit", rho=1.0, cp=1.0, k=1.0)
    lo, hi = (0.0, 0.0, 0.0), (2 * L, L, L / 2)
    scene = Scene("periodic_heat", physics=["heat"], dx=p.dx, h_over_dx=p.h_over_dx, cfl=p.cfl,
                  end_time=p.end_time, domain=(lo, hi), periodic=(0, 1, 2))
    scene.add("body", Box(lo, hi), species="solid", material=unit,
              T=lambda x: p.T0 + p.T1 * np.sin(math.pi * x[:, 0] / L))
    lam = (math.pi / L) ** 2

    def report(run):
        x, T = run.x(), run.field("T")
        exact = p.T0 + p.T1 * math.exp(-lam * run.t) * np.sin(math.pi * x[:, 0] / L)
        amp = math.sqrt(run.sum(np.sum((T - p.T0) ** 2)) / run.sum(np.sum((exact - p.T0) ** 2)))
        return {"metrics": {"amplitude_ratio": amp, "mean_T": run.sum(T.sum()) / run.count()},
                "reference": "analytic decay exp(-alpha (pi/L)^2 t) of the sine mode",
                "errors": {"amplitude": abs(amp - 1.0)}}

    scene.report = report
    return scene
