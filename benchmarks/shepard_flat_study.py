"""The flat-face Shepard factor (``shepard_scaling="flat"``) against resolution and wall time.

Reads results folders of the Chapter 6 cases (``laplace_drop.py``, ``drop_oscillation.py``,
``cube_relaxation.py``) and sorts them into variants by the ``--set`` settings each run was
started with (``summary.json``'s ``command``): the method, ``csf_force``, ``shepard_scaling``
and ``viscosity``.  Writes ``shepard_flat_study.png`` into ``--out`` (default docs/figures):

(a) the Laplace-jump error (``errors.laplace_pressure``) against the particle count, with the
    thesis's points (Figs. 6.2b, 6.10b; they used the thesis's factor 1 + 1/S);
(b) every run's error against its wall time: the Laplace jump, the oscillation's omega and
    lambda against the viscous drop's normal mode (CSF; ``errors.omega_normal_mode`` and
    ``errors.damping_normal_mode``) or its period against Rayleigh's (YL, ``errors.period``);
(c) the CSF drops' x semi-axis over r0 against t/T, with the normal mode's damped cosine
    (Eq. 6.60 with the normal mode's omega and lambda, which the case reports);
(d) the cube's farthest particle over r_eq against time (clipped at 2: a run that blows up
    leaves the panel);

and prints one markdown table of all runs (variant, resolution, particles, steps, wall time,
steal, errors).  Runs of the default factor may be given too: they are labelled by their
settings like the others.

    python benchmarks/shepard_flat_study.py /tmp/diag/*flat* --out docs/figures
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from surface_tension_plots import THESIS_LAPLACE, settings  # noqa: E402 (this folder)
from surface_tension_plots import runs as summaries  # noqa: E402

CASES = ("laplace_drop", "drop_oscillation", "cube_relaxation")


def variant(s):
    """Label of the run's model: method, force, factor, viscosity (the case's defaults where
    the run did not set them)."""
    st = settings(s)
    method = st.get("method") or ("csf" if s["case"].endswith("csf") else "young_laplace")
    parts = ["YL" if method == "young_laplace" else "CSF"]
    if method == "csf":
        parts.append(st.get("csf_force", "body"))
    parts.append({"flat": "flat", "False": "2"}.get(st.get("shepard_scaling", "True"), "1+1/S"))
    for k in ("viscosity", "shifting"):
        if k in st:
            parts.append(f"{k} {st[k]}")
    return ", ".join(parts)


def resolution(s):
    p = s.get("parameters", {})
    return p.get("resolution") or p.get("L_over_dx") or p.get("r0_over_dx")


def load(dirs):
    out = [s for s in summaries(dirs) if s["case"].startswith(CASES)]
    return sorted(out, key=lambda s: (s["case"], variant(s), resolution(s) or 0))


def run_errors(s):
    """(name, relative error) pairs plotted in panel (b).  The cases store magnitudes; the
    oscillation's are signed here from the fitted and the normal mode's omega and lambda."""
    e, m = s.get("errors", {}), s.get("metrics", {})
    if s["case"].startswith("laplace_drop"):
        return [("Laplace jump", e.get("laplace_pressure"))]
    if s["case"].startswith("drop_oscillation"):
        if "omega_normal_mode" in m:
            return [("drop omega vs normal mode", m["omega_fit"] / m["omega_normal_mode"] - 1),
                    ("drop lambda vs normal mode", m["lambda_fit"] / m["lambda_normal_mode"] - 1)]
        return [("drop period vs Rayleigh", e.get("period"))]
    return [("cube: farthest vs a lattice sphere", s.get("errors", {}).get("sphericity"))]


def table(rows):
    print("| case | variant | resolution | t_end [s] | particles | steps | wall [s] | steal "
          "| errors (the oscillation's signed, the others magnitudes) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in rows:
        errs = ", ".join(f"{k} {100 * v:.1f} %" for k, v in run_errors(s) if v is not None)
        if s["case"].startswith("cube_relaxation"):
            errs += f"; farthest {s['metrics'].get('farthest_over_req', np.nan):.3f} r_eq"
        steal = s.get("steal_percent")
        print(f"| {s['case']} | {variant(s)} | {resolution(s):g} | {s['sim_time']:.3g} "
              f"| {s['particles']:,} | {s['steps']} | {s['wall_time_s']:.0f} "
              f"| {'-' if steal is None else f'{steal:.1f} %'} | {errs} |")


def plot(rows, out):
    fig, ((a, b), (c, d)) = plt.subplots(2, 2, figsize=(12, 9))
    lap = [s for s in rows if s["case"].startswith("laplace_drop")]
    for v in sorted({variant(s) for s in lap}):
        sel = sorted([s for s in lap if variant(s) == v], key=lambda s: s["particles"])
        a.loglog([s["particles"] for s in sel],
                 [100 * abs(s["errors"]["laplace_pressure"]) for s in sel], "o-",
                 label=f"parsph {v} (r0/dx " + ", ".join(f"{resolution(s):g}" for s in sel) + ")")
    for method, marker in (("young_laplace", "^"), ("csf", "v")):
        tn, te = THESIS_LAPLACE[method]
        a.loglog(tn, [100 * x for x in te], marker + "--", mfc="none", color="grey",
                 label=f"thesis {'YL' if method == 'young_laplace' else 'CSF'} (1+1/S)")
    a.set_xlabel("particles")
    a.set_ylabel("|error| of the Laplace jump [%]")
    a.set_title("(a) Laplace jump, Sec. 6.1.2.1 / 6.2.3.1", fontsize=9)

    markers = {}
    for s in rows:
        for name, err in run_errors(s):
            if err is None:
                continue
            key = f"{name} ({variant(s)})"
            markers.setdefault(key, []).append((s["wall_time_s"], 100 * abs(err), resolution(s)))
    for key, pts in sorted(markers.items()):
        pts.sort()
        line, = b.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=key)
        for w, e, r in pts:
            b.annotate(f"{r:g}", (w, e), fontsize=7, color=line.get_color(),
                       xytext=(3, 3), textcoords="offset points")
    b.set_xlabel("wall time, one rank [s] (labels: resolution)")
    b.set_ylabel("|relative error| [%]")
    b.set_ylim(0.8, 1e3)   # a run that blew up is off the panel (the table has it)
    b.set_title("(b) what accuracy costs", fontsize=9)

    osc = [s for s in rows if s["case"].startswith("drop_oscillation_p2") and s["_monitor"]]
    ref_done = set()
    for s in osc:
        m, met = s["_monitor"], s["metrics"]
        om, lam = met["omega_normal_mode"], met["lambda_normal_mode"]
        T = 2 * np.pi / om
        t = np.array([r["time"] for r in m])
        y = np.array([r["axis_x"] for r in m]) / 1e-3
        (_, e_om), (_, e_lam) = run_errors(s)
        line, = c.plot(t / T, y, label=f"{variant(s)}, r0/dx {resolution(s):g}: omega "
                       f"{100 * e_om:+.1f} %, lambda {100 * e_lam:+.1f} %")
        if resolution(s) not in ref_done:
            ref_done.add(resolution(s))
            eq = (3 * s["particles"] * s["dx"] ** 3 / (4 * np.pi)) ** (1 / 3) / 1e-3
            c.plot(t / T, eq + (y[0] - eq) * np.exp(-lam * t) * np.cos(om * t), "--",
                   color=line.get_color(), lw=0.8)
    c.set_xlabel("t / T (T of the normal mode)")
    c.set_ylabel("x semi-axis / r0 (dashed: normal mode, Eq. 6.60)")
    c.set_title("(c) P2 drop oscillation", fontsize=9)

    for s in [s for s in rows if s["case"].startswith("cube_relaxation") and s["_monitor"]]:
        m = s["_monitor"]
        d.plot([r["time"] for r in m], [r["farthest_over_req"] for r in m],
               label=f"{variant(s)}, L/dx {resolution(s):g}")
    d.axhline(1.0, color="k", lw=0.6)
    d.set_ylim(0.8, 2.0)   # a run that blows up leaves the panel rather than flattening it
    d.set_xlabel("t [s]")
    d.set_ylabel("farthest particle / r_eq")
    d.set_title("(d) cube relaxation, Sec. 6.1.2.3", fontsize=9)
    for ax in (a, b, c, d):
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6)
    fig.tight_layout()
    path = os.path.join(out, "shepard_flat_study.png")
    fig.savefig(path, dpi=110)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("roots", nargs="+", help="results folders (searched for summary.json)")
    ap.add_argument("--out", default=os.path.join("docs", "figures"))
    args = ap.parse_args(argv)
    rows = load(args.roots)
    if not rows:
        raise SystemExit("no Laplace, oscillation or cube runs among " + " ".join(args.roots))
    os.makedirs(args.out, exist_ok=True)
    table(rows)
    print("\nwrote", plot(rows, args.out))


if __name__ == "__main__":
    main()
