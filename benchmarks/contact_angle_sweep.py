"""Sessile drops over Table 6.1's contact angles (thesis Sec. 6.2.3.3, Fig. 6.17b): table and plot.

Each RUN_DIR is a results folder of ``cases/validation/sessile_drop.py`` (its summary.json and
monitor_steps.csv), one contact angle and one resolution each.  Writes ``contact_angle_sweep.png``
(or ``--name``) into ``--out`` (default docs/figures): (a) the measured angle (Eqs. 6.63, 6.64)
against Theta_inf per series (a resolution; runs made with ``--set nonwetting_normals=all`` or
``--set surface=pairwise_tension`` form series of their own), with the thesis's band (0.8-4.4 % for 15-135 degrees, 14.3 % at 150,
r0/dx = 20 at 1 s); (b) its relative error against Theta_inf; (c) the error against the wall
time, one point per run; (d) the kinetic energy of the liquid against time at the finest
resolution given (its longest runs).  Prints a markdown table (one row per run) and, per
series, the mean and largest relative error with the summed wall time.

    python benchmarks/contact_angle_sweep.py /tmp/sweep/a*_r6 /tmp/sweep/a*_r8 --out docs/figures
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from surface_tension_plots import runs as summaries  # noqa: E402 (benchmarks/, this folder)
from surface_tension_plots import settings  # noqa: E402

THESIS_BAND = (0.008, 0.044)   # Fig. 6.17b, 15-135 degrees
THESIS_150 = 0.143


def series(s):
    """(r0/dx, end time [ms], normals from all, pair forces, started as the cap) of a run:
    runs with ``nonwetting_normals=all``, with ``surface=pairwise_tension``, with
    ``initial_shape=cap``, and runs to another end time than the case's 50 ms, form series of
    their own."""
    return (s["parameters"]["r0_over_dx"], round(1e3 * s["sim_time"], 3),
            settings(s).get("nonwetting_normals", "liquid") == "all", pairwise(s),
            s["parameters"].get("initial_shape", "hemisphere") == "cap")


def pairwise(s):
    return s["parameters"].get("surface", "csf") == "pairwise_tension"


def label(key):
    res, t_end, from_all, pairs, from_cap = key
    return (f"r0/dx = {res:g}" + (f", {t_end:g} ms" if t_end != 50.0 else "")
            + (", normals from all (Theta > 90)" if from_all else "")
            + (", pair forces" if pairs else "") + (", started as the cap" if from_cap else ""))


def variant(key):
    """The short tag of a series' variants, as in the table's r0/dx column and the kinetic
    energy's legend: " (all)", " (pairs)", " (cap)"."""
    return "".join(f" ({tag})" for tag, on in zip(("all", "pairs", "cap"), key[2:]) if on)


def continuation_only(s):
    """A restart whose checkpoint predates the recorded wall time: its wall_time_s is the
    continuation's alone."""
    return bool(s.get("restarted_from")) and s.get("wall_time_before_s") is None


def wall_cell(s):
    return f"{s['wall_time_s']:.0f}" + ("*" if continuation_only(s) else "")


def base_radius(s):
    """The B that the run's Theta used: B_max for the extent measure (the case's ``measure``,
    by default "extent" for pair forces), else B."""
    measure = s["parameters"].get("measure") or ("extent" if pairwise(s) else "layer")
    return s["metrics"]["B_max_over_r0" if measure == "extent" else "B_over_r0"]


def load(dirs):
    """(summary, monitor rows) of the sessile-drop runs without gravity among ``dirs``."""
    out = [(s, s["_monitor"]) for s in summaries(dirs)
           if "theta_inf_deg" in s.get("metrics", {}) and not s["metrics"].get("bond")]
    return sorted(out, key=lambda r: (series(r[0]), r[0]["metrics"]["theta_inf_deg"]))


