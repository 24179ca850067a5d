"""The liquid wedge at the edge of the pinning case (cases/validation/pinning.py, thesis
Sec. 6.2.3.5), from the snapshots of its runs: table and figure for docs/validation.md.

For each run folder (``summary.json`` and ``particles_*.h5``; run with ``--set
output_every=0.002`` or so, the case writes ten snapshots otherwise) the script evaluates, on
every snapshot, the case's own measures: the opening of the liquid wedge at the edge
(``edge_angle``: Gibbs' criterion lets the contact line pass at Theta_inf + psi), the share of
the liquid more than h down the second plane and the centre of mass beyond the edge.  Runs
with the same psi, resolution, body acceleration, gap and substrate (``side``, ``behind``)
form one series (a run and its continuations with ``--restart``).  The liquid is told from
the walls by moving (wall particles never move).

    python benchmarks/pinning_edge.py RUN_DIRS... --out docs/figures --name pinning_edge.png
"""
import argparse
import glob
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
from parsph.case import load_module  # noqa: E402

PIN = load_module(os.path.join(ROOT, "cases", "validation", "pinning.py"))


def series_key(s):
    p = s["parameters"]
    return (p["psi"], p["resolution"], p["accel"], p["gap"], p.get("side"), p.get("behind"))


def label(key):
    psi, res, accel, gap, side, behind = key
    return (f"psi = {psi:g}, r0/dx = {res:g}, a = {accel:g} m/s^2"
            + (f", gap {1e3 * gap:g} mm" if gap != PIN.PARAMETERS["gap"] else "")
            + (f", side {1e3 * side:g} mm" if side is not None else "")
            + (f", behind {1e3 * behind:g} mm" if behind is not None else ""))


def measure(run_dir):
    """(summary, rows of (t, edge angle, share beyond, centre beyond / r0))."""
    s = json.load(open(os.path.join(run_dir, "summary.json")))
    p = s["parameters"]
    dx = p["r0"] / p["resolution"]
    xe = s["metrics"]["edge_x_over_r0"] * p["r0"]
    files = sorted(glob.glob(os.path.join(run_dir, "particles_*.h5")))
    with h5py.File(files[0]) as f0, h5py.File(files[-1]) as f1:
        liquid = np.any(f0["x"][:] != f1["x"][:], axis=1)
    rows = []
    for fn in files:
        with h5py.File(fn) as f:
            x = f["x"][:][liquid]
            t = float(f.attrs["time"])
        down = PIN.down_second_plane(x, xe, p["psi"])
        rows.append((t, PIN.edge_angle(x, xe, dx), float(np.mean(down > p["h_over_dx"] * dx)),
                     (x[:, 0].mean() - xe) / p["r0"]))
    return s, rows


def first(rows, cond):
    return next((r[0] for r in rows if cond(r)), None)


def ms(t):
    return "-" if t is None else f"{1e3 * t:.0f}"


def order(key):
    return tuple(-1.0 if v is None else v for v in key)     # None: the case's default


def deg(a):
    return f"{a:.0f}" if np.isfinite(a) else "-"        # -inf: no liquid near the edge


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--name", default="pinning_edge.png")
    a = ap.parse_args(argv)
    series = {}
    for d in a.runs:
        s, rows = measure(d)
        k = series_key(s)
        old = series.get(k)
        if old is None:
            series[k] = (s, rows)
        else:       # a continuation: the longer run's summary, the rows merged by time
            last = s if s["sim_time"] > old[0]["sim_time"] else old[0]
            merged = {r[0]: r for r in old[1] + rows}
            series[k] = (last, [merged[t] for t in sorted(merged)])
    print("| psi | r0/dx | a [m/s^2] | gap [mm] | side / behind [mm] | particles (liquid) "
          "| t_end [ms] | wall [s] | steal | Theta_inf + psi | angle reaches it [ms] "
          "| liquid beyond h from [ms] "
          "| largest angle before [deg] | centre beyond / r0 at the end "
          "| share beyond at the end |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in sorted(series, key=order):
        s, rows = series[k]
        p, m = s["parameters"], s["metrics"]
        gibbs = p["contact_angle"] + p["psi"]
        t_open = first(rows, lambda r: r[1] >= gibbs)
        t_pass = first(rows, lambda r: r[2] > 0)
        before = PIN.largest_before_passage([r[1] for r in rows], [r[2] for r in rows])
        steal = s.get("steal_percent")
        side = " / ".join("-" if p.get(q) is None else f"{1e3 * p[q]:g}"
                          for q in ("side", "behind"))
        print(f"| {p['psi']:g} | {p['resolution']:g} | {p['accel']:g} | {1e3 * p['gap']:g} | "
              f"{side} | "
              f"{s['particles']:,} ({m['liquid_particles']:,.0f}) | {1e3 * s['sim_time']:g} | "
              f"{s['wall_time_s']:.0f} | {'-' if steal is None else f'{steal:.2f} %'} | "
              f"{gibbs:g} | {ms(t_open)} | {ms(t_pass)} | {deg(before)} | "
              f"{rows[-1][3]:+.2f} | {100 * rows[-1][2]:.1f} % |")
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.4))
    styles = {8.0: "-", 12.0: "--", 16.0: "-.", 20.0: ":"}      # by resolution
    for i, k in enumerate(sorted(series, key=order)):
        s, rows = series[k]
        t = 1e3 * np.array([r[0] for r in rows])
        ang = np.array([r[1] for r in rows])
        kw = dict(color=plt.cm.tab20(i % 20), ls=styles.get(float(k[1]), "-"), label=label(k))
        ax[0].plot(t, np.where(np.isfinite(ang), ang, np.nan), **kw)
        ax[1].plot(t, [r[3] for r in rows], **kw)
        ax[2].plot(t, [100 * r[2] for r in rows], **kw)
    for gibbs in sorted({s["parameters"]["contact_angle"] + s["parameters"]["psi"]
                         for s, _ in series.values()}):
        ax[0].axhline(gibbs, color="k", ls=":", lw=1)
        ax[0].text(0.99, gibbs + 2, f"Theta_inf + psi = {gibbs:g}", fontsize=7, ha="right",
                   transform=ax[0].get_yaxis_transform())
    settle = {s["parameters"]["settle"] for s, _ in series.values()}
    for a_ in ax:
        for ts in settle:
            a_.axvline(1e3 * ts, color="0.7", lw=1)
        a_.set_xlabel("t [ms] (grey: the body force switched on)")
        a_.legend(fontsize=7, loc="upper left")
    ax[0].set(ylabel="opening of the liquid wedge at the edge [deg]",
              title="(a) edge_angle (|y| < dx, 1-4 dx from the edge)")
    ax[1].set(ylabel="centre of mass beyond the edge / r0", title="(b) the drop's centre")
    ax[2].set(ylabel="liquid more than h down the second plane [%]",
              title="(c) liquid past the edge")
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, a.name)
    fig.savefig(path, dpi=110)
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
