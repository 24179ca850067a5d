"""Accuracy against cost: run a case at each setting of its ``STUDY`` and tabulate.

``STUDY = {"dx": [1/16, 1/24, 1/32]}`` in a case file makes ``python -m parsph study CASE.py``
run the case once per value (in ``results/<case>/study/<name>=<value>/``) and write into
``results/<case>/study/``: ``study.csv`` and ``study.md`` (each run's errors, wall time, steps,
particles) with the observed convergence order of every error (least-squares slope of
log error against log dx), and ``study.png`` (error against wall time).
"""
import copy
import csv
import json
import os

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
            print(f"parsph: error: STUDY: expected a dict NAME -> list of values in {args.case}")
        return 2
    base = args.out or os.path.join("results", prep.scene.name)
    root = os.path.join(base, "study")
    (name, values), = list(study.items())[:1]
    rows = []
    for v in values:
        a = copy.copy(args)
        a.set = list(args.set) + [f"{name}={v!r}"]
        a.restart = None
        p, err = _prepare(a, comm)
        if err:
            if rank == 0:
                print(f"parsph: error: {err}")
            return 2
        out = os.path.join(root, f"{name}={v:.6g}" if isinstance(v, float) else f"{name}={v}")
        rc = run_prepared(p, a, comm, [args.case, "--set", f"{name}={v!r}"], out_dir=out)
        if rc != 0:
            return rc
        if rank == 0:
            with open(os.path.join(out, "summary.json")) as f:
                rows.append(json.load(f))
    if rank == 0:
        write_study(root, name, values, rows)
    return 0


def write_study(root, name, values, rows):
    os.makedirs(root, exist_ok=True)
    errs = sorted({k for r in rows for k in r.get("errors", {})})
    dxs = [r["dx"] for r in rows]
    orders = {e: observed_order(dxs, [r["errors"].get(e, np.nan) for r in rows]) for e in errs}
    header = [name, "dx", "particles", "steps", "wall_time_s"] + errs
    with open(os.path.join(root, "study.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for v, r in zip(values, rows):
            w.writerow([v, r["dx"], r["particles"], r["steps"], f"{r['wall_time_s']:.4f}"] +
                       [f"{r['errors'].get(e, float('nan')):.6e}" for e in errs])
    lines = [f"# {rows[0]['case']}: accuracy against cost ({rows[0]['ranks']} rank(s))", ""]
    if rows[0].get("reference"):
        lines += [f"Reference: {rows[0]['reference']}", ""]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    for v, r in zip(values, rows):
        cells = [f"{v:.6g}" if isinstance(v, float) else str(v), f"{r['dx']:.5g}", str(r["particles"]),
                 str(r["steps"]), f"{r['wall_time_s']:.2f}"]
        cells += [f"{r['errors'].get(e, float('nan')):.3e}" for e in errs]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for e, o in orders.items():
        lines.append(f"Observed order of {e}: {o:.2f} (slope of log error over log dx)")
    with open(os.path.join(root, "study.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(root, "study.json"), "w") as f:
        json.dump({"parameter": name, "values": list(values), "runs": rows, "orders": orders}, f,
                  indent=2, default=str)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        walls = [r["wall_time_s"] for r in rows]
        for e in errs:
            ev = [r["errors"].get(e, np.nan) for r in rows]
            ax[0].loglog(walls, ev, "o-", label=e)
            ax[1].loglog(dxs, ev, "o-", label=f"{e} (order {orders[e]:.2f})")
        ax[0].set_xlabel("wall time [s]")
        ax[0].set_ylabel("relative error")
        ax[0].set_title("error against cost")
        ax[1].set_xlabel("dx")
        ax[1].set_title("error against resolution")
        for a in ax:
            a.grid(True, which="both", alpha=0.3)
            a.legend()
        fig.suptitle(f"{rows[0]['case']} ({rows[0]['ranks']} rank(s))")
        fig.tight_layout()
        fig.savefig(os.path.join(root, "study.png"), dpi=110)
        plt.close(fig)
    except ImportError:
        pass
    return orders
