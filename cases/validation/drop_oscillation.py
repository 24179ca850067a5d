"""Oscillation of a free drop (thesis Secs. 6.1.2.2 and 6.2.3.2).

Physics: flow with ``young_laplace`` or ``csf`` (``--set method=...``).
Scenes, as the thesis's (sigma = 0.01 N/m, rho = 1000 kg/m^3, no gravity):

* ``shape=ellipsoid`` (YL, Sec. 6.1.2.2): x^2/a^2 + (y^2 + z^2)/b^2 <= 1 with a = 2 mm and
  b = 1 mm, i.e. a = 1.59 r0 and b = 0.794 r0 for the equilibrium radius r0 = (a b^2)^(1/3)
  = 1.26 mm (the extraction prints 0.159 r0 for a: that ellipsoid would not have the volume of
  r0, and its Rayleigh period would not be the 0.0314 s the text quotes); eta = 6.5e-3 Pa s,
  h = 2.5 dx.  Reference: Rayleigh's period T = pi sqrt(r0^3 rho / (2 sigma)) (6.19).
  The thesis measured 0.0358 s (14.1 %) with 66,928 particles (dx = 50 um, r0/dx = 25.2).
* ``shape=p2`` (CSF, Sec. 6.2.3.2): r(theta) = r0 (1 + 0.08 P2(cos theta) - 0.08^2/5) about
  the x axis (6.61) with r0 = 1 mm, eta = 5e-3 Pa s, h = 2 dx, epsilon_n = 0.3/h (as its
  Laplace case).  Reference: omega = sqrt(8 sigma/(rho r0^3)) = 282.8 1/s and lambda =
  5 eta/(rho r0^2) = 25 1/s (6.60); the thesis fitted 261.5 and 22.44 1/s (7.5 %, 5.1 %) with
  33,240 particles (r0/dx = 20).  Eq. 6.60 is the limit of small Ohnesorge number; the p2
  drop also reports the linear normal mode at its viscosity (``viscous_drop_mode``: lambda
  21.87, omega 279.9 1/s at the default Oh = 0.05) and its errors against it
  (``damping_normal_mode``, ``omega_normal_mode``).

Viscosity (``--set viscosity=...``): the CSF drop takes the stress divergence between liquid
particles (``"stress"``, not in the thesis: with the Morris sum of Eq. 4.38 the P2 mode damps
at a rate 31 % of Eq. 6.60's at r0/dx = 8 and its amplitude grows at 12, docs/flow.md); the
thesis's forms are ``"4.38"`` (its Sec. 6.2) and ``"4.41"`` (its Sec. 6.1, this case's
default for Young-Laplace).

Measured: the drop's semi-axis along x, as the axis of the ellipsoid with the liquid's second
moment, a = sqrt(5 <(x - x_c)^2>) (the particles' own dx^2/12 included), sampled by the scene
monitor; a damped cosine A exp(-lambda t) cos(omega t + phi) + c (6.62) is fitted to it
(least squares, scipy).  Reports omega, lambda, the period 2 pi/omega and their relative
errors against the reference of the shape's section.  The fit to the drop's half extent (the
largest |x - x_c| of a liquid particle plus dx/2; ``*_extent`` metrics) is reported beside it:
at r0/dx = 8 the amplitude, 0.08 r0, is 0.64 dx, and the extent moves in steps of the
particles (its fit's residual is 6-10 % of the amplitude against 1.3-1.6 % for the moment),
and so is the fit to a_x - a_yz (``*_aspect``), in which a change of volume cancels.

    python -m parsph cases/validation/drop_oscillation.py --set method=csf --set shape=p2
"""
import math

import numpy as np

from parsph import Mask, Scene, materials

PARAMETERS = dict(
    method="csf", shape=None,      # shape None: "ellipsoid" for YL, "p2" for CSF
    resolution=10.0,               # r0 / dx
    sigma=0.01, rho=1000.0, eta=None, h_over_dx=None, normal_threshold=None,
    viscosity=None,                # None: "4.41" for YL, "stress" for CSF, "4.38" for pairwise
    periods=1.5,                   # simulated time in reference periods
    samples_per_period=40, cfl=0.25,
)