def table(runs):
    print("| Theta_inf | Theta^s | r0/dx | particles (liquid) | steps | t_end [ms] | wall [s] "
          "| steal | Theta [deg] | error | late spread [deg] | H/r0 (6.66) | B/r0 (6.67; B_max for the extent measure) "
          "| E_kin end / max | farthest / r0 | detached |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s, _ in runs:
        m = s["metrics"]
        steal = s.get("steal_percent")
        th = m["theta_deg"]
        ts = m["theta_solid_deg"]
        d = m.get("detached_particles")          # runs made before the metric: "-"
        detached = "-" if d is None else f"{d:.0f}"
        print(f"| {m['theta_inf_deg']:g} | {f'{ts:g}' if ts else '-'} | "
              f"{s['parameters']['r0_over_dx']:g}{variant(series(s))} | "
              f"{s['particles']:,} ({m['liquid_particles']:,.0f}) | {s['steps']} | "
              f"{1e3 * s['sim_time']:g} | {wall_cell(s)} | "
              f"{'-' if steal is None else f'{steal:.2f} %'} | {th:.1f} | "
              f"{th - m['theta_inf_deg']:+.1f} ({100 * m['theta_rel_error']:.1f} %) | "
              f"{m['theta_late_spread_deg']:.1f} | "
              f"{m['H_over_r0']:.2f} ({m['H_exact_over_r0']:.2f}) | "
              f"{base_radius(s):.2f} ({m['B_exact_over_r0']:.2f}) | "
              f"{m['E_kin_end'] / max(m['E_kin_max'], 1e-300):.1e} | "
              f"{m['farthest_over_r0']:.2f} | "
              f"{detached} |")
    if any(continuation_only(s) for s, _ in runs):
        print("\n\\* the continuation's wall time alone: its checkpoint was written before "
              "parsph recorded the wall time so far")
    print()
    print("| series | runs | mean error | largest error (Theta_inf) | wall time, all runs |")
    print("|---|---|---|---|---|")
    for key in sorted({series(s) for s, _ in runs}):
        sel = [s for s, _ in runs if series(s) == key]
        err = np.array([s["metrics"]["theta_rel_error"] for s in sel])
        worst = sel[int(np.argmax(err))]["metrics"]["theta_inf_deg"]
        wall = sum(s["wall_time_s"] for s in sel)
        print(f"| {label(key)} | {len(sel)} | {100 * err.mean():.1f} % | {100 * err.max():.1f} % "
              f"({worst:g} deg) | {wall:.0f} s |")


def plot(runs, path):
    fig, ax = plt.subplots(1, 4, figsize=(19, 4.4))
    keys = sorted({series(s) for s, _ in runs})
    th = np.linspace(10, 155, 50)
    band = np.where(th <= 135, THESIS_BAND[1], THESIS_150)
    ax[0].fill_between(th, th * (1 - band), th * (1 + band), color="0.85",
                       label="thesis (csf + wetting, r0/dx = 20, 1 s)")
    ax[0].plot(th, th, "k:", lw=1)
    ax[1].fill_between(th, 100 * np.where(th <= 135, THESIS_BAND[0], 0.0), 100 * band,
                       color="0.85", label="thesis")
    for key in keys:
        sel = [(s, rows) for s, rows in runs if series(s) == key]
        a = [s["metrics"]["theta_inf_deg"] for s, _ in sel]
        t = [s["metrics"]["theta_deg"] for s, _ in sel]
        e = [100 * s["metrics"]["theta_rel_error"] for s, _ in sel]
        w = [s["wall_time_s"] for s, _ in sel]
        line = ax[0].plot(a, t, "o-", label=label(key))
        ax[1].plot(a, e, "o-", color=line[0].get_color(), label=label(key))
        ax[2].loglog(w, e, "o", color=line[0].get_color(), label=label(key))
    finest = max(keys)[:2]                  # the finest resolution's longest runs
    cmap = plt.get_cmap("viridis")
    sel = [(s, rows) for s, rows in runs if series(s)[:2] == finest]
    for k, (s, rows) in enumerate(sel):
        t = [r["time"] for r in rows[1:]]
        ax[3].semilogy(t, [max(r["E_kin"], 1e-20) for r in rows[1:]], "-",
                       color=cmap(k / max(len(sel) - 1, 1)),
                       label=f"{s['metrics']['theta_inf_deg']:g} deg{variant(series(s))}")
    ax[0].set(xlabel="Theta_inf [deg]", ylabel="measured Theta [deg]",
              title="(a) contact angle (Eqs. 6.63, 6.64) at the end")
    ax[1].set(xlabel="Theta_inf [deg]", ylabel="|Theta - Theta_inf| / Theta_inf [%]",
              title="(b) relative error")
    ax[2].set(xlabel="wall time [s] (one rank)", ylabel="relative error [%]",
              title="(c) error against cost, one point per angle")
    ax[3].set(xlabel="t [s]", ylabel="E_kin [J]",
              title=f"(d) kinetic energy of the liquid, r0/dx = {finest[0]:g}, "
                    f"{finest[1]:g} ms")
    for a in ax:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="results folders of sessile_drop.py")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "..", "docs", "figures"))
    ap.add_argument("--name", default="contact_angle_sweep.png", help="the figure's file name")
    args = ap.parse_args(argv)
    runs = load(args.runs)
    if not runs:
        raise SystemExit("no sessile-drop summaries (without bond) among the folders given")
    table(runs)
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, args.name)
    plot(runs, path)
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
