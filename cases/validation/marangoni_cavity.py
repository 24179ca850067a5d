"""Marangoni flow in a heated cavity (thesis Sec. 6.2.3.6).

Physics: flow (ISPH, Eq. 6.70: no normal surface tension, no wetting), heat (Eq. 6.71, implicit
Euler 6.72 with Dirichlet walls 6.73) and marangoni (the tangential force of Eq. 6.56 on the
single interfacial layer, docs/marangoni.md).
Scene: a two-dimensional cavity of length L = 800 um and depth H = L/8, liquid in
x in [0, L], z in [0, H], closed by walls at x = 0, x = L and z = 0, 4 layers thick (r_max =
4 dx, h = 2 dx); the side walls stand ``wall_above`` (10 um, at least 2 dx) above the liquid:
2 dx up to L/dx = 160; at 320 a wall 2 dx (5 um) high was overrun where the liquid piles up at
the cold wall (to 2.1 dx above H by 3.2 ms, particles falling down its outside; 2026-12-25).
Periodic along y with ``ny`` = 14
layers (the thesis's depth; the flow does not vary along y).  eta = 3.3e-3 Pa s, rho = 4318
kg/m^3, sigma_T = -5e-5 N/(m K), k = 100 W/(m K), c_p = 100 J/(kg K).  The cold wall (x < 0)
is at T_c = 300 K, the hot wall (x > L) at T_c + Delta T, Delta T = 400 K.  The bottom wall
carries the conduction profile between them, and the liquid starts from rest in that profile
(the steady temperature of the liquid at rest), so only the flow has to develop.
``wall_T`` = "constant" (default, the thesis: each side wall at one temperature; the Dirichlet
values then sit on the wall particles' lattice, whose first layers are dx/2 outside the liquid,
so the temperature gradient in the liquid is Delta T/(L + dx)) or "face" (every wall particle at
T_c + Delta T x/L: the wall faces x = 0 and x = L are at T_c and T_c + Delta T, the gradient is
Delta T/L exactly, the temperatures of Eq. 6.74).  Gravity g_z from the Froude number
Fr = u_max / sqrt(g L) = 6.76e-2 (6.77): g = (u_max/Fr)^2 / L = 9813 m/s^2, downwards.
Reference: Eq. 6.74 (Sen & Davis 1982 [109]),
u_x(z) = sigma_T Delta T z / (4 eta H L) (3 z - 2 H [1 + 3 x sigma_T Delta T / (2 rho g H^2 L)]).
Checked numerically: the prefactor gives |u_x(H)| = sigma_T Delta T H/(4 eta L) = 0.18939 m/s,
the thesis's u_max(L/2, H) = 0.1894 m/s, only where the bracket is 1.  With x measured from the
cold wall the bracket is 1 + 3 x tau/(2 rho g H^2) (tau = sigma_T Delta T / L = -25 Pa): 0.965 at
x = L/2 with g > 0 (u_max = 0.176) and 1.035 with g_z < 0 (0.203), so the printed x is the
distance from the cavity's centre: H [1 + ...] is the local depth h(x) of the lubrication
solution, whose surface tilts by dh/dx = 3 tau/(2 rho g H) (-8.9e-3 here: the liquid piles up at
the cold wall by 3.5e-3 L, under one dx at every resolution of the study) about the mid-point that
conserves the volume, and g there is the magnitude |g_z|.  The reference used here is
u_x(z) = tau z/(4 eta H)(3 z - 2 h), h = H (1 + 3 (x - L/2) tau/(2 rho |g| H^2)), exact at
x = L/2 (h = H).  Also Eq. 6.75: with these k, c_p, Pe = L u_max rho c_p / k = 0.654, not 6.54e-3
(the text lost a factor 100); the temperature is then not quite the conduction profile once the
liquid moves (reported as the surface gradient against Delta T/L).
Reports: the y-averaged u_x of the liquid columns at x = L/2 (|x - L/2| < dx) in layers of dx
against Eq. 6.74 at the particles' own height; the error is the mean over the layers (weighted
by their particle counts) of |u_SPH - u_exact| / |u_exact(H)| (the thesis's "mean relative
error" over the depth: relative to u_max, since u_exact passes zero at z = 2H/3); u_x at the
surface (the Marangoni layer of the column) against -0.1894 m/s; the mean dT/dx of the surface
layer against Delta T/L; the final rate of change of the surface speed (steady state).
Thesis (Fig. 6.23): 1.5 % at L/dx = 80 down to 0.15 % at L/dx = 640.
Also reported: the Marangoni force per area over the centre half against tau = sigma_T Delta
T/L (``force_per_area_over_tau``; 0.85-0.93 with delta_s = 1/dx, the one-layer set losing
particles on the sheared surface, 0.92-0.96 with the default normalised delta_s).
Free-surface rows (4.49, 4.36) for S_a <= ``free_surface_shepard`` = 0.99, not the thesis's 0.95:
at h = 2 dx the second layer of a flat surface has S = 0.933, and with 0.95 its particles
gather under the threshold, the column swells by 2.6 % and the error grows with resolution.
Also reported: ``column_height_change``, twice the liquid's mean height over H, less 1.
Measured (2-core VM, two to three runs at a time, one rank each, ny = 8, to 0.015 s,
docs/marangoni.md): L/dx = 24 / 40 / 80 / 120 give 8.8 / 3.7 / 1.7 / 1.5 % in 57 / 188 / 880 /
3,625 s (thesis 1.5 % at 80); with 0.95 they give 5.3 / 6.6 / 7.4 % at 24 / 40 / 80.
With 0.95 the free-surface rows also change type at every step; held by ``--set
free_surface_hysteresis=0.02`` (docs/flow.md) 0.95 gives 3.5 / 2.9 % at 40 / 80.

    python -m parsph cases/validation/marangoni_cavity.py --set L_over_dx=40 --out /tmp/marangoni_40
    python -m parsph study cases/validation/marangoni_cavity.py
"""

