"""Plot the heated-cavity profiles (cases/validation/marangoni_cavity.py) against Eq. 6.74.

    python benchmarks/marangoni_study.py OUT.png RESULTS_DIR [RESULTS_DIR ...] [--cost COST.png]

Each RESULTS_DIR is a run of the case (its summary.json holds the y-averaged u_x(z) at
x = L/2, averaged over the last third of the run); the figure shows them with the analytic
profile u_x(z) = sigma_T dT z/(4 eta H L) (3 z - 2 H) and prints a table row per run.  With
``--cost`` a second figure gives the error against L/dx and against the wall time, one line per
series (the free-surface threshold and Fr of the runs).
"""
import itertools
import json
import os
import sys
from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
from parsph.case import load_module  # noqa: E402

# the case's default Fr (Eq. 6.77, the thesis's); runs at another Fr say so in the legend
THESIS_FR = load_module(os.path.join(ROOT, "cases", "validation",
                                     "marangoni_cavity.py")).PARAMETERS["Fr"]


def threshold(s):
    """The run's free-surface threshold: the case parameter, or in runs older than it the
    scene setting given with --set, else the scene's default 0.95."""
    if "free_surface_shepard" in s["parameters"]:
        return s["parameters"]["free_surface_shepard"]
    for a in s.get("command", []):
        if a.startswith("free_surface_shepard="):
            return float(a.split("=", 1)[1])
    return 0.95


def series_label(s):
    """The free-surface threshold and, where it is not the thesis's, the Froude number."""
    p = s["parameters"]
    thr = threshold(s)
    fr = "" if p.get("Fr", THESIS_FR) == THESIS_FR else f", Fr {p['Fr']:g}"
    return f"S <= {thr:g}{fr}"


def cost_plot(out, runs):
    """Error against L/dx and against wall time, a line per series."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.0, 3.8))
    series = {}
    for p, s in runs:
        series.setdefault(series_label(s), []).append(
            (p["L_over_dx"], s["wall_time_s"], 100 * s["errors"]["u_x_profile"]))
    for (label, pts), marker in zip(sorted(series.items()), itertools.cycle("osd^v<>")):
        pts.sort()
        n, t, e = (np.array(v) for v in zip(*pts))
        a1.plot(n, e, marker + "-", label=label)
        a2.plot(t, e, marker + "-", label=label)
    for a in (a1, a2):
        a.axhline(1.5, color="0.6", ls="--", lw=0.8)
        a.set_xscale("log")
        a.set_ylabel("mean error of u_x(z) [% of u_max]")
        a.grid(True, which="both", alpha=0.3)
    ticks = sorted({p["L_over_dx"] for p, _ in runs})
    a1.set_xticks(ticks)
    a1.set_xticks([], minor=True)
    a1.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    a1.annotate("thesis, L/dx = 80: 1.5 %", (ticks[0], 1.5), textcoords="offset points",
                xytext=(2, 4), fontsize=8, color="0.4")
    a1.set_xlabel("L / dx")
    a2.set_xlabel("wall time [s] (one core of the 2-core VM)")
    a1.legend(fontsize=8)
    fig.suptitle("Heated cavity (Sec. 6.2.3.6): error and cost")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(out, dirs, cost=None):
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    p = None
    runs = []
    print("| L/dx | series | delta_s | particles | steps | wall time [s] | error u_x(z) "
          "| u_x surface layer (Eq. 6.74 there) | layer / columns | force per area / tau |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for marker, d in zip(itertools.cycle("osd^v<>"), dirs):
        s = json.load(open(Path(d) / "summary.json"))
        p = s["parameters"]
        m = s["metrics"]
        H = p["L"] / 8.0
        z = np.array(m["profile_z"]) / H
        # runs made before the setting existed: normalised if the term reports its scale
        delta = p.get("marangoni_delta") or (
            "normalised" if "delta_scale_max" in s.get("terms", {}).get("marangoni", {})
            else "1/dx")
        runs.append((p, s))
        ax.plot(m["profile_u"], z, marker, label=f"SPH L/dx = {p['L_over_dx']:g} "
                f"({series_label(s)})")
        share = m.get("force_per_area_over_tau")
        print(f"| {p['L_over_dx']:g} | {series_label(s)} | {delta} | {s['particles']} "
              f"| {s['steps']} | {s['wall_time_s']:.0f} | {s['errors']['u_x_profile']:.4f} "
              f"| {m['u_surface']:.4f} ({m['u_surface_exact']:.4f}) "
              f"| {m['layer_particles_over_columns']:.3f} "
              f"| {'-' if share is None else f'{share:.3f}'} |")
    L, H = p["L"], p["L"] / 8.0
    tau = p["sigma_T"] * p["dT"] / L
    zz = np.linspace(0, H, 200)
    ax.plot(tau * zz / (4 * p["eta"] * H) * (3 * zz - 2 * H), zz / H, "k-", label="Eq. 6.74")
    ax.axvline(0, color="0.8", lw=0.8)
    ax.set_xlabel("u_x(L/2, z) [m/s] (averaged over y)")
    ax.set_ylabel("z / H")
    ax.set_title("Marangoni flow in a heated cavity (Sec. 6.2.3.6)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    if cost:
        cost_plot(cost, runs)


if __name__ == "__main__":
    args = sys.argv[1:]
    cost = None
    if "--cost" in args:
        i = args.index("--cost")
        cost = args[i + 1]
        del args[i:i + 2]
    main(args[0], args[1:], cost)