STUDY = {"resolution": [8.0, 12.0]}


def geometry(p):
    shape = p.shape or ("ellipsoid" if p.method == "young_laplace" else "p2")
    yl = p.method == "young_laplace"
    if shape == "ellipsoid":
        a, b = 2e-3, 1e-3
        r0 = (a * b * b) ** (1.0 / 3.0)
    elif shape == "p2":
        r0 = 1e-3
        a = r0 * (1 + 0.08 - 0.08 ** 2 / 5)
        b = r0 * (1 - 0.04 - 0.08 ** 2 / 5)
    else:
        from parsph.errors import InputError
        raise InputError("shape", "'ellipsoid' or 'p2'", repr(p.shape))
    eta = p.eta if p.eta is not None else (6.5e-3 if shape == "ellipsoid" else 5e-3)
    hdx = p.h_over_dx if p.h_over_dx is not None else (2.5 if yl else 2.0)
    eps = p.normal_threshold if p.normal_threshold is not None else (0.1 if yl else 0.3)
    return shape, r0, a, b, eta, hdx, eps


def build(p):
    if p.method not in ("young_laplace", "csf", "pairwise_tension"):
        from parsph.errors import InputError
        raise InputError("method", "'young_laplace', 'csf' or 'pairwise_tension'", repr(p.method))
    shape, r0, a, b, eta, hdx, eps = geometry(p)
    dx = r0 / p.resolution
    omega = math.sqrt(8 * p.sigma / (p.rho * r0 ** 3))                         # (6.60)
    lam = 5 * eta / (p.rho * r0 ** 2)                                         # (6.60)
    T_rayleigh = math.pi * math.sqrt(r0 ** 3 * p.rho / (2 * p.sigma))          # (6.19)
    period = T_rayleigh
    end = p.periods * period
    liquid = materials.Constant("liquid", rho=p.rho, eta=eta, sigma=p.sigma)

    if shape == "ellipsoid":
        def inside(x):
            return (x[:, 0] / a) ** 2 + (x[:, 1] ** 2 + x[:, 2] ** 2) / b ** 2 <= 1.0
    else:
        def inside(x):
            r = np.linalg.norm(x, axis=1)
            c = np.where(r > 0, x[:, 0] / np.where(r > 0, r, 1.0), 1.0)
            return r <= r0 * (1 + 0.08 * 0.5 * (3 * c * c - 1) - 0.08 ** 2 / 5)   # (6.61)

    R = max(a, b) * 1.3 + 2 * hdx * dx
    ext = np.array([a, b, b]) * 1.05
    viscosity = p.viscosity or {"young_laplace": "4.41", "csf": "stress"}.get(p.method, "4.38")
    scene = Scene(f"drop_oscillation_{shape}", physics=["flow", p.method], dx=dx,
                  h_over_dx=hdx, cfl=p.cfl, end_time=end, output_every=end / 6,
                  viscosity=viscosity,
                  normal_threshold=eps, domain=((-R, -R, -R), (R, R, R)),
                  monitor_every=period / p.samples_per_period)
    scene.add("drop", Mask(inside, -ext, ext), species="liquid", material=liquid)

    def monitor(run):
        x = run.x("liquid")
        n = run.count("liquid")
        c = np.array([run.sum(np.sum(x[:, k])) for k in range(3)]) / n
        d = np.abs(x - c)
        half = [run.max(d[:, k].max() if len(d) else 0.0) + 0.5 * dx for k in range(3)]
        u = run.field("u", "liquid")
        ke = 0.5 * p.rho * dx ** 3 * run.sum(np.sum(u * u))
        m2 = [run.sum(np.sum(d[:, k] ** 2)) / n + dx * dx / 12 for k in range(3)]
        return {"half_x": half[0], "half_y": half[1], "half_z": half[2], "kinetic_J": ke,
                "centre_x": c[0], "axis_x": math.sqrt(5 * m2[0]),
                "axis_yz": math.sqrt(2.5 * (m2[1] + m2[2]))}

    def report(run):
        rows = run.monitor
        t = np.array([r["time"] for r in rows])
        key = "axis_x" if "axis_x" in rows[0] else "half_x"     # series of older runs: extent
        fit = fit_damped(t, np.array([r[key] for r in rows]), omega)
        ext = fit_damped(t, np.array([r["half_x"] for r in rows]), omega)
        metrics = {"omega_fit": fit["omega"], "lambda_fit": fit["lambda"],
                   "omega_fit_extent": ext["omega"], "lambda_fit_extent": ext["lambda"],
                   **aspect_fit(t, rows, omega),
                   "fit_rms_over_amplitude": fit["rms"] / fit["A"] if fit["A"] > 0 else float("nan"),
                   "fit_extent_rms_over_amplitude": (ext["rms"] / ext["A"] if ext["A"] > 0
                                                     else float("nan")),
                   "period_fit_s": 2 * math.pi / fit["omega"] if fit["omega"] > 0 else float("nan"),
                   "omega_ref": omega, "lambda_ref": lam, "period_rayleigh_s": T_rayleigh,
                   "amplitude_fit": fit["A"], "fit_rms_over_dx": fit["rms"] / dx,
                   "samples": len(t), "kinetic_end_J": rows[-1]["kinetic_J"],
                   "h_over_dx": hdx, "normal_threshold": eps,
                   "sigma_from_omega": fit["omega"] ** 2 * p.rho * r0 ** 3 / 8,
                   "sigma_from_omega_extent": ext["omega"] ** 2 * p.rho * r0 ** 3 / 8}
        errors = {"omega": abs(fit["omega"] - omega) / omega}
        if shape == "p2":
            errors["damping"] = abs(fit["lambda"] - lam) / lam
            nm_lam, nm_om = viscous_drop_mode(2, r0, p.rho, eta, p.sigma)
            metrics.update(lambda_normal_mode=nm_lam, omega_normal_mode=nm_om)
            errors["damping_normal_mode"] = abs(fit["lambda"] - nm_lam) / nm_lam
            errors["omega_normal_mode"] = abs(fit["omega"] - nm_om) / nm_om
            ref = (f"viscous drop (Eq. 6.60): omega = {omega:.4g} 1/s, lambda = {lam:.4g} 1/s; "
                   f"the linear normal mode at this viscosity (*_normal_mode): "
                   f"omega = {nm_om:.4g} 1/s, lambda = {nm_lam:.4g} 1/s")
        else:
            errors = {"period": abs(2 * math.pi / fit["omega"] - T_rayleigh) / T_rayleigh}
            ref = f"Rayleigh's inviscid period (Eq. 6.19) T = {T_rayleigh:.4g} s"
        return {"metrics": metrics, "reference": ref, "errors": errors}

    scene.monitor = monitor
    scene.report = report
    return scene


