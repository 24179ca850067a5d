"""Tables and plots of the surface-tension validation runs (docs/validation.md).

Reads the results folders of runs of the Chapter 6 cases (each with ``summary.json`` and
``monitor_steps.csv``; a ``python -m parsph study`` folder holds one per setting) and writes,
into ``--out`` (default docs/figures):

* ``laplace_error.png`` (``--laplace-name``): the Laplace-jump error against particles and
  wall time, and the core pressure against r0/dx, one line per method and variant (the runs'
  ``--set`` pairs other than resolution and run length), with the thesis's points, the bars
  how well the averaged core pressure is known (the spread of the means of five blocks of the
  averaged steps);
* ``drop_oscillation.png``: the drop's x semi-axis (from its second moment; the half extent
  for runs older than that monitor field) over r0 against t/T, with Eq. 6.60's damped cosine;
* ``plateau_rayleigh.png``: the smallest and largest filament radius against t/t_c;
* ``relaxation.png``: farthest particle over r_eq and kinetic energy against time (cube,
  coalescence);
* with ``--held-name FILE``: the CSF Laplace drops' core pressure against time, with and
  without ``free_surface_hysteresis``;

and prints one markdown table per case (resolution, particles, steps, wall time, steal,
errors, key metrics).

    python benchmarks/surface_tension_plots.py /tmp/study_laplace_csf /tmp/study_laplace_young_laplace ...
"""
import argparse
import csv
import functools
import glob
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

THESIS_LAPLACE = {  # particles -> relative error (Figs. 6.2b, 6.10b)
    "young_laplace": ([4224, 268096], [0.136, 0.025]),
    "csf": ([4224, 113104, 268096], [0.180, 0.008, 0.010]),
}


def runs(roots):
    out = []
    for root in roots:
        for path in sorted(glob.glob(os.path.join(root, "**", "summary.json"), recursive=True)):
            with open(path) as f:
                s = json.load(f)
            s["_dir"] = os.path.dirname(path)
            mon = os.path.join(s["_dir"], "monitor_steps.csv")
            s["_monitor"] = []
            if os.path.exists(mon):
                with open(mon, newline="") as f:
                    s["_monitor"] = [{k: float(v) if v not in ("", "nan") else np.nan
                                      for k, v in r.items()} for r in csv.DictReader(f)]
            out.append(s)
    return out


def settings(s):
    """The ``--set NAME=VALUE`` pairs of a run's command line (summary.json's ``command``), as
    the command line read them (:func:`parsph.case.parse_sets`)."""
    from parsph.case import parse_sets

    cmd = s.get("command", [])
    return parse_sets([value for flag, value in zip(cmd, cmd[1:]) if flag == "--set"])


def table(rows, keys):
    head = ["case", "parameters", "particles", "steps", "wall s", "steal %"] + keys
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in rows:
        params = ", ".join(f"{k}={v}" for k, v in sorted(s.get("parameters", {}).items())
                           if k in ("method", "resolution", "L_over_dx", "r0_over_dx", "psi",
                                    "drops", "contact_angle", "shifting", "viscosity",
                                    "shepard_scaling")
                           and v is not None)
        run_control = {k: v for k, v in sorted(settings(s).items())
                       if k in ("free_surface_hysteresis", "free_surface_shepard", "csf_delta",
                                "csf_force", "normal_threshold")}
        params = ", ".join([params] + [f"{k}={v}" for k, v in run_control.items()])
        vals = []
        for k in keys:
            v = s.get("errors", {}).get(k, s.get("metrics", {}).get(k))
            vals.append("-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v)))
        steal = s.get("steal_percent")
        lines.append("| " + " | ".join([s["case"], params, str(s["particles"]), str(s["steps"]),
                                        f"{s['wall_time_s']:.0f}",
                                        "-" if steal is None else f"{steal:.1f}"] + vals) + " |")
    return "\n".join(lines)


def _jump(s):
    return 2 * s["parameters"]["sigma"] / s["parameters"]["r0"]


def _core_metric(s, name):
    """The Laplace run's ``name`` metric; for runs made before the case reported it, the same
    from its monitor, as the case's report computes it (its ``averaged_steps`` and
    ``core_statistics``); 0 for a run without a monitor."""
    if name in s["metrics"]:
        return s["metrics"][name]
    if not s["_monitor"]:
        return 0.0
    case = _laplace_defaults()[0]
    kept = case.averaged_steps(s["_monitor"], s["sim_time"])[1]
    return case.core_statistics(kept, _jump(s))[name]


def core_spread(s):
    """How far the run's core pressure swings between the averaged steps (or, in older runs,
    samples), over 2 sigma / r0: ``p_core_sample_std_rel``."""
    return _core_metric(s, "p_core_sample_std_rel")


def mean_spread(s):
    """How well the run's averaged core pressure is known, over 2 sigma / r0: the spread of
    the means of five runs of consecutive averaged steps, ``p_core_blocks_std_rel``."""
    return _core_metric(s, "p_core_blocks_std_rel")


# --set names that pick a resolution or the length of a run, not a variant of the model
_NOT_A_VARIANT = {"method", "resolution", "end_time", "samples", "checkpoint_wall",
                  "checkpoint_every"}
LAPLACE_CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases",
                            "validation", "laplace_drop.py")


