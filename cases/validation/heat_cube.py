"""Heat conduction in a cube with Dirichlet walls: decay of the slowest sine mode.

Physics: heat (explicit Euler of Eq. 4.50, thermal CFL of Eq. 4.66).
Scene: a cube [0, L]^3 of solid particles, initial temperature
T0 sin(pi x/L) sin(pi y/L) sin(pi z/L), enclosed by wall particles held at T = 0 (Dirichlet),
ceil(r_max/dx) layers thick so that every interior particle has full kernel support.
Reference: the analytic solution T = T0 exp(-3 pi^2 alpha t / L^2) sin(pi x/L) sin(pi y/L)
sin(pi z/L) with alpha = k / (rho c_p).
Reports: relative error of the peak temperature and relative L2 error at the end time.
Run time: about 10 s at dx = L/24 on one core (fewer at L/16; the study runs 16, 24, 32).

    mpirun -n 2 python -m parsph cases/validation/heat_cube.py
    python -m parsph study cases/validation/heat_cube.py
"""
import math

import numpy as np

from parsph import Box, Scene, materials

PARAMETERS = dict(
    L=1.0,              # cube edge [m]
    dx=1.0 / 24,        # particle spacing [m]
    h_over_dx=1.2,      # smoothing length / dx
    T0=1.0,             # initial amplitude [K]
    rho=1.0, cp=1.0, k=1.0,
    end_time=0.03,      # [s]; the mode decays to exp(-3 pi^2 0.03) = 0.41 of T0
    cfl=0.25,
    bc_offset=0.5,      # where T = 0 holds, in dx outside the cube face: the first wall layer
)

# resolution at fixed h/dx, then the smoothing length at fixed dx (the operator bias falls with h/dx)
STUDY = {"dx": [1.0 / 16, 1.0 / 24, 1.0 / 32], "h_over_dx": [1.2, 1.5, 2.0]}


def build(p):
    L = p.L
    n_wall = math.ceil(2.0 * p.h_over_dx - 1e-9)
    w = n_wall * p.dx
    unit = materials.Constant("unit", rho=p.rho, cp=p.cp, k=p.k)
    alpha = p.k / (p.rho * p.cp)
    s = p.bc_offset * p.dx
    Le = L + 2 * s
    lam = 3.0 * math.pi ** 2 * alpha / Le ** 2

    def mode(x):
        return np.prod(np.sin(math.pi * (x + s) / Le), axis=1)

    scene = Scene("heat_cube", physics=["heat"], dx=p.dx, h_over_dx=p.h_over_dx, cfl=p.cfl,
                  end_time=p.end_time, output_every=p.end_time / 3,
                  domain=((-w, -w, -w), (L + w, L + w, L + w)))
    cube = Box((0, 0, 0), (L, L, L))
    scene.add("body", cube, species="solid", material=unit, T=lambda x: p.T0 * mode(x))
    scene.add("walls", Box((-w, -w, -w), (L + w, L + w, L + w)) - cube, species="wall",
              material=unit, T=0.0)

    def report(run):
        x = run.x("solid")
        T = run.field("T", "solid")
        exact = p.T0 * math.exp(-lam * run.t) * mode(x)
        peak = run.max(T.max() if len(T) else -np.inf)
        peak_exact = run.max(exact.max() if len(exact) else -np.inf)
        l2 = math.sqrt(run.sum(np.sum((T - exact) ** 2)) / run.sum(np.sum(exact ** 2)))
        return {
            "metrics": {"peak_T": peak, "peak_T_exact": peak_exact, "l2_error": l2,
                        "decay_exact": math.exp(-lam * run.t)},
            "reference": "analytic decay T0 exp(-3 pi^2 alpha t / Le^2) prod sin(pi (x_i + s) / Le), "
                         "Le = L + 2 s, s = bc_offset dx (Dirichlet on the first wall layer)",
            "errors": {"peak_T": abs(peak - peak_exact) / peak_exact, "l2": l2},
        }

    scene.report = report
    return scene
