"""Pinning of a drop at the edge between two inclined planes (thesis Sec. 6.2.3.5).

Physics: flow with ``csf`` and ``wetting`` (Theta_inf = 75 degrees, Theta_inf^s = 80 degrees).
Scene: a hemisphere of radius r0 = 1 mm on a horizontal substrate z <= 0 (x <= x_e) that
bends down at the edge x = x_e into a second plane inclined by ``psi`` degrees (90: a step);
both are wall layers r_max thick.  The drop rests for ``settle`` = 50 ms without a body force,
then the body acceleration f_g = (7.5, 0, -7.5) m/s^2 pushes it towards the edge (the thesis's
Fig. 6.20).  eta = 5 mPa s, rho = 1000 kg/m^3, sigma = 0.01 N/m, h = 2.5 dx, epsilon_n =
0.1/h; dx = r0 / ``resolution`` (thesis: 20).  The edge sits ``gap`` (0.1 mm, the travel of the
first 5 ms of acceleration: the thesis's drops reach the edge at about 55 ms) ahead of the
drop's equilibrium contact line.  The substrate is ``side`` wide on either side of the axis
(None: r0 + r_max, which leaves the settled r0/dx = 8-12 drop's sides about 3 dx from the
substrate's own side edges, within the solid normals' reach; docs/validation.md) and reaches
``behind`` behind it (None: r0 + 2 r_max).
Reference: Gibbs' criterion: the contact line passes the edge only once its angle reaches
Theta_inf + psi; the thesis found the drop passing for psi = 22.5, 45 and 67.5 degrees and
pinned at 90 degrees (Theta_inf + psi = 165 degrees is not reached), Fig. 6.21-6.22.
Reports: the distance of the liquid's most advanced particle beyond the edge and of its centre
of mass (over r0), the opening of the liquid wedge at the edge (``edge_angle_deg``, see
:func:`edge_angle`, 0 while no liquid is within 4 dx of the edge; its largest value before any
liquid is beyond the edge, ``edge_angle_before_passage_deg``, against ``gibbs_angle_deg`` =
Theta_inf + psi; past that the liquid may overhang the edge and still be held,
docs/validation.md), the share of the liquid more than h down the second plane from the edge
(``liquid_beyond_edge_share``), whether the centre of mass passed the edge (``passed``; a
pinned drop may bulge beyond the edge), the kinetic energy
against time (monitor) and its value at the end, ejected particles.  ``errors``: 0 when the
outcome (passed or pinned) is the thesis's for this psi, 1 otherwise.

    python -m parsph cases/validation/pinning.py --set psi=90 --set resolution=8
"""
import math

import numpy as np

from parsph import Mask, Scene, analysis, materials

PARAMETERS = dict(
    psi=90.0, resolution=8.0, r0=1e-3, contact_angle=75.0, contact_angle_solid=80.0,
    sigma=0.01, rho=1000.0, eta=5e-3, h_over_dx=2.5, normal_threshold=0.1,
    accel=7.5, settle=0.05, end_time=0.1, gap=1e-4, run_out=3.0, cfl=0.25, samples=50,
    side=None, behind=None,
)

STUDY = {"psi": [22.5, 45.0, 67.5, 90.0]}
THESIS_PASSES = {22.5: True, 45.0: True, 67.5: True, 90.0: False}


def cap(r0, theta):
    """Radius, height and base radius of the cap of the hemisphere's volume (Eqs. 6.65-6.67)."""
    c = math.cos(math.radians(theta))
    r = (2 * r0 ** 3 / (2 - 3 * c + c ** 3)) ** (1.0 / 3.0)
    H = r * (1 - c)
    return r, H, math.sqrt(2 * r * H - H * H)


def edge_angle(x, xe, dx, inner=1.0, outer=4.0):
    """The opening of the liquid wedge at the edge [degrees]: the largest angle, about the edge
    in the x-z plane, of the liquid particles in the slab |y| < dx within ``inner``-``outer``
    dx of the edge, measured from the first plane (0: along it, under the drop; 90: straight
    up; 180: level beyond the edge; 180 + psi: along the second plane's face), or -inf
    when none is there.  A contact line held at the edge has Theta_inf <= angle <=
    Theta_inf + psi (Gibbs); liquid that sank a little below the first plane's level behind the
    edge counts as on it (angles above 300 are taken as negative)."""
    X = (x[:, 0] - xe) / dx
    Z = x[:, 2] / dx
    r = np.hypot(X, Z)
    near = (np.abs(x[:, 1]) < dx) & (r > inner) & (r < outer)
    if not near.any():
        return -np.inf
    ang = np.degrees(np.arctan2(Z[near], -X[near])) % 360.0
    return float(np.where(ang > 300.0, ang - 360.0, ang).max())


def down_second_plane(x, xe, psi):
    """How far the points ``x`` lie down the second plane from the edge at x = ``xe``, along
    it (``psi`` degrees below the first plane); negative behind the edge."""
    a = math.radians(psi)
    return (x[:, 0] - xe) * math.cos(a) - x[:, 2] * math.sin(a)


def largest_before_passage(angles, shares):
    """The largest of ``angles`` (edge_angle samples) before the first sample whose share of
    liquid beyond the edge (``shares``) is above zero; over all samples when none is, 0 when
    the first already is."""
    before = []
    for angle, share in zip(angles, shares):
        if share > 0:
            break
        before.append(angle)
    return max(before, default=0.0)