@functools.lru_cache(maxsize=None)
def _laplace_defaults():
    """The Laplace case module and the scene's defaults, read once for all runs."""
    import inspect

    from parsph import Scene
    from parsph.case import load_module

    return load_module(LAPLACE_CASE), {k: v.default for k, v in
                                       inspect.signature(Scene).parameters.items()}


def variant(s):
    """A Laplace-drop run's settings that differ from the case's defaults for its method and
    resolution (from its ``--set`` pairs), as a label: "" for the defaults.  A parameter set to
    the value the case would take anyway (``normal_threshold=0.3`` on CSF) and a scene setting
    set to the scene's default (``free_surface_hysteresis=0``) are not a variant."""
    from types import SimpleNamespace

    from parsph.case import _convert

    case, scene_defaults = _laplace_defaults()
    p = s["parameters"]
    base = dict(case.PARAMETERS, method=p["method"], resolution=p["resolution"])
    # eta, h_over_dx, normal_threshold: compare what the case makes of them (None: per method)
    names = ("eta", "h_over_dx", "normal_threshold")
    own = dict(zip(names, case.settings(SimpleNamespace(**p))))
    default = dict(zip(names, case.settings(SimpleNamespace(**base))))
    out = []
    for k, text in sorted(settings(s).items()):
        if k in _NOT_A_VARIANT:
            continue
        if k in base:
            if (own[k] == default[k]) if k in names else (p[k] == base[k]):
                continue
        elif k in scene_defaults and _convert(k, text, scene_defaults[k]) == scene_defaults[k]:
            continue
        out.append(f"{k}={text}")
    return ", ".join(out)


def plot_laplace(rows, out, name="laplace_error.png"):
    """(a), (b): the error of the Laplace jump against particles and wall time, one line per
    method and variant, with the thesis's points; (c): the core pressure itself against r0/dx,
    with 2 sigma / r0, where a variant that shifts the curve shows as a shift."""
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.2))
    markers = {"young_laplace": "o", "csf": "s"}
    lines = {}
    for s in rows:
        method = "csf" if s["case"].endswith("csf") else "young_laplace"
        lines.setdefault((method, variant(s)), []).append(s)
    for k, ((method, var), sel) in enumerate(sorted(lines.items())):
        sel = sorted(sel, key=lambda s: s["particles"])
        colour, marker = f"C{k}", markers[method]
        n = [s["particles"] for s in sel]
        e = [100 * s["errors"]["laplace_pressure"] for s in sel]
        w = [s["wall_time_s"] for s in sel]
        # bars: how well the mean is known (the spread of five block means), not the swing
        bar = [100 * mean_spread(s) for s in sel]
        label = f"parsph {method}" + (f" ({var})" if var else "")
        for ax, xs in ((a, n), (b, w)):
            ax.errorbar(xs, e, yerr=bar, fmt=marker + "-", color=colour, capsize=3, label=label)
        dp = _jump(sel[0])
        c.errorbar([s["parameters"]["resolution"] for s in sel],
                   [s["metrics"]["p_core_Pa"] for s in sel],
                   yerr=[mean_spread(s) * dp for s in sel], fmt=marker + "-", color=colour,
                   capsize=3, label=label)
    thesis = []
    for method in sorted({m for m, _ in lines}):
        tn, te = THESIS_LAPLACE[method]
        thesis += a.loglog(tn, [100 * v for v in te], markers[method] + "--", color="k",
                           mfc="none", label=f"thesis {method}")
    if lines:
        first = next(iter(lines.values()))[0]["parameters"]
        c.axhline(2 * first["sigma"] / first["r0"], color="k", ls=":", lw=1.0,
                  label="2 sigma / r0 (Eq. 6.2)")
    a.set_xlabel("particles")
    a.set_ylabel("Laplace jump error [%] (bars: 5-block spread)")
    b.set_xlabel("wall time, one rank [s]")
    c.set_xlabel("r0 / dx")
    c.set_ylabel("core pressure [Pa] (bars: 5-block spread)")
    for ax in (a, b):
        ax.set_xscale("log")
        ax.set_yscale("log")
    for ax in (a, b, c):
        ax.grid(True, which="both", alpha=0.3)
    a.legend(handles=thesis, fontsize=7)        # the runs' lines: in (c), where they do not
    c.legend(fontsize=7)                        # cover the points
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)