def viscous_drop_mode(l, R, rho, eta, sigma):
    """Damping rate and angular frequency (lambda, omega) of the least damped mode l of a free
    viscous drop, from the linearised Navier-Stokes equations (the characteristic equation of
    Reid 1960 and Chandrasekhar 1961, Sec. 98, for a drop without an outer fluid).

    Eq. 6.60 is its limit of small Ohnesorge number Oh = eta / sqrt(rho sigma R), where
    lambda -> (l - 1)(2l + 1) nu / R^2 and omega -> sqrt(l (l - 1)(l + 2) sigma / (rho R^3)):
    at this case's Oh = 0.05 the mode decays at 21.87 1/s and oscillates at 279.9 1/s (Eq.
    6.60: 25 and 282.8).

    The velocity is u = grad phi + curl curl (x chi) with phi = A r^l P_l and chi =
    B i_l(k r) P_l, k^2 = s / nu (i_l the modified spherical Bessel function), the pressure
    -rho s phi, the surface r = R + zeta P_l, all ~ e^(s t).  Three conditions at r = R: the
    surface moves with the liquid, s zeta = u_r; no shear stress; the normal stress
    -p + 2 eta du_r/dr balances the surface tension's -sigma (l - 1)(l + 2) zeta / R^2.  Their
    determinant vanishes at s = -lambda + i omega (Newton's method from Eq. 6.60's values).
    Meant for oscillating drops (Oh well below 0.7): for an overdamped drop the real root it
    lands on need not be the slowest one."""
    from scipy.special import ive

    nu = eta / rho

    def det(s):
        # the B column divided by f = i_l(kR) (the root is the same; i_l itself overflows
        # at small viscosity): f'/f from i_l' = i_(l-1) - (l + 1) i_l / z, the ratio of
        # exponentially scaled Bessel functions I_(l-1/2) / I_(l+1/2); f''/f from the Bessel
        # equation z^2 i'' + 2 z i' - (z^2 + l (l + 1)) i = 0
        k = np.sqrt(s / nu)
        z = k * R
        f1 = k * (ive(l - 0.5, z) / ive(l + 0.5, z) - (l + 1) / z)          # f'/f
        f2 = ((z * z + l * (l + 1)) - 2 * z * f1 / k) / (z * z) * k * k      # f''/f
        d_f_over_r = f1 / R - 1 / R ** 2                                   # (f / r)' / f
        dg = (2 * f1 + R * f2) / R ** 2 - 2 * (1 + R * f1) / R ** 3        # ((r f)'/r^2)'/f
        m = np.array([
            [l * R ** (l - 1), l * (l + 1) / R, -s],
            [rho * s * R ** l + 2 * eta * l * (l - 1) * R ** (l - 2),
             2 * eta * l * (l + 1) * d_f_over_r, sigma * (l - 1) * (l + 2) / R ** 2],
            [2 * (l - 1) * R ** (l - 2), R * dg + l * (l + 1) / R ** 2, 0.0]], complex)
        return np.linalg.det(m)

    s = complex(-(l - 1) * (2 * l + 1) * nu / R ** 2,
                math.sqrt(l * (l - 1) * (l + 2) * sigma / (rho * R ** 3)))
    for _ in range(100):
        ds = 1e-7 * abs(s)
        d0 = det(s)
        step = d0 / ((det(s + ds) - d0) / ds)
        s -= step
        if abs(step) < 1e-12 * abs(s):
            break
    return float(-s.real), float(s.imag)


