"""Plateau-Rayleigh breakup of a periodic liquid cylinder (thesis Sec. 6.1.2.5).

Physics: flow with ``young_laplace`` (default) or ``csf``; no gravity.
Scene: a cylinder of radius r0 = 0.1 L along x, periodic over L = 10.5 mm, eta = 0.01 Pa s,
rho = 1000 kg/m^3, sigma = 0.022 N/m, h = 1.75 dx (the thesis's smaller smoothing length for
this case), initial u_x = u0 sin(2 pi x / L) with u0 = 0.171 m/s (6.21).  Re = 18, We = 1.4
(6.22); t_c = sqrt(rho r0^3 / sigma) = 7.25 ms (6.23).  dx = r0 / ``resolution`` (thesis:
r0/dx = 21, L/dx = 210, 293,160 particles).
Particle shifting (not in the thesis; ``shifting`` = 0 switches it off): Lind et al.'s (2012)
with A = 2, along the surface for particles without full support, and their anti-pairing factor
R = 0.2.  At r0/dx = 5-7 almost every particle lies within the kernel's reach of the surface,
and without it the lattice, compressed along the axis where the initial flow converges, pairs
up (mean nearest-neighbour distance 0.52 dx) and falls apart into discs at 1.7 t_c; with it
the thread tears at 4.06 / 3.71 / 3.55 t_c at r0/dx = 5 / 7 / 10 (docs/validation.md).
Reference: the tear-off time t/t_c: thesis 3.42, Dai & Schmidt 6.49, Olejnik & Szewc 4.49.
Measured: the filament radius in slices of width 2 dx along x (largest distance of a slice's
particle from the axis plus dx/2; slices of one dx empty where the diverging flow stretches the
lattice before any neck forms); the smallest and the largest over the slices against time
(``monitor.csv``); tear-off is the first sample at which a slice is empty between the two drops
(the smallest radius is 0).  ``errors``: the tear-off time relative to the thesis's 3.42 and to
the literature's 4.49 (Olejnik & Szewc, an SPH study like this one).

    python -m parsph cases/validation/plateau_rayleigh.py --set resolution=6
"""
import math

import numpy as np

from parsph import Cylinder, Scene, analysis, materials
from parsph.physics.flow import bulk_compression

PARAMETERS = dict(
    method="young_laplace", resolution=6.0,     # r0 / dx
    L=0.0105, sigma=0.022, eta=0.01, rho=1000.0, u0=0.171, h_over_dx=1.75,
    normal_threshold=0.1, end_time_over_tc=5.0, cfl=0.25, samples_per_tc=20,
    shifting=2.0, shifting_surface="tangential", shifting_pairing=0.2,
)

STUDY = {"resolution": [5.0, 7.0]}
THESIS_TEAR_OFF = 3.42
LITERATURE = {"Olejnik & Szewc (SPH)": 4.49, "Dai & Schmidt": 6.49}


def build(p):
    r0 = 0.1 * p.L
    dx = r0 / p.resolution
    n_len = int(round(p.L / dx))
    dx = p.L / n_len                     # whole layers over the period
    hdx = p.h_over_dx
    tc = math.sqrt(p.rho * r0 ** 3 / p.sigma)                                   # (6.23)
    end = p.end_time_over_tc * tc
    W = 2.2 * r0 + 2 * hdx * dx
    nw = math.ceil(W / dx)
    liquid = materials.Constant("liquid", rho=p.rho, eta=p.eta, sigma=p.sigma)
    scene = Scene("plateau_rayleigh", physics=["flow", p.method], dx=dx, h_over_dx=hdx,
                  cfl=p.cfl, end_time=end, output_every=end / 10, periodic=(0,),
                  viscosity="4.41" if p.method == "young_laplace" else "4.38",
                  normal_threshold=p.normal_threshold, shifting=p.shifting,
                  shifting_surface=p.shifting_surface, shifting_pairing=p.shifting_pairing,
                  domain=((0.0, -nw * dx, -nw * dx), (p.L, nw * dx, nw * dx)),
                  monitor_every=tc / p.samples_per_tc)
    k = 2 * math.pi / p.L

    def u_init(x):
        u = np.zeros((len(x), 3))
        u[:, 0] = p.u0 * np.sin(k * x[:, 0])                                    # (6.21)
        return u

    scene.add("jet", Cylinder((0, 0, 0), (p.L, 0, 0), r0), species="liquid",
              material=liquid, u=u_init)

    def monitor(run):
        r = analysis.slice_radii(run, 0, 0.0, p.L, dx, width=2 * dx)
        m = len(r)
        centre = r[m // 4: 3 * m // 4 + 1]                    # the drop at L/2
        return {"r_min_over_r0": float(r.min()) / r0, "r_max_over_r0": float(centre.max()) / r0,
                "kinetic_J": analysis.kinetic_energy(run, p.rho, dx)}

    def report(run):
        rows = run.monitor
        t = np.array([row["time"] for row in rows]) / tc
        rmin = np.array([row["r_min_over_r0"] for row in rows])
        torn = np.nonzero(rmin <= 0.0)[0]
        t_off = float(t[torn[0]]) if len(torn) else float("nan")
        c = analysis.centroid(run)
        comp = bulk_compression(run, hdx)
        gap = analysis.spacing(run, dx)
        metrics = {"tear_off_t_over_tc": t_off, "torn": int(len(torn) > 0),
                   "r_min_end_over_r0": float(rmin[-1]),
                   "r_max_end_over_r0": rows[-1]["r_max_over_r0"],
                   "liquid_particles": run.count("liquid"), "t_c_s": tc,
                   "max_speed": analysis.max_speed(run),
                   "ejected_radially": analysis.out_of_cylinder(run, 3 * r0),
                   "centre_drift_yz_over_dx": float(np.linalg.norm(c[1:])) / dx,
                   "kinetic_max_J": max(row["kinetic_J"] for row in rows),
                   "bulk_compression_mean": comp[0], "bulk_compression_max": comp[1],
                   "spacing_mean_over_dx": gap[0], "spacing_min_over_dx": gap[1]}
        errors = {}
        if np.isfinite(t_off):
            errors = {"tear_off_vs_thesis": abs(t_off - THESIS_TEAR_OFF) / THESIS_TEAR_OFF,
                      "tear_off_vs_olejnik_szewc": abs(t_off - 4.49) / 4.49}
        return {"metrics": metrics,
                "reference": "tear-off time t/t_c: thesis 3.42, Olejnik & Szewc 4.49, "
                             "Dai & Schmidt 6.49", "errors": errors}

    scene.monitor = monitor
    scene.report = report
    return scene
