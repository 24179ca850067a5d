"""Laplace pressure jump of a drop at rest (thesis Secs. 6.1.2.1 and 6.2.3.1).

Physics: flow with ``young_laplace`` (the Young-Laplace boundary pressure, Eqs. 6.1-6.16) or
``csf`` (the free-surface continuum surface force, 6.24-6.29, 6.51): choose with ``--set
method=young_laplace`` or ``--set method=csf``.
Scene: a sphere of radius r0 = 1 mm cut from the lattice of spacing dx = r0 / ``resolution``,
no gravity, no walls; sigma = 0.01 N/m, rho = 1000 kg/m^3.  The thesis's parameters per method:
YL: eta = 0.01 Pa s, h = 2.5 dx, viscosity 4.41, epsilon_n = 0.15/h at r0/dx <= 13.3 and 0.1/h
above; CSF: eta = 0.05 Pa s, h = 2 dx, epsilon_n = 0.3/h, viscosity 4.38 (``--set
viscosity=stress`` for the stress divergence, docs/flow.md).
Reference: Delta p = 2 sigma / r0 = 20 Pa (Eq. 6.2).
Reports: the mean pressure of the particles within r0/2 of the drop's centre of mass, averaged
over every step of the last fifth of the run (the thesis averages 0.8-1.0 s) and its relative
error; how flat the pressure is (the mean pressure of the shell 0.5-0.8 r0 against the core,
and the standard deviation over r < 0.8 r0, both relative to 20 Pa and averaged over the same
steps); the largest speed and how far the centre of mass moved.  The pressures are read after
every step, not at the monitor cadence: a CSF drop's free-surface rows can change type at every
step, and its core pressure then alternates between two levels (18.8 and 13.0 Pa at r0/dx =
20, docs/validation.md); samples at a cadence that a constant dt divides evenly all fall on one
of them.  ``p_core_alternation_rel`` is the difference between the means of the odd and the
even steps, over 20 Pa, and ``p_core_step_autocorrelation`` the correlation of the core
pressure of one step with the next (-1: it alternates; 0: no memory); ``p_core_blocks_std_rel``
is the spread of the means of five runs of consecutive averaged steps, over 20 Pa: how well
the mean is known.  Steps shortened to land on an output time or the end (dt under 0.9 of
the full step) are left out (``samples_after_short_steps``): a CSF drop's pressure then swings
by up to half the jump.  ``p_core_sample_std_rel`` is the spread of the averaged steps' core
pressure.  ``samples`` sets the cadence of the costlier monitor figures (the nearest-neighbour
spacing and the farthest particle), which are NaN on the steps between.
Thesis: YL 13.6 % (r0/dx = 10) -> 2.5 % (40); CSF 18.0 % (10) -> 1.0 % (40).

    python -m parsph cases/validation/laplace_drop.py --set method=csf --set resolution=15
"""
import math

import numpy as np

from parsph import Scene, Sphere, analysis, materials

PARAMETERS = dict(
    method="young_laplace",      # or "csf"
    resolution=10.0,             # r0 / dx
    r0=1e-3, sigma=0.01, rho=1000.0,
    eta=None,                    # None: 0.01 Pa s (YL) or 0.05 Pa s (CSF), as the thesis
    h_over_dx=None,              # None: 2.5 (YL) or 2.0 (CSF)
    normal_threshold=None,       # epsilon_n h; None: as the thesis per method and resolution
    end_time=0.1,                # the pressure of an incompressible drop at rest is set at once;
    cfl=0.25,                    # the thesis ran 1 s (its figures average 0.8-1.0 s)
    samples=100,                 # how often over the run the monitor also writes the
                                 # spacing and the farthest particle (the pressures: every step)
    shepard_scaling=None,        # the (1 + 1/S) of Eqs. 6.15/6.28 (True, the default) or 2
                                 # (Eqs. 6.2/6.27, False)
    viscosity=None,              # None: the thesis's, "4.41" (YL) or "4.38" (CSF); "stress"
)

STUDY = {"resolution": [10.0, 15.0]}


def settings(p):
    yl = p.method == "young_laplace"
    eta = p.eta if p.eta is not None else (0.01 if yl else 0.05)
    hdx = p.h_over_dx if p.h_over_dx is not None else (2.5 if yl else 2.0)
    if p.normal_threshold is not None:
        eps = p.normal_threshold
    elif yl:
        eps = 0.15 if p.resolution <= 13.3 + 1e-9 else 0.1
    else:
        eps = 0.3
    return eta, hdx, eps


def averaged_steps(rows, end_time):
    """(late, kept): the monitor rows of the last fifth of a run to ``end_time``, and those of
    them the report averages.  Left out: the steps shortened to land on an output time or the
    end (dt under 0.9 of the full step): a pressure that is not at rest carries the step's
    leftover divergence over dt, and a step a quarter as long gave a CSF drop 6.7-9.6 Pa
    instead of 16-19."""
    late = [row for row in rows if row["time"] >= 0.8 * end_time - 1e-15] or rows[-1:]
    full = max(row["dt"] for row in late)
    return late, [row for row in late if row["dt"] >= 0.9 * full] or late


