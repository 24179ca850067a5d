"""Test scene (hard case for heat): a hot, highly conducting cube with sharp corners inside a
cold, poorly conducting block; all outer faces are free (insulated) surfaces.

The temperature jumps from 1 to 0 across the cube's faces and the conductivity by a factor
``contrast`` (default 1000).  Explicit Euler at cfl = 0.25 keeps every update a convex
combination of neighbour temperatures on this lattice (dt * sum of coefficients = 0.93 at
h = 1.2 dx), so the temperatures must stay within [0, 1], and the insulated block must keep its
heat.
"""
from parsph import Box, Scene, materials

PARAMETERS = dict(dx=1.0 / 16, contrast=1000.0, end_time=1e-3, cfl=0.25)


def build(p):
    cold = materials.Constant("cold", rho=1.0, cp=1.0, k=1.0)
    hot = materials.Constant("hot", rho=2.0, cp=0.5, k=p.contrast)
    scene = Scene("heat_contrast", physics=["heat"], dx=p.dx, cfl=p.cfl, end_time=p.end_time,
                  domain=((0, 0, 0), (1, 1, 1)))
    inner = Box((0.25, 0.25, 0.25), (0.625, 0.625, 0.625))
    scene.add("hot", inner, species="solid", material=hot, T=1.0)
    scene.add("cold", Box((0, 0, 0), (1, 1, 1)) - inner, species="solid", material=cold, T=0.0)

    def report(run):
        T = run.field("T")
        rho, cp, vol = run.field("rho"), run.field("cp"), run.field("vol")
        return {"metrics": {"T_min": run.min(T.min()), "T_max": run.max(T.max()),
                            "heat": run.sum((rho * cp * vol * T).sum())}}

    scene.report = report
    return scene
