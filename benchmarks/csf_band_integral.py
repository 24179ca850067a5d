"""The CSF body force's weight across a flat lattice face (docs/surface_tension.md, "The delta
function of Eq. 6.26").

For the column of particles through the middle of a flat face of a cubic lattice slab, this
prints the kept normals' lengths |n~| (Eqs. 6.5, 6.6), their Shepard sums S^n (6.29), and the
band sums of (1 + 1/S^n) |n| dx (Eq. 6.28) with the smoothed and with the raw normal (6.4) as
the delta function of Eq. 6.26, and of 2 |n~| dx (Eq. 6.27).  A balance of the force across the
band alone gives the pressure jump sigma kappa times that sum; the jump is 2 sigma kappa.

    python benchmarks/csf_band_integral.py [--h-over-dx 2.0 2.5] [--eps 0.3 0.1]
"""
import argparse

import numpy as np

from parsph.kernels.neighbours import build_neighbours
from parsph.kernels.operators import NEIGHBOURS_LIQUID, raw_normals, smooth_normals
from parsph.physics.surface_tension import liquid_curvature


def band(h_over_dx, eps_h, layers=12, width=16):
    """Depth (in dx), S^n, |n~| h and |n| h of the kept normals of the middle column of the
    slab's upper face, and the three band sums (units of dx = 1)."""
    h = float(h_over_dx)
    g = np.arange(width, dtype=float)
    X, Y, Z = np.meshgrid(g, g, np.arange(layers, dtype=float), indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    n = len(x)
    vol = np.ones(n)
    species = np.zeros(n, np.int8)
    indptr, indices = build_neighbours(x, n, 2.0 * h)
    nraw = np.zeros((n, 3))
    raw_normals(x, vol, species, NEIGHBOURS_LIQUID, True, indptr, indices, h, 3, nraw)
    nhat, nmag = np.zeros((n, 3)), np.zeros(n)
    smooth_normals(x, vol, species, nraw, NEIGHBOURS_LIQUID, eps_h / h, indptr, indices, h, 3,
                   nhat, nmag)
    kappa, Sn = np.zeros(n), np.zeros(n)
    liquid_curvature(x, vol, species, nhat, nmag, False, indptr, indices, h, 3, kappa, Sn)
    c = width // 2
    col = (x[:, 0] == c) & (x[:, 1] == c) & (x[:, 2] >= layers / 2) & (nmag > 0)
    order = np.argsort(-x[col, 2])
    depth = (layers - 1 - x[col, 2])[order]
    sn, m = Sn[col][order], nmag[col][order]
    raw = np.linalg.norm(nraw[col], axis=1)[order]
    fac = 1.0 + 1.0 / sn
    return depth, sn, m * h, raw * h, float(np.sum(fac * m)), float(np.sum(fac * raw)), \
        float(np.sum(2.0 * m))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--h-over-dx", type=float, nargs="+", default=[2.0, 2.5])
    ap.add_argument("--eps", type=float, nargs="+", default=[0.3, 0.1],
                    help="epsilon_n in units of 1/h")
    a = ap.parse_args(argv)
    for hdx in a.h_over_dx:
        for eps in a.eps:
            depth, sn, m, raw, smoothed_sum, raw_sum, two_sum = band(hdx, eps)
            print(f"h = {hdx:g} dx, epsilon_n = {eps:g}/h: sum (1 + 1/S^n)|n~| dx = "
                  f"{smoothed_sum:.3f}, with the raw |n| {raw_sum:.3f}, sum 2|n~| dx = "
                  f"{two_sum:.3f}")
            for d, s, mm, r in zip(depth, sn, m, raw):
                print(f"    depth {d:.0f} dx: S^n {s:.3f}, |n~| {mm:.3f}/h, |n| {r:.3f}/h")


if __name__ == "__main__":
    main()