def aspect_fit(t, rows, omega0):
    """The damped cosine fitted to a_x - a_yz, the difference of the moment semi-axes: a change
    of the drop's volume (the band compacting) moves both alike and drops out."""
    if "axis_yz" not in rows[0]:
        return {}
    f = fit_damped(t, np.array([r["axis_x"] - r["axis_yz"] for r in rows]), omega0)
    return {"omega_fit_aspect": f["omega"], "lambda_fit_aspect": f["lambda"]}


def fit_damped(t, y, omega0):
    """Least-squares fit of y = A exp(-lambda t) cos(omega t + phi) + c (Eq. 6.62, with a phase
    and an offset: the equilibrium half axis is not known beforehand); starts at omega0."""
    from scipy.optimize import curve_fit

    def model(tt, A, lam, om, phi, c):
        return A * np.exp(-lam * tt) * np.cos(om * tt + phi) + c

    if len(t) < 6:
        return {"A": float("nan"), "lambda": float("nan"), "omega": float("nan"), "rms": float("nan")}
    c0 = float(np.mean(y))
    A0 = float(y[0] - c0)
    best = None
    for om in (0.8 * omega0, omega0, 1.2 * omega0):
        try:
            par, _ = curve_fit(model, t, y, p0=[A0, 10.0, om, 0.0, c0], maxfev=20000)
        except RuntimeError:
            continue
        rms = float(np.sqrt(np.mean((model(t, *par) - y) ** 2)))
        if best is None or rms < best[1]:
            best = (par, rms)
    if best is None:
        return {"A": float("nan"), "lambda": float("nan"), "omega": float("nan"), "rms": float("nan")}
    A, lam, om, phi, c = best[0]
    return {"A": float(abs(A)), "lambda": float(lam), "omega": float(abs(om)), "rms": best[1]}