import numpy as np

from parsph import Box, Scene, materials

PARAMETERS = dict(
    L_over_dx=40.0,          # thesis: 80, 160, 320, 640
    L=800e-6,                # cavity length [m]; H = L/8
    ny=14,                   # lattice layers along the periodic y axis (thesis: 14)
    eta=3.3e-3, rho=4318.0, sigma_T=-5e-5, k=100.0, cp=100.0,
    dT=400.0, T_cold=300.0,  # Delta T [K] and the cold wall's temperature
    u_max=0.1894, Fr=6.76e-2,  # Eq. 6.77 fixes g = (u_max/Fr)^2 / L
    h_over_dx=2.0,
    wall_above=10e-6,        # side walls' height above the liquid [m], at least 2 dx (docstring)
    # S_a at or below which a liquid particle takes the free-surface rows 4.49 and 4.36 (the
    # thesis's 0.95 in Eq. 6.70).  At h = 2 dx a flat lattice's layers have S = 0.688, 0.933,
    # 0.997, 1.0005 from the top: with 0.95 the second layer's particles gather just under the
    # threshold, the column swells by 2.6 % and the surface sloshes, and the error grows with
    # resolution (7.4 % at L/dx = 80); 0.99, well clear of the second layer, gives 1.7 % at 80
    # (docs/marangoni.md, "The free-surface threshold")
    free_surface_shepard=0.99,
    wall_T="constant",       # or "face" (module docstring)
    marangoni_layer="cone",  # Omega^v: "cone" (docs/marangoni.md) or "shepard" (S <= 0.95)
    marangoni_delta="normalised",  # delta_s: 1/dx over the layer's areal density, or "1/dx"
    heat_scheme="implicit",  # Eq. 6.72; "explicit" needs dt < rho c_p dx^2/k, 40x the steps
    end_time=0.03,           # the slowest viscous mode decays as exp(-t pi^2 nu/(4 H^2)): 5e-3 s
    cfl=0.25,
    samples=30,              # monitor samples over the run
    average=1.0 / 3.0,       # the report averages the samples of this last share of the run
)

# L/dx must be a multiple of 8 (H = L/8); the thesis's 80 takes about an hour here
STUDY = {"L_over_dx": [24.0, 40.0]}


def exact(z, x, p, g):
    """u_x of Eq. 6.74 with x measured from the cavity's centre and g = |g_z| (docstring)."""
    L, H = p.L, p.L / 8.0
    tau = p.sigma_T * p.dT / L
    h = H * (1.0 + 3.0 * (x - 0.5 * L) * tau / (2.0 * p.rho * g * H * H))
    return tau * z / (4.0 * p.eta * H) * (3.0 * z - 2.0 * h)