def build(p):
    dx = p.r0 / p.resolution
    hdx = p.h_over_dx
    t = math.ceil(2 * hdx - 1e-9) * dx                  # wall thickness r_max, whole layers
    _, H, B = cap(p.r0, p.contact_angle)
    xe = max(B, p.r0) + p.gap                           # the edge, from the drop's axis
    psi = math.radians(p.psi)
    run = p.run_out * p.r0                              # length of the second plane
    side = p.r0 + t if p.side is None else p.side      # the substrate's half-width in y
    back = p.r0 + 2 * t if p.behind is None else p.behind
    lo = np.array([-back, -side - t, -t - run * math.sin(psi) - t])
    hi = np.array([xe + run * math.cos(psi) + 2 * t, side + t, 2.2 * p.r0])
    n_lo = np.floor(lo / dx)
    n_hi = np.ceil(hi / dx)

    def depth(x):
        """Distance below the substrate's surface (negative above it) in the x-z plane."""
        X, Z = x[:, 0] - xe, x[:, 2]
        d1 = np.where(X <= 0, np.abs(Z), np.hypot(X, Z))            # to the first plane
        u = down_second_plane(x, xe, p.psi)
        n2 = np.array([math.sin(psi), math.cos(psi)])               # out of the second plane
        d2 = np.where(u >= 0, np.abs(X * n2[0] + Z * n2[1]), np.hypot(X, Z))
        below = np.where(X <= 0, Z <= 0, (X * n2[0] + Z * n2[1]) <= 0)
        d = np.minimum(d1, d2)
        return np.where(below, d, -d)

    liquid = materials.Constant("liquid", rho=p.rho, eta=p.eta, sigma=p.sigma)
    wall = materials.Constant("wall", rho=p.rho, eta=p.eta, sigma=p.sigma)
    g_on = np.array([p.accel, 0.0, -p.accel])

    def gravity(time):
        return g_on if time >= p.settle else np.zeros(3)

    scene = Scene(f"pinning_psi{p.psi:g}", physics=["flow", "csf", "wetting"], dx=dx,
                  h_over_dx=hdx, cfl=p.cfl, end_time=p.end_time, output_every=p.end_time / 10,
                  gravity=gravity, normal_threshold=p.normal_threshold,
                  contact_angle=p.contact_angle, contact_angle_solid=p.contact_angle_solid,
                  domain=(tuple(n_lo * dx), tuple(n_hi * dx)),
                  monitor_every=p.end_time / p.samples)

    def drop(x):
        return (np.sum(x ** 2, axis=1) <= p.r0 ** 2) & (x[:, 2] > 0)

    def substrate(x):
        d = depth(x)
        return (d >= 0) & (d <= t) & (np.abs(x[:, 1]) <= side)

    scene.add("drop", Mask(drop, (-p.r0,) * 3, (p.r0,) * 3), species="liquid", material=liquid)
    scene.add("substrate", Mask(substrate, lo, hi), species="wall", material=wall)

    def monitor(run):
        c = analysis.centroid(run)
        x = run.x("liquid")
        front = run.max(float(x[:, 0].max()) if len(x) else -np.inf)
        # down the second plane from the edge, beyond the kernel's reach h of it
        down = down_second_plane(x, xe, p.psi)
        beyond = run.sum(int(np.sum(down > hdx * dx))) / max(run.count("liquid"), 1)
        wedge = run.max(edge_angle(x, xe, dx))
        return {"centre_beyond_edge_over_r0": (c[0] - xe) / p.r0,
                "front_beyond_edge_over_r0": (front + 0.5 * dx - xe) / p.r0,
                "liquid_beyond_edge_share": beyond,
                "edge_angle_deg": wedge if np.isfinite(wedge) else 0.0,
                "kinetic_J": analysis.kinetic_energy(run, p.rho, dx)}

    def report(run):
        rows = run.monitor
        m = monitor(run)
        passed = m["centre_beyond_edge_over_r0"] > 0
        c = analysis.centroid(run)
        # the wedge's largest opening while no liquid was yet beyond h down the second plane:
        # Gibbs' barrier is Theta_inf + psi (rows of runs older than the measure: 0)
        angles = [r.get("edge_angle_deg", 0.0) for r in rows]
        metrics = dict(m, passed=int(passed),
                       edge_angle_before_passage_deg=largest_before_passage(
                           angles, [r["liquid_beyond_edge_share"] for r in rows]),
                       edge_angle_max_deg=max(angles),
                       gibbs_angle_deg=p.contact_angle + p.psi,
                       kinetic_max_J=max(r["kinetic_J"] for r in rows),
                       ejected=analysis.out_of(run, c, 3 * p.r0),
                       liquid_particles=run.count("liquid"),
                       max_speed=analysis.max_speed(run), edge_x_over_r0=xe / p.r0)
        expected = THESIS_PASSES.get(float(p.psi))
        errors = {} if expected is None else {"outcome": float(passed != expected)}
        return {"metrics": metrics,
                "reference": "Gibbs' pinning criterion Theta_inf + psi; the thesis's outcome: "
                             "passes for psi = 22.5-67.5 degrees, pinned at 90",
                "errors": errors}

    scene.monitor = monitor
    scene.report = report
    return scene