def core_statistics(kept, dp):
    """The core pressure's mean over the ``kept`` monitor rows and how it moves, relative to
    the jump ``dp`` (module docstring): the step-to-step spread, the odd steps' mean against
    the even steps' (a step-to-step alternation of the free-surface rows keeps them apart),
    the lag-1 autocorrelation, and the spread of the means of five runs of consecutive rows
    (how well the mean is known)."""
    cores = np.array([row["p_core"] for row in kept])
    mean = float(np.mean(cores))
    parity = [[row["p_core"] for row in kept if row["step"] % 2 == k] for k in (0, 1)]
    alternation = abs(np.mean(parity[0]) - np.mean(parity[1])) if all(parity) else 0.0
    dev = cores - mean
    lag1 = float(np.mean(dev[:-1] * dev[1:]) / np.mean(dev ** 2)) \
        if len(dev) > 2 and np.any(dev) else 0.0
    blocks = float(np.std([np.mean(b) for b in np.array_split(cores, 5)])) \
        if len(cores) >= 5 else float(np.std(cores))
    return {"p_core_Pa": mean, "p_core_sample_std_rel": float(np.std(cores)) / dp,
            "p_core_alternation_rel": float(alternation) / dp,
            "p_core_step_autocorrelation": lag1, "p_core_blocks_std_rel": blocks / dp}


def build(p):
    if p.method not in ("young_laplace", "csf", "pairwise_tension"):
        from parsph.errors import InputError
        raise InputError("method", "'young_laplace', 'csf' or 'pairwise_tension'", repr(p.method))
    eta, hdx, eps = settings(p)
    dx = p.r0 / p.resolution
    liquid = materials.Constant("liquid", rho=p.rho, eta=eta, sigma=p.sigma)
    R = p.r0 + 2 * hdx * dx
    scene = Scene(f"laplace_drop_{p.method}", physics=["flow", p.method], dx=dx, h_over_dx=hdx,
                  cfl=p.cfl, end_time=p.end_time, output_every=p.end_time / 4,
                  viscosity=p.viscosity or ("4.41" if p.method == "young_laplace" else "4.38"),
                  normal_threshold=eps, domain=((-R, -R, -R), (R, R, R)),
                  shepard_scaling=p.shepard_scaling,
                  monitor_every=0.0)                # every step: see the docstring
    scene.add("drop", Sphere((0, 0, 0), p.r0), species="liquid", material=liquid)
    dp_exact = 2.0 * p.sigma / p.r0                                               # (6.2)

    def zones(run):
        x = run.x("liquid")
        n = run.count("liquid")
        c = np.array([run.sum(np.sum(x[:, k])) for k in range(3)]) / n
        r = np.linalg.norm(x - c, axis=1) / p.r0
        return run.field("p", "liquid"), r, c

    def mean(run, v, sel):
        return run.sum(np.sum(v[sel])) / max(run.sum(np.sum(sel)), 1)

    def spread(run, pr, r):
        inner = r < 0.8
        m = mean(run, pr, inner)
        return math.sqrt(max(mean(run, (pr - m) ** 2, inner), 0.0))

    every = p.end_time / p.samples

    def monitor(run):
        pr, r, c = zones(run)
        row = {"p_core": mean(run, pr, r < 0.5), "p_shell": mean(run, pr, (r >= 0.5) & (r < 0.8)),
               "p_std_inner": spread(run, pr, r)}
        # the spacing (a k-d tree, a few per cent of a step) on the steps that pass a multiple
        # of ``every``: decided from t and dt alone, so a restart keeps the cadence
        due = not run.dt > 0 or (math.floor(run.t / every * (1 + 1e-12))   # the start: due
                                 > math.floor((run.t - run.dt) / every * (1 + 1e-12)))
        row["spacing_mean_over_dx"] = analysis.spacing(run, dx)[0] if due else math.nan
        row["farthest_over_r0"] = analysis.farthest(run, c) / p.r0 if due else math.nan
        return row

    def report(run):
        pr, r, c = zones(run)
        late, kept = averaged_steps(run.monitor, p.end_time)
        stats = core_statistics(kept, dp_exact)
        p_core = stats["p_core_Pa"]
        p_shell = float(np.mean([row["p_shell"] for row in kept]))
        stds = [row["p_std_inner"] for row in kept if "p_std_inner" in row]
        # a series written before the monitor had it: the final state's
        std = float(np.mean(stds)) if stds else spread(run, pr, r)
        u = run.field("u", "liquid")
        speed = run.max(np.max(np.linalg.norm(u, axis=1)) if len(u) else 0.0)
        err = abs(p_core - dp_exact) / dp_exact
        gap = analysis.spacing(run, dx)
        return {"metrics": {**stats, "p_shell_Pa": p_shell,
                            "shell_minus_core_rel": (p_shell - p_core) / dp_exact,
                            "p_std_inner_rel": std / dp_exact, "max_speed": speed,
                            "centre_shift_over_dx": float(np.linalg.norm(c)) / dx,
                            "spacing_mean_over_dx": gap[0], "spacing_min_over_dx": gap[1],
                            "farthest_over_r0": analysis.farthest(run, c) / p.r0,
                            "samples_averaged": len(kept),
                            "samples_after_short_steps": len(late) - len(kept), "h_over_dx": hdx,
                            "normal_threshold": eps, "eta": eta},
                "reference": "Young-Laplace jump 2 sigma / r0 = %.4g Pa (Eq. 6.2)" % dp_exact,
                "errors": {"laplace_pressure": err}}

    scene.monitor = monitor
    scene.report = report
    return scene
