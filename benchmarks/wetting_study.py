"""Sessile-drop study for docs/wetting.md: table and figure from finished runs.

Each argument is LABEL=RESULTS_DIR of a run of cases/validation/sessile_drop.py (its
summary.json, monitor_steps.csv and last particles_*.h5); a LABEL that starts with ``-`` is
put in the table only, not in the figure.  Writes the markdown table to stdout
and docs/figures/wetting_sessile.png: (a) the drop profiles at the end (liquid particles,
x against height in the slab |y - y_c| < dx, the two rows next to the axis) with the
spherical cap of Eqs. 6.65-6.67, (b) the measured contact angle against time, (c) the
kinetic energy against time, (d) what the accuracy costs: the relative error of the angle
at the end (summary.json's ``errors.contact_angle``) against the run's wall time, each point
marked with its r0/dx.  ``--fig PATH`` writes the figure there instead.

    .venv/bin/python benchmarks/wetting_study.py "60=/tmp/wetting_a60_6" "120=/tmp/wetting_a120_6"
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cases", "validation"))
from sessile_drop import cap  # noqa: E402


def load(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    with open(os.path.join(d, "monitor_steps.csv")) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    last = sorted(glob.glob(os.path.join(d, "particles_0*.h5")))[-1]
    with h5py.File(last) as h:
        x = h["x"][:]
    return s, rows, x[x[:, 2] > 0]           # the wall lies below z = 0


def main(args, fig_path):
    runs = [a.split("=", 1) for a in args]
    fig, ax = plt.subplots(1, 4, figsize=(20, 4.4))
    print("| Theta_inf | Theta^s | r0/dx | particles (liquid) | steps | t_end [s] | wall [s] "
          "| Theta [deg] | error [deg] | H/r0 (6.66) | B/r0 (6.67) | E_kin end [J] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, d in runs:
        s, rows, x = load(d)
        m = s["metrics"]
        plot = not label.startswith("-")
        label = label.lstrip("-")
        dx = s["dx"]
        r0 = m["r0_eff_over_r0"] * 1e-3
        th = m["theta_deg"]
        print(f"| {m['theta_inf_deg']:g} | {m['theta_solid_deg'] or '-'} | {1e-3 / dx:g} | "
              f"{s['particles']} ({m['liquid_particles']:g}) | {s['steps']} | {s['sim_time']:g} | "
              f"{s['wall_time_s']:.0f} | {th:.1f} | {th - m['theta_inf_deg']:+.1f} | "
              f"{m['H_over_r0']:.2f} ({m['H_exact_over_r0']:.2f}) | "
              f"{m['B_over_r0']:.2f} ({m['B_exact_over_r0']:.2f}) | {m['E_kin_end']:.1e} |")
        if not plot:
            continue
        c = x[:, :2].mean(axis=0)
        sl = np.abs(x[:, 1] - c[1]) < dx            # the two lattice rows next to the axis
        p = ax[0].plot((x[sl, 0] - c[0]) / r0, x[sl, 2] / r0, "o", ms=3, label=label)
        rc, H, B = cap(m["theta_inf_deg"], r0)
        phi = np.linspace(-1, 1, 200) * math.asin(min(B / rc, 1.0))
        if H > rc:
            phi = np.linspace(-1, 1, 200) * (math.pi - math.asin(min(B / rc, 1.0)))
        ax[0].plot(rc * np.sin(phi) / r0, (H - rc + rc * np.cos(phi)) / r0, "-",
                   color=p[0].get_color(), lw=1)
        t = [r["time"] for r in rows]
        ax[1].plot(t, [r["theta"] for r in rows], "-", color=p[0].get_color(), label=label)
        ax[1].axhline(m["theta_inf_deg"], color=p[0].get_color(), ls=":", lw=1)
        ax[2].semilogy(t[1:], [max(r["E_kin"], 1e-20) for r in rows[1:]], "-",
                       color=p[0].get_color(), label=label)
        ax[3].loglog(s["wall_time_s"], s["errors"]["contact_angle"], "o",
                     color=p[0].get_color(), label=label)
        ax[3].annotate(f"{1e-3 / dx:g}", (s["wall_time_s"], s["errors"]["contact_angle"]),
                       textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax[0].set(xlabel="x / r0 (slab |y| < dx)", ylabel="z / r0", aspect="equal",
              title="(a) particles at the end; lines: cap of Eqs. 6.65-6.67")
    ax[1].set(xlabel="t [s]", ylabel="Theta (Eqs. 6.63, 6.64) [deg]",
              title="(b) measured contact angle; dotted: Theta_inf")
    ax[2].set(xlabel="t [s]", ylabel="E_kin [J]", title="(c) kinetic energy of the liquid")
    ax[3].set(xlabel="wall time [s]", ylabel="|Theta - Theta_inf| / Theta_inf at the end",
              title="(d) error against cost; numbers: r0/dx")
    for a in ax:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=110)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="*", metavar="LABEL=RESULTS_DIR",
                    help="a finished run of cases/validation/sessile_drop.py; a LABEL that "
                         "starts with - goes into the table only")
    ap.add_argument("--fig", default=os.path.join(HERE, "..", "docs", "figures",
                                                  "wetting_sessile.png"),
                    help="where to write the figure (default docs/figures/wetting_sessile.png)")
    a, extra = ap.parse_known_args()
    # a table-only "-LABEL=DIR" reads to argparse as an unknown option: it is a run
    runs = a.runs + [r for r in extra if r.startswith("-") and "=" in r]
    bad = [r for r in extra if r not in runs] + [r for r in runs if "=" not in r]
    if bad:
        ap.error(f"expected LABEL=RESULTS_DIR, got {bad[0]!r}")
    if not runs:
        ap.error("no runs given")
    missing = [r for r in runs if not os.path.exists(os.path.join(r.split("=", 1)[1],
                                                                  "summary.json"))]
    if missing:
        ap.error(f"no summary.json in the results folder of {missing[0]!r}")
    main(runs, a.fig)