def build(p):
    from parsph.errors import InputError

    if p.wall_T not in ("constant", "face"):
        raise InputError("wall_T", "'constant' or 'face'", repr(p.wall_T))
    L = p.L
    H = L / 8.0
    dx = L / p.L_over_dx
    if abs(round(H / dx) - H / dx) > 1e-9:
        raise InputError("L_over_dx", "a multiple of 8 (H = L/8 a whole number of dx)",
                         p.L_over_dx)
    ny = int(p.ny)
    w = 4 * dx                                  # r_max = 2 h = 4 dx
    W = ny * dx
    top = H + max(2 * dx, p.wall_above)         # the side walls' top (module docstring)
    g = (p.u_max / p.Fr) ** 2 / L               # (6.77)
    Tc, Th = p.T_cold, p.T_cold + p.dT
    mat = materials.Constant("melt", rho=p.rho, eta=p.eta, k=p.k, cp=p.cp, sigma_T=p.sigma_T)

    if p.wall_T == "face":
        def T_of(x):
            return Tc + p.dT * x[:, 0] / L
    else:
        def T_of(x):       # Dirichlet on the first wall layers at x = -dx/2 and L + dx/2
            return np.clip(Tc + p.dT * (x[:, 0] + 0.5 * dx) / (L + dx), Tc, Th)

    scene = Scene("marangoni_cavity", physics=["flow", "heat", "marangoni"], dx=dx,
                  h_over_dx=p.h_over_dx, cfl=p.cfl, end_time=p.end_time,
                  output_every=p.end_time / 3, gravity=(0.0, 0.0, -g), periodic=(1,),
                  heat_scheme=p.heat_scheme, monitor_every=p.end_time / p.samples,
                  free_surface_shepard=p.free_surface_shepard,
                  domain=((-w, 0.0, -w), (L + w, W, top + 2 * dx)))
    scene.marangoni_layer = p.marangoni_layer
    scene.marangoni_delta = p.marangoni_delta
    liquid = Box((0, 0, 0), (L, W, H))
    scene.add("liquid", liquid, species="liquid", material=mat, T=T_of)
    scene.add("walls", Box((-w, 0, -w), (L + w, W, top)) - Box((0, 0, 0), (L, W, top + dx)),
              species="wall", material=mat, T=T_of)
    u_surface_exact = exact(H, 0.5 * L, p, g)

    def column(run):
        x = run.x("liquid")
        sel = np.abs(x[:, 0] - 0.5 * L) < dx
        return x, sel

    def surface_speed(run, x, sel):
        """Mean u_x of the column's Marangoni layer, and Eq. 6.74 at the same particles."""
        u = run.field("u", "liquid")
        lay = run.field("marangoni_layer", "liquid") == 1
        s = sel & lay
        cnt = max(run.sum(np.sum(s)), 1)
        ue = exact(x[s, 2], x[s, 0], p, g)
        return run.sum(np.sum(u[s, 0])) / cnt, run.sum(np.sum(ue)) / cnt

    nz = int(round(H / dx)) + 2                 # layers of dx (the surface may rise a little)

    def profile(run):
        """Per layer b of the column: (count, mean z, mean u_x, mean Eq. 6.74 at the particles)."""
        x, sel = column(run)
        u = run.field("u", "liquid")[:, 0]
        z = x[:, 2]
        ue = exact(z, x[:, 0], p, g)
        k = np.clip(np.floor(z / dx).astype(int), 0, nz - 1)
        out = np.zeros((nz, 4))
        for b in range(nz):
            s = sel & (k == b)
            cnt = run.sum(np.sum(s))
            if cnt:
                out[b] = (cnt, run.sum(np.sum(z[s])) / cnt, run.sum(np.sum(u[s])) / cnt,
                          run.sum(np.sum(ue[s])) / cnt)
        return out

    def monitor(run):
        x, sel = column(run)
        row = {"u_surface": surface_speed(run, x, sel)[0]}
        for b, (cnt, zb, ub, ueb) in enumerate(profile(run)):
            row.update({f"n{b}": cnt, f"z{b}": zb, f"u{b}": ub, f"ue{b}": ueb})
        return row

    def errors(prof):
        """Mean (weighted by the layers' particle counts) and largest |u - u_exact| / u_max
        over the layers: a layer that holds a stray particle above the surface in a few
        samples (0.2 particles on average at L/dx = 80, 16 in a full layer) weighs that little."""
        prof = prof[prof[:, 0] > 0]
        if not len(prof):
            return float("nan"), float("nan"), prof
        d = np.abs(prof[:, 2] - prof[:, 3]) / abs(u_surface_exact)
        count = prof[:, 0]
        full = count >= 0.5 * count.max()      # the largest error over layers at least half full
        return float(np.sum(count * d) / np.sum(count)), float(np.max(d[full])), prof

    def report(run):
        x, sel = column(run)
        # the profile averaged over the monitor samples of the last ``average`` of the run
        # (the surface carries a small sloshing wave), layer by layer weighted by the counts
        late = [r for r in run.monitor if r["time"] >= (1 - p.average) * p.end_time - 1e-15]
        acc = np.zeros((nz, 4))
        for r in late:
            for b in range(nz):
                c = r.get(f"n{b}", 0.0)
                acc[b] += (c, c * r[f"z{b}"], c * r[f"u{b}"], c * r[f"ue{b}"])
        if late:
            c = np.where(acc[:, 0] > 0, acc[:, 0], 1.0)
            avg = np.column_stack([acc[:, 0], acc[:, 1] / c, acc[:, 2] / c, acc[:, 3] / c])
        else:
            avg = profile(run)
        err, err_max, prof = errors(avg)
        snap_err, _, _ = errors(profile(run))
        scale = abs(u_surface_exact)
        u_s_series = [r["u_surface"] for r in late] or [surface_speed(run, x, sel)[0]]
        u_s = float(np.mean(u_s_series))
        u_s_exact = float(prof[-1, 3]) if len(prof) else u_surface_exact
        top = prof[np.argmax(prof[:, 1])] if len(prof) else None
        if top is not None:
            u_s, u_s_exact = float(top[2]), float(top[3])
        lay = run.field("marangoni_layer", "liquid") == 1
        gT = run.field("grad_T", "liquid")[:, 0]
        inner = lay & (np.abs(x[:, 0] - 0.5 * L) < 0.25 * L)
        gT_mean = run.sum(np.sum(gT[inner])) / max(run.sum(np.sum(inner)), 1)
        # the surface speed over the averaging window: mean and spread (steady state)
        spread = float(np.std(u_s_series)) / scale
        layer_count = run.sum(np.sum(lay))
        # the Marangoni force per area over the centre half against tau (the delta function)
        fx = run.field("f_marangoni", "liquid")[:, 0]
        mid = np.abs(x[:, 0] - 0.5 * L) < 0.25 * L
        tau = p.sigma_T * p.dT / L
        force_share = run.sum(np.sum(fx[mid])) * p.rho * dx ** 3 / (0.5 * L * W * tau)
        # the liquid's mean height against H/2, that of the initial lattice (and of any
        # column of depth H): how much the column has swollen (> 0) or sunk
        mean_z = run.sum(np.sum(x[:, 2])) / max(run.sum(len(x)), 1)
        return {"metrics": {"u_surface": u_s, "u_surface_exact": u_s_exact,
                            "u_max_exact": u_surface_exact,
                            "u_surface_error": abs(u_s - u_s_exact) / scale,
                            "u_surface_std_over_u_max": spread,
                            "profile_error_max": err_max,
                            "profile_error_snapshot": snap_err,
                            "samples_averaged": len(late),
                            "surface_gradT_over_dT_L": gT_mean / (p.dT / L),
                            "layer_particles_over_columns": layer_count / (p.L_over_dx * ny),
                            "force_per_area_over_tau": force_share,
                            "column_height_change": 2.0 * mean_z / H - 1.0,
                            "g": g, "dx": dx,
                            "profile_z": [float(v) for v in prof[:, 1]],
                            "profile_u": [float(v) for v in prof[:, 2]],
                            "profile_u_exact": [float(v) for v in prof[:, 3]]},
                "reference": "Eq. 6.74 at x = L/2 (x from the cavity's centre, g = |g_z|): "
                             "u_x = sigma_T dT z/(4 eta H L) (3 z - 2 H), u_max = %.4g m/s"
                             % abs(u_surface_exact),
                "errors": {"u_x_profile": err,
                           "u_surface": abs(u_s - u_s_exact) / scale}}

    scene.monitor = monitor
    scene.report = report
    return scene