def held_margin(s):
    """The run's ``free_surface_hysteresis`` from its command line (0 where it was not set; a
    scene setting, not a case parameter)."""
    return float(settings(s).get("free_surface_hysteresis", 0.0))


def plot_held(rows, out, name):
    """The CSF drops' core pressure samples against time, one panel per resolution, with and
    without the free-surface rows' margin (docs/surface_tension.md, "The free-surface rows
    chatter"); dashed: the mean over the averaged samples (the last fifth, without those after
    a shortened step), dotted: 2 sigma / r0.  Runs of other variants are left out."""
    sel = [s for s in rows if s["case"].endswith("csf") and s["_monitor"]
           and variant(s) in ("", f"free_surface_hysteresis={held_margin(s):g}")]
    res = sorted({s["parameters"]["resolution"] for s in sel})
    if not res:
        return
    fig, axes = plt.subplots(1, len(res), figsize=(4.5 * len(res), 3.8), squeeze=False)
    for ax, r in zip(axes[0], res):
        for k, s in enumerate(sorted((s for s in sel if s["parameters"]["resolution"] == r),
                                     key=held_margin)):
            d = held_margin(s)
            m = [row for row in s["_monitor"] if row["time"] > 0]
            t = 1e3 * np.array([row["time"] for row in m])
            ax.plot(t, [row["p_core"] for row in m], "-", color=f"C{k}", lw=0.8,
                    label=f"delta = {d:g}: {s['metrics']['p_core_Pa']:.2f} Pa, "
                          f"spread {100 * core_spread(s):.1f} %")
            ax.axhline(s["metrics"]["p_core_Pa"], color=f"C{k}", ls="--", lw=0.8)
        dp = _jump(sel[0])
        ax.axhline(dp, color="k", ls=":", lw=1.0)
        ax.set_title(f"CSF Laplace drop, r0/dx = {r:g}")
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("core pressure [Pa]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)


def plot_series(rows, out, name, x_of, ys, ylabels, xlabel):
    fig, axes = plt.subplots(1, len(ys), figsize=(5 * len(ys), 4))
    axes = np.atleast_1d(axes)
    for s in rows:
        m = s["_monitor"]
        if not m:
            continue
        label = ", ".join(f"{k}={v}" for k, v in sorted(s.get("parameters", {}).items())
                          if k in ("method", "resolution", "psi", "drops", "shifting"))
        t = np.array([x_of(s, r) for r in m])
        for ax, y in zip(axes, ys):
            ax.plot(t, [r[y] for r in m], label=label)
    for ax, yl in zip(axes, ylabels):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)


