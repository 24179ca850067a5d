"""Accuracy against cost: run a case at each setting of its ``STUDY`` and tabulate.

``STUDY = {"dx": [1/16, 1/24, 1/32], "h_over_dx": [1.2, 1.5]}`` in a case file makes
``python -m parsph study CASE.py`` run one series per entry, the case once per value with the
other parameters at their defaults (in ``results/<case>/study/<name>=<value>/``), and write into
``results/<case>/study/``: ``study_<name>.csv`` per series, ``study.md`` (every run's errors,
wall time, steps, particles, and for the ``dx`` series the observed convergence order of every
error: the least-squares slope of log error against log dx), ``study.json`` (all of it) and
``study.png`` (error against wall time, and error against the series parameter).
"""
import copy
import csv
import json
import os
import sys

import numpy as np


def observed_order(dx, err):
    """Least-squares slope of log(err) over log(dx) (nan with fewer than two valid points)."""
    dx, err = np.asarray(dx, float), np.asarray(err, float)
    ok = (dx > 0) & (err > 0) & np.isfinite(err)
    if ok.sum() < 2 or np.ptp(np.log(dx[ok])) == 0:
        return float("nan")
    return float(np.polyfit(np.log(dx[ok]), np.log(err[ok]), 1)[0])


def run_study(prep, args, comm):
    from .__main__ import _prepare, run_prepared

    mod = prep.module
    study = getattr(mod, "STUDY", None)
    rank = comm.Get_rank()
    if not study:
        if rank == 0:
            print(f"parsph: error: STUDY: expected a dict NAME -> list of values in {args.case}",
                  file=sys.stderr)
        return 2
    base = args.out or os.path.join("results", prep.scene.name)
    root = os.path.join(base, "study")
    series = {}
    for name, values in study.items():
        rows = []
        for v in values:
            a = copy.copy(args)
            a.set = list(args.set) + [f"{name}={v!r}"]
            a.restart = None
            p, err = _prepare(a, comm)
            if err:
                if rank == 0:
                    print(f"parsph: error: {err}", file=sys.stderr)
                return 2
            tag = f"{name}={v:.6g}" if isinstance(v, float) else f"{name}={v}"
            out = os.path.join(root, tag)
            rc = run_prepared(p, a, comm, [args.case, "--set", f"{name}={v!r}"], out_dir=out)
            if rc != 0:
                return rc
            if rank == 0:
                with open(os.path.join(out, "summary.json")) as f:
                    rows.append(json.load(f))
        series[name] = (list(values), rows)
    if rank == 0:
        write_study(root, series)
    return 0


def _fmt(v):
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def write_study(root, series):
    """Tables, JSON and plot of ``series`` (name -> (values, summaries)); returns the orders."""
    os.makedirs(root, exist_ok=True)
    first = next(iter(series.values()))[1][0]
    lines = [f"# {first['case']}: accuracy against cost ({first['ranks']} rank(s))", ""]
    if first.get("reference"):
        lines += [f"Reference: {first['reference']}", ""]
    report = {}
    for name, (values, rows) in series.items():
        errs = sorted({k for r in rows for k in r.get("errors", {})})
        dxs = [r["dx"] for r in rows]
        orders = {e: observed_order(dxs, [r["errors"].get(e, np.nan) for r in rows]) for e in errs} \
            if name == "dx" else {}
        header = [name, "particles", "steps", "wall_time_s"] + errs
        with open(os.path.join(root, f"study_{name}.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for v, r in zip(values, rows):
                w.writerow([v, r["particles"], r["steps"], f"{r['wall_time_s']:.4f}"] +
                           [f"{r['errors'].get(e, float('nan')):.6e}" for e in errs])
        lines += [f"## Series over {name}", "", "| " + " | ".join(header) + " |",
                  "|" + "---|" * len(header)]
        for v, r in zip(values, rows):
            cells = [_fmt(v), str(r["particles"]), str(r["steps"]), f"{r['wall_time_s']:.2f}"]
            cells += [f"{r['errors'].get(e, float('nan')):.3e}" for e in errs]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        for e, o in orders.items():
            lines.append(f"Observed order of {e}: {o:.2f} (slope of log error over log dx)")
        lines.append("")
        report[name] = {"values": list(values), "runs": rows, "orders": orders}
    with open(os.path.join(root, "study.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(root, "study.json"), "w") as f:
        json.dump({"series": report}, f, indent=2, default=str)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return report
    fig, ax = plt.subplots(1, 1 + len(series), figsize=(5 * (1 + len(series)), 4))
    for k, (name, (values, rows)) in enumerate(series.items()):
        errs = sorted({e for r in rows for e in r.get("errors", {})})
        walls = [r["wall_time_s"] for r in rows]
        for e in errs:
            ev = [r["errors"].get(e, np.nan) for r in rows]
            ax[0].loglog(walls, ev, "o-", label=f"{e}, {name} series")
            o = report[name]["orders"].get(e)
            plot = ax[k + 1].loglog if name == "dx" else ax[k + 1].semilogy
            plot(values, ev, "o-", label=e + (f" (order {o:.2f})" if o is not None else ""))
        ax[k + 1].set_xlabel(name)
        ax[k + 1].set_title(f"error against {name}")
    ax[0].set_xlabel("wall time [s]")
    ax[0].set_ylabel("relative error")
    ax[0].set_title("error against cost")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{first['case']} ({first['ranks']} rank(s))")
    fig.tight_layout()
    fig.savefig(os.path.join(root, "study.png"), dpi=110)
    plt.close(fig)
    return report
