"""Does a monitor quantity alternate from one step to the next? (docs/validation.md)

Reads runs made with ``--set monitor_every=0`` (a monitor row after every step) and prints
one markdown row per run for a column of ``monitor_steps.csv`` (default: the kinetic energy,
``kinetic_J`` or ``E_kin``), over the second half of the run and leaving out the steps shortened
to land on an output time or the end (dt under 0.9 of the full step):

* the column's mean, and its last value over its largest;
* ``deviation``: the RMS of the column less its running mean over ``--window`` steps, over
  the mean;
* ``lag 1``: the correlation of that deviation from one step to the next (-1: it alternates,
  +1: slow drift);
* ``alternating``: the amplitude of the deviation's (-1)^step part, over the mean;
* ``row changes``: the mean |change| of ``surface_rows`` (``flow_steps.csv``) from one step to
  the next over the second half, against the rows of the last step;
* wall time and steal from ``summary.json``.

    python benchmarks/step_alternation.py RUN_DIR... [--column kinetic_J] [--window 9]
"""
import argparse
import csv
import json
import os

import numpy as np


def _read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def step_statistics(times, dts, steps, values, window=9):
    """The statistics of the module docstring for one monitor column (arrays of equal length,
    one entry per step).  ``window`` is odd and shorter than the kept steps."""
    times, dts, values = (np.asarray(a, dtype=float) for a in (times, dts, values))
    steps = np.asarray(steps, dtype=int)
    late = times >= 0.5 * times[-1]
    kept = late & (dts >= 0.9 * dts[late].max())
    v, s = values[kept], steps[kept]
    if window % 2 == 0 or len(v) <= window:
        raise ValueError(f"window {window} must be odd and shorter than the {len(v)} kept steps")
    half = window // 2
    dev = v[half:-half] - np.convolve(v, np.ones(window) / window, mode="valid")
    mean = float(np.mean(v))
    power = float(np.mean(dev ** 2))
    return {"steps": int(kept.sum()), "mean": mean,
            "end_over_max": float(values[-1] / values.max()) if values.max() else 0.0,
            "deviation": np.sqrt(power) / mean if mean else 0.0,
            "lag1": float(np.mean(dev[:-1] * dev[1:]) / power) if power > 0 else 0.0,
            "alternating": abs(float(np.mean(dev * (-1.0) ** s[half:-half]))) / mean
            if mean else 0.0}


def row_changes(flow_rows):
    """(mean |change| of surface_rows per step over the second half, rows at the last step)."""
    rows = np.array([float(r["surface_rows"]) for r in flow_rows])
    return float(np.mean(np.abs(np.diff(rows[len(rows) // 2:])))), float(rows[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="results folders of runs with monitor_every=0")
    ap.add_argument("--column", default=None,
                    help="monitor column (default: kinetic_J or E_kin, whichever the case has)")
    ap.add_argument("--window", type=int, default=9, help="running-mean window in steps (odd)")
    args = ap.parse_args(argv)
    print("| run | steps | mean | end / largest | deviation | lag 1 | alternating | row changes "
          "| wall time | steal |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in args.runs:
        mon = _read(os.path.join(d, "monitor_steps.csv"))
        col = args.column or ("kinetic_J" if "kinetic_J" in mon[0] else "E_kin")
        x = step_statistics([r["time"] for r in mon], [r["dt"] for r in mon],
                            [r["step"] for r in mon], [r[col] for r in mon], args.window)
        flow = os.path.join(d, "flow_steps.csv")
        changes = "-"
        if os.path.exists(flow):
            fl = _read(flow)
            if fl and "surface_rows" in fl[0]:
                c, n = row_changes(fl)
                changes = f"{c:.1f} of {n:.0f}"
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        print(f"| {os.path.basename(os.path.normpath(d))} | {x['steps']} | {x['mean']:.3g} "
              f"| {x['end_over_max']:.3g} | {100 * x['deviation']:.1f} % | {x['lag1']:+.2f} "
              f"| {100 * x['alternating']:.1f} % | {changes} | {s['wall_time_s']:.0f} s "
              f"| {s.get('steal_percent', float('nan')):.2f} % |")


if __name__ == "__main__":
    main()