def plot_oscillation(rows, out):
    """x semi-axis / r0 against t / T (T = 2 pi / omega of Eq. 6.60) for each run, and the
    reference c + A exp(-lambda t) cos(omega t): c the radius of the sphere of the first run's
    particle volume, A that run's initial deviation from it."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ref = None
    for s in rows:
        m, met = s["_monitor"], s["metrics"]
        if not m:
            continue
        key = "axis_x" if "axis_x" in m[0] else "half_x"
        r0 = 1e-3 * (1.26 if s["case"].endswith("ellipsoid") else 1.0)
        T = 2 * np.pi / met["omega_ref"]
        t = np.array([r["time"] for r in m])
        y = np.array([r[key] for r in m]) / r0
        par = s.get("parameters", {})
        visc = par.get("viscosity") or {"csf": "stress", "young_laplace": "4.41"}.get(
            par.get("method"), "4.38")                       # the case's defaults
        label = (f"{par.get('method')}, r0/dx = {par.get('resolution')}, "
                 f"viscosity {visc}: "
                 f"omega {100 * s['errors']['omega']:.1f} %"
                 + (f", lambda {100 * s['errors']['damping']:.0f} %" if "damping" in s["errors"] else ""))
        ax.plot(t / T, y, label=label)
        if ref is None and "lambda_ref" in met:
            # the equilibrium: the sphere of the particles' volume (its moment axis is its radius)
            c = (3 * s["particles"] * s["dx"] ** 3 / (4 * np.pi)) ** (1 / 3) / r0
            ref = (t, c, y[0] - c, met["omega_ref"], met["lambda_ref"], T)
    if ref is not None:
        t, c, A, om, lam, T = ref
        ax.plot(t / T, c + A * np.exp(-lam * t) * np.cos(om * t), "k--", label="Eq. 6.60")
    ax.set_xlabel("t / T")
    ax.set_ylabel("x semi-axis / r0")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "drop_oscillation.png"), dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("roots", nargs="+")
    ap.add_argument("--out", default=os.path.join("docs", "figures"))
    ap.add_argument("--laplace-name", default="laplace_error.png",
                    help="file name of the Laplace-jump plot (laplace_error_csf.png for the CSF "
                         "runs alone)")
    ap.add_argument("--held-name", default=None,
                    help="also draw the CSF Laplace drops' core pressure against time with and "
                         "without free_surface_hysteresis into this file "
                         "(laplace_held_rows.png)")
    args = ap.parse_args(argv)
    rows = runs(args.roots)
    os.makedirs(args.out, exist_ok=True)
    groups = {}
    for s in rows:
        key = s["case"].split("_psi")[0]
        key = "laplace_drop" if key.startswith("laplace_drop") else key
        key = "drop_oscillation" if key.startswith("drop_oscillation") else key
        groups.setdefault(key, []).append(s)
    keys = {"laplace_drop": ["laplace_pressure", "p_core_Pa", "p_core_sample_std_rel",
                             "p_core_alternation_rel", "p_core_step_autocorrelation",
                             "p_core_blocks_std_rel", "shell_minus_core_rel",
                             "p_std_inner_rel", "samples_averaged"],
            "drop_oscillation": ["omega", "damping", "period", "omega_fit", "lambda_fit",
                                 "lambda_fit_aspect", "lambda_fit_extent"],
            "plateau_rayleigh": ["tear_off_t_over_tc", "tear_off_vs_thesis", "r_max_end_over_r0"],
            "cube_relaxation": ["sphericity", "farthest_over_req", "kinetic_end_over_max",
                                "mirror_asymmetry_over_dx"],
            "coalescence": ["sphericity", "farthest_over_req", "aspect_ratio", "kinetic_end_over_max",
                            "mirror_asymmetry_over_dx"],
            "pinning": ["outcome", "passed", "liquid_beyond_edge_share",
                        "front_beyond_edge_over_r0", "centre_beyond_edge_over_r0", "ejected",
                        "kinetic_J", "kinetic_max_J"]}
    for name, sel in groups.items():
        print(f"\n### {name}\n")
        print(table(sel, keys.get(name, list(sel[0].get("errors", {})))))
    if "laplace_drop" in groups:
        plot_laplace(groups["laplace_drop"], args.out, args.laplace_name)
        if args.held_name:
            plot_held(groups["laplace_drop"], args.out, args.held_name)
    if "drop_oscillation" in groups:
        plot_oscillation(groups["drop_oscillation"], args.out)
    if "plateau_rayleigh" in groups:
        plot_series(groups["plateau_rayleigh"], args.out, "plateau_rayleigh.png",
                    lambda s, r: r["time"] / s["metrics"]["t_c_s"], ["r_min_over_r0", "r_max_over_r0"],
                    ["smallest radius / r0", "largest radius / r0"], "t / t_c")
    rel = groups.get("cube_relaxation", []) + groups.get("coalescence", [])
    if rel:
        plot_series(rel, args.out, "relaxation.png", lambda s, r: r["time"],
                    ["farthest_over_req", "kinetic_J"], ["farthest particle / r_eq", "kinetic energy [J]"],
                    "t [s]")
    if "pinning" in groups:
        plot_series(groups["pinning"], args.out, "pinning.png", lambda s, r: r["time"],
                    ["front_beyond_edge_over_r0", "centre_beyond_edge_over_r0", "kinetic_J"],
                    ["front beyond the edge / r0", "centre of mass beyond the edge / r0",
                     "kinetic energy [J]"], "t [s] (body force from 0.05 s)")


if __name__ == "__main__":
    main()
