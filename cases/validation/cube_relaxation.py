"""Relaxation of a cubic drop to a sphere (thesis Sec. 6.1.2.3) and, with ``--set drops=2``, the
coalescence of two spherical drops (Sec. 6.1.2.4).

Physics: flow with ``young_laplace`` (default) or ``csf`` (``--set method=csf``); no gravity.
Parameters as the thesis's Sec. 6.1.2: sigma = 0.01 N/m, eta = 0.01 Pa s, rho = 1000 kg/m^3,
h = 2.5 dx, epsilon_n = 0.1/h, viscosity 4.41.

* ``drops=1``: a cube of edge L = 1 mm, dx = L / ``resolution`` (thesis: 20, 64,000 particles).
  The corners carry the largest curvature and the sparsest kernel support.
* ``drops=2``: two spheres of radius r0 = 1 mm whose lattice surfaces touch at x = 0 (thesis:
  dx = r0/20, 67,104 particles); the neck between them is concave.

Reference: the equilibrium is a sphere at rest of the body's volume (radius r_eq); the thesis
shows snapshots only.  Reports: the farthest particle from the centre over r_eq (1 + dx/(2 r_eq)
for a lattice sphere; a cube starts at sqrt(3)/2 (4 pi/3)^(1/3) = 1.40), the aspect ratio of the
half extents (largest / smallest), the mirror asymmetry (the largest difference between the
lower and upper half extents on an axis, over dx) and the drift of the centre of mass over dx
(both zero for a symmetric evolution), the kinetic energy at the end over its largest value,
particles ejected (farther than 2 r_eq from the centre), and the liquid particle count.
``errors``: the sphericity defect (farthest / r_eq - 1 minus its lattice value, relative).

    python -m parsph cases/validation/cube_relaxation.py --set resolution=10
"""
import math

import numpy as np

from parsph import Box, Scene, Sphere, analysis, materials
from parsph.physics.flow import bulk_compression

PARAMETERS = dict(
    drops=1, method="young_laplace", resolution=10.0,   # L/dx (cube) or r0/dx (two drops)
    L=1e-3, r0=1e-3, sigma=0.01, eta=0.01, rho=1000.0, h_over_dx=2.5, normal_threshold=0.1,
    end_time=0.1, cfl=0.25, samples=50,
)

STUDY = {"resolution": [8.0, 12.0]}


def build(p):
    hdx = p.h_over_dx
    liquid = materials.Constant("liquid", rho=p.rho, eta=p.eta, sigma=p.sigma)
    if int(p.drops) == 1:
        dx = p.L / p.resolution
        volume = p.L ** 3
        name = "cube_relaxation"
        R = 1.2 * (0.5 * p.L) * math.sqrt(3) + 2 * hdx * dx
        # the lattice sites sit at (i + 1/2) dx from the domain's corner: a box of exactly
        # resolution^3 sites centred on the origin needs the domain's corner on a site boundary
        lo = -0.5 * int(round(p.resolution)) * dx
        k = math.ceil((R + lo) / dx)
        domain = ((lo - k * dx,) * 3, (-lo + k * dx,) * 3)
        blocks = [("cube", Box((lo,) * 3, (-lo,) * 3))]
    elif int(p.drops) == 2:
        dx = p.r0 / p.resolution
        volume = 2 * 4.0 / 3.0 * math.pi * p.r0 ** 3
        name = "coalescence"
        R = 2.6 * p.r0 + 2 * hdx * dx
        k = int(math.ceil(R / dx))
        domain = ((-k * dx,) * 3, (k * dx,) * 3)
        # no site lies on the plane x = 0 (sites at (i + 1/2) dx from the corner): the spheres
        # of radius r0 centred at -/+ r0 reach it, so their innermost sites are dx apart (the
        # lattice surfaces touch); the boxes keep each sphere on its side of the plane
        blocks = [("left", Sphere((-p.r0, 0, 0), p.r0) - Box((0, -R, -R), (R, R, R))),
                  ("right", Sphere((p.r0, 0, 0), p.r0) - Box((-R, -R, -R), (0, R, R)))]
    else:
        from parsph.errors import InputError
        raise InputError("drops", "1 (a cube) or 2 (two spheres)", p.drops)
    r_eq = (3 * volume / (4 * math.pi)) ** (1.0 / 3.0)
    scene = Scene(name, physics=["flow", p.method], dx=dx, h_over_dx=hdx, cfl=p.cfl,
                  end_time=p.end_time, output_every=p.end_time / 5,
                  viscosity="4.41" if p.method == "young_laplace" else "4.38",
                  normal_threshold=p.normal_threshold, domain=domain,
                  monitor_every=p.end_time / p.samples)
    for block, shape in blocks:
        scene.add(block, shape, species="liquid", material=liquid)
    lattice = 1.0 + 0.5 * dx / r_eq

    def monitor(run):
        c = analysis.centroid(run)
        lo, hi = analysis.half_extents(run, c, dx)
        return {"farthest_over_req": analysis.farthest(run, c) / r_eq,
                "aspect": float(np.max(lo + hi) / np.min(lo + hi)),
                "kinetic_J": analysis.kinetic_energy(run, p.rho, dx),
                "spacing_mean_over_dx": analysis.spacing(run, dx)[0]}

    def report(run):
        rows = run.monitor
        c = analysis.centroid(run)
        lo, hi = analysis.half_extents(run, c, dx)
        ke = np.array([r["kinetic_J"] for r in rows])
        far = analysis.farthest(run, c) / r_eq
        comp = bulk_compression(run, hdx)
        gap = analysis.spacing(run, dx)
        return {"metrics": {"farthest_over_req": far, "farthest_start": rows[0]["farthest_over_req"],
                            "aspect_ratio": float(np.max(lo + hi) / np.min(lo + hi)),
                            "mirror_asymmetry_over_dx": float(np.max(np.abs(hi - lo))) / dx,
                            "centre_drift_over_dx": float(np.linalg.norm(c)) / dx,
                            "kinetic_end_over_max": float(ke[-1] / ke.max()) if ke.max() > 0 else 0.0,
                            "kinetic_max_J": float(ke.max()),
                            "ejected": analysis.out_of(run, c, 2 * r_eq),
                            "liquid_particles": run.count("liquid"),
                            "max_speed": analysis.max_speed(run), "r_eq": r_eq,
                            "bulk_compression_mean": comp[0], "bulk_compression_max": comp[1],
                            "spacing_mean_over_dx": gap[0], "spacing_min_over_dx": gap[1]},
                "reference": "a sphere at rest of radius r_eq = %.4g m (volume conserved)" % r_eq,
                "errors": {"sphericity": abs(far - lattice) / lattice}}

    scene.monitor = monitor
    scene.report = report
    return scene
