"""The discrete steady Marangoni profile of the viscous operators on a static lattice column.

    .venv/bin/python benchmarks/viscous_static_column.py [--heights 3 5 10 20] [--plot PNG]

No dynamics: a lattice column of H/dx liquid layers on four wall layers (h = 2 dx, eta = rho
= dx = 1, 18 x 18 particles wide so the centre column has full lateral support), the
velocity u_x constant on each layer.  The viscous operator is linear in the layers'
velocities: applied to each layer's unit profile it gives the matrix A (the acceleration of
the centre column's layers).  The steady state under the Marangoni force tau/(rho dx) on the
top layer and a uniform pressure gradient G with zero net flux solves

    A u - G + (tau / dx) e_top = 0,    sum_k u_k = 0,

against the continuous u_x = tau z (3 z - 2 H) / (4 eta H) (Eq. 6.74 without the slope of
the surface).  Printed per operator: the profile error as the cavity case reports it (the
mean of |u - u_exact| / u_max over the layers), the top layer's speed over the exact one,
and the smallest |eigenvalue| of A, in eta / (rho dx^2).

Operators: "4.38" (the Morris sum, walls at Adami's u~), "4.41" (the same divided by S_a S_b
at the free surface), "stress" (``viscosity="stress"``: the stress divergence with the walls
at their odd image, parsph/physics/wall_image.py) and "stress_u~" (the stress divergence of
the liquid pairs with the walls in the Morris sum at u~, the stress form before 2026-12-25);
"stress:C" is the blend (1 - C) stress + C 4.38 of ``stress_blend = C``, and "stab:C" the
stress form with its stabiliser of weight C (``stress_stabilisation = C``,
parsph.physics.flow.stress_divergence).
docs/flow.md ("The stress form on a static column") has the table and what it shows.
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

FORMS = ("4.38", "4.41", "stress", "stress_u~")


def column(layers, walls=4, half=9, h=2.0):
    """Lattice positions, species, neighbour list and h of the column."""
    from parsph.kernels import SUPPORT, build_neighbours
    from parsph.scene import SPECIES

    g = np.arange(-half, half) + 0.5
    X, Y = np.meshgrid(g, g, indexing="ij")
    z = np.r_[np.arange(layers) + 0.5, -(np.arange(walls) + 0.5)]
    x = np.concatenate([np.c_[X.ravel(), Y.ravel(), np.full(X.size, zk)] for zk in z])
    species = np.where(x[:, 2] > 0, SPECIES["liquid"], SPECIES["wall"]).astype(np.int8)
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    return x, species, ip, ind, h


def acceleration(form, x, species, ip, ind, h, u):
    """The viscous acceleration of ``form`` (see the module's doc) for velocities ``u``."""
    from parsph.physics.flow import (shepard_split, stress_divergence, viscous_accel,
                                     viscous_stress, wall_velocity)
    from parsph.physics.wall_image import wall_image

    n = len(x)
    one = np.ones(n)
    liquid = species == 0
    S, Sl, uw = np.zeros(n), np.zeros(n), np.zeros((n, 3))
    shepard_split(x, one, species, ip, ind, h, 3, S, Sl)
    wall_velocity(x, one, u, species, Sl, ip, ind, h, 3, uw)
    f = np.zeros((n, 3))
    if form in ("4.38", "4.41"):
        viscous_accel(x, one, one, one, u, uw, species, S, 0.95, form == "4.41", True, ip, ind,
                      h, 3, f)
        return f
    imaged = np.zeros(n, np.int8)
    if form == "stress" or form.startswith("stab:"):
        depth = np.where(liquid, 0.0, -x[:, 2])
        normal = np.zeros((n, 3))
        normal[~liquid, 2] = 1.0
        wall_image(x, one, u, species, depth, normal, ip, ind, h, 3, 1.0, uw, imaged)
    im = imaged == 1
    sp = np.where(im, 0, species).astype(np.int8)
    M = np.zeros((n, 9))
    viscous_accel(x, one, one, one, u, uw, sp, S, 0.95, False, False, ip, ind, h, 3, f)
    s = float(form.split(":")[1]) if form.startswith("stab:") else 0.0
    u_mix = np.where(im[:, None], uw, u)
    G, L = np.zeros((n if s > 0 else 0, 9)), np.zeros((n if s > 0 else 0, 9))
    viscous_stress(x, one, one, u_mix, sp, ip, ind, h, 3, M, G, L)
    stress_divergence(x, one, one, one, u_mix, sp, M, G, L, s, ip, ind, h, 3, f)
    return f


def operator(form, H):
    """A[k, j]: the mean x-acceleration of the centre column's layer k for u_x = 1 on layer j."""
    if form.startswith("stress:"):                  # the blend of stress_blend = c
        c = float(form.split(":")[1])
        return (1.0 - c) * operator("stress", H) + c * operator("4.38", H)
    x, species, ip, ind, h = column(H)
    liquid = species == 0
    centre = (np.abs(x[:, 0]) < 1) & (np.abs(x[:, 1]) < 1) & liquid
    layer = np.rint(x[:, 2] - 0.5).astype(int)
    A = np.zeros((H, H))
    for j in range(H):
        u = np.zeros((len(x), 3))
        u[liquid & (layer == j), 0] = 1.0
        f = acceleration(form, x, species, ip, ind, h, u)
        for k in range(H):
            A[k, j] = f[centre & (layer == k), 0].mean()
    return A


def steady(A, tau=1.0):
    """(u per layer, G) of the steady column, and the exact profile at the layers."""
    H = A.shape[0]
    K = np.zeros((H + 1, H + 1))
    K[:H, :H] = A
    K[:H, H] = -1.0
    K[H, :H] = 1.0
    b = np.zeros(H + 1)
    b[H - 1] = -tau
    sol = np.linalg.solve(K, b)
    z = np.arange(H) + 0.5
    exact = tau * z * (3 * z - 2 * H) / (4 * H)
    return sol[:H], sol[H], exact


def study(H, form):
    A = operator(form, H)
    u, G, exact = steady(A)
    scale = abs(exact[-1])
    return {"error": float(np.mean(np.abs(u - exact)) / scale),
            "top": float(u[-1] / exact[-1]),
            "eig_min": float(np.min(np.abs(np.linalg.eigvals(A)))),
            "u": u, "exact": exact, "G": float(G)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--heights", type=int, nargs="+", default=[3, 5, 10, 20])
    ap.add_argument("--forms", nargs="+", default=list(FORMS),
                    help=f"among {', '.join(FORMS)}, or stress:C (the blend of stress_blend = C), "
                    "or stab:C (stress_stabilisation = C)")
    ap.add_argument("--profiles", action="store_true", help="print the layers' velocities")
    ap.add_argument("--plot", metavar="PNG", help="plot the error against H/dx and the "
                    "profiles at the largest height")
    a = ap.parse_args(argv)
    results = {}
    print("| H/dx | " + " | ".join(f"{f}: error, u_top/u_exact, min |eig|" for f in a.forms)
          + " |")
    print("|---" * (len(a.forms) + 1) + "|")
    for H in a.heights:
        cells = []
        for f in a.forms:
            r = study(H, f)
            results[H, f] = r
            cells.append(f"{100 * r['error']:.1f} %, {r['top']:.2f}, {r['eig_min']:.4f}")
            if a.profiles:
                print(f"  {f} H={H}: u = {np.round(r['u'], 3).tolist()}; exact "
                      f"{np.round(r['exact'], 3).tolist()}", file=sys.stderr)
        print(f"| {H} | " + " | ".join(cells) + " |")
    if a.plot:
        plot(results, a.heights, a.forms, a.plot)


def plot(results, heights, forms, path):
    """Error against H/dx per operator (left) and the steady profiles at the largest H."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for f in forms:
        ax.loglog(heights, [100 * results[H, f]["error"] for H in heights], "o-", label=f)
    ax.set_xlabel("liquid layers H/dx")
    ax.set_ylabel("steady profile error [%]")
    ax.legend(fontsize=8)
    H = max(heights)
    z = np.arange(H) + 0.5
    bx.plot(results[H, forms[0]]["exact"], z, "k-", lw=2, label="exact")
    for f in forms:
        u = results[H, f]["u"]
        if np.abs(u).max() < 3 * np.abs(results[H, f]["exact"]).max():   # not the zig-zag
            bx.plot(u, z, "o", ms=3, label=f)
    bx.set_xlabel("u_x tau / (eta dx)")
    bx.set_ylabel("layer z / dx")
    bx.set_title(f"H/dx = {H}", fontsize=9)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
