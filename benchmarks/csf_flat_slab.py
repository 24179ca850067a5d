"""A flat liquid slab with the CSF body force at a fixed curvature: the free-surface rows'
step-to-step switching without a curved surface (docs/flow.md, "Hysteresis of the
free-surface rows").

The slab is periodic in x and y (``width`` x ``width`` lattice columns) with free faces at
z = +-H/2 (``layers`` lattice layers), no gravity, and the CSF body force of Eq. 6.28.  Its
curvature estimate is replaced by a constant kappa0 = 1/(1 mm) (so 2 sigma kappa0 = 20 Pa), so
that the force is the flat face's.  The positions start jittered by +-``jitter`` dx (seeded)
so that the layers are not exactly alike.  Printed for every step: the mean pressure of the
middle half of the slab, the count of free-surface rows (``surface_rows`` of flow_steps.csv)
and, at the end, the mean step-to-step change of both over the second half of the run.

This file is a case (``build``) and its own driver.  The driver wraps the curvature kernel,
which a case file cannot do; it is a probe, not a validation case:

    python benchmarks/csf_flat_slab.py OUT [--set free_surface_hysteresis=0.02] [--set cfl=0.1]
"""
import argparse
import os
import sys

import numpy as np

from parsph import Box, Scene, materials

KAPPA0 = 1000.0        # 1/m: the mean curvature of a 1 mm drop, so 2 sigma kappa0 = 20 Pa

PARAMETERS = dict(dx=1e-4, layers=16, width=12, eta=0.05, end_time=0.012, cfl=0.25,
                  h_over_dx=2.0, normal_threshold=0.3, viscosity="4.38",
                  free_surface_shepard=0.95, free_surface_hysteresis=0.0, shepard_scaling=None,
                  jitter=0.1)


def build(p):
    dx = p.dx
    L, H = p.width * dx, p.layers * dx
    liquid = materials.Constant("liquid", rho=1000.0, eta=p.eta, sigma=0.01)
    Z = H / 2 + 3 * p.h_over_dx * dx
    s = Scene("csf_flat_slab", physics=["flow", "csf"], dx=dx, h_over_dx=p.h_over_dx,
              cfl=p.cfl, end_time=p.end_time, viscosity=p.viscosity,
              normal_threshold=p.normal_threshold, shepard_scaling=p.shepard_scaling,
              free_surface_shepard=p.free_surface_shepard,
              free_surface_hysteresis=p.free_surface_hysteresis,
              domain=((0, 0, -Z), (L, L, Z)), periodic=(0, 1), monitor_every=0.0)
    s.add("slab", Box((0, 0, -H / 2), (L, L, H / 2)), species="liquid", material=liquid)
    s.jitter = p.jitter

    def monitor(run):
        x = run.x("liquid")
        mid = np.abs(x[:, 2]) < H / 4
        pr = run.field("p", "liquid")
        return {"p_mid": run.sum(pr[mid].sum()) / run.sum(int(mid.sum()))}

    s.monitor = monitor
    return s


def fixed_curvature(original):
    """``original`` (the CSF curvature kernel, ``liquid_curvature``) with its curvature replaced
    by KAPPA0; S^n and the rest as computed."""

    def curvature(x, vol, species, nhat, nmag, tangent, indptr, indices, h, dim, kappa, Sn):
        original(x, vol, species, nhat, nmag, tangent, indptr, indices, h, dim, kappa, Sn)
        kappa[:] = KAPPA0

    return curvature


def _patch():
    """Constant curvature for the CSF term; jittered initial positions."""
    import parsph.physics.surface_tension as st
    import parsph.scene as sc

    st.liquid_curvature = fixed_curvature(st.liquid_curvature)
    generate = sc.Scene.generate

    def jittered(self):
        d = generate(self)
        j = getattr(self, "jitter", 0.0)
        if j:
            rng = np.random.default_rng(7)
            d["x"] = d["x"] + rng.uniform(-j, j, d["x"].shape) * self.dx
        return d

    sc.Scene.generate = jittered


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    a = ap.parse_args(argv)
    _patch()
    from mpi4py import MPI

    from parsph.api import run_case

    s = run_case(os.path.abspath(__file__), MPI.COMM_SELF, out=a.out, set_texts=a.set)
    mon = np.genfromtxt(os.path.join(a.out, "monitor_steps.csv"), delimiter=",", names=True)
    steps = np.genfromtxt(os.path.join(a.out, "flow_steps.csv"), delimiter=",", names=True)
    for m, r in zip(mon[1:], steps):
        print(f"step {int(m['step']):4d}  p_mid {m['p_mid']:7.2f} Pa  "
              f"surface_rows {int(r['surface_rows'])}")
    half = len(steps) // 2
    dp = np.mean(np.abs(np.diff(mon["p_mid"][1:][half:])))
    dn = np.mean(np.abs(np.diff(steps["surface_rows"][half:])))
    print(f"second half: p_mid {np.mean(mon['p_mid'][1:][half:]):.2f} Pa, step-to-step "
          f"{dp:.2f} Pa; surface rows change by {dn:.1f} a step; wall {s['wall_time_s']:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
