"""Validation of surface tension at small resolutions (thesis Secs. 6.1.2 and 6.2.3).

The thesis's resolutions (up to 268,096 particles) run from ``benchmarks/`` and
``python -m parsph study``; here the coarse ends, with bounds from what they measured
(docs/surface_tension.md) plus a margin for the initial transient of a short run.
"""
import csv

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

LAPLACE = ROOT / "cases" / "validation" / "laplace_drop.py"
OSC = ROOT / "cases" / "validation" / "drop_oscillation.py"


@pytest.mark.parametrize("method, scaling, bound, spacing", [
    ("young_laplace", None, 0.45, 0.8), ("young_laplace", False, 0.22, 0.95),
    ("csf", None, 0.25, 0.7)])
def test_laplace_pressure_jump(tmp_path, method, scaling, bound, spacing):
    """r0/dx = 8 for 0.05 s: the core pressure is 20 Pa within ``bound`` and the drop keeps
    its particles apart (mean nearest-neighbour distance above ``spacing`` dx; 1 on the lattice).

    Young-Laplace with Eq. 6.15's (1 + 1/S) (the default): measured 35.8 %, spacing 0.84 dx
    (26.6 % at r0/dx = 10 and 0.1 s; thesis 13.6 %); with 2 sigma kappa (``shepard_scaling``
    False): 15.5 %, 0.99 dx (9.9 % at 10).  The (1 + 1/S) raises p_o in the outer layers of the
    free-surface band, and with the outer-pressure gradient the core takes the band's mean
    (docs/surface_tension.md).  With the printed gradient and no band average, 6.9 % but 0.38 dx:
    the surface layers had clumped.  CSF: measured 14.0 %, spacing 0.80 dx (the mean of the
    last fifth's 79 steps, which spread by 7.4 % of 20 Pa; 17.6 % from 20 monitor samples,
    14.2 % from 4): its band curvature is 19 % high on this lattice and converges from above
    (docs; thesis 18.0 % at r0/dx = 10; 5.0 % with the old correction matrix, whose error grew
    with resolution).  A coarser drop and a shorter run are worse, and a sign error in the
    curvature or the force would give a negative pressure or an error near 100 %."""
    sets = {"method": method, "resolution": 8.0, "end_time": 0.05}
    if scaling is not None:
        sets["shepard_scaling"] = scaling
    s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path), sets=sets)
    err = s["errors"]["laplace_pressure"]
    assert s["metrics"]["p_core_Pa"] > 0
    assert err < bound, err
    assert s["terms"]["flow"]["retries"] == 0
    assert s["metrics"]["spacing_mean_over_dx"] > spacing, s["metrics"]
    # the average is over every step of the last fifth (79 of the CSF drop's 404 steps, the
    # two short landing steps left out): its core pressure swings by 7.4 % of 20 Pa from step
    # to step, and samples at a cadence that dt divides evenly fall on one phase of it
    assert s["metrics"]["samples_averaged"] >= 0.19 * s["steps"] - 3, s["metrics"]


def test_csf_drop_oscillation_frequency_and_damping(tmp_path):
    """r0/dx = 8, 1.5 periods, with the case's viscous stress divergence (``viscosity="stress"``):
    the x semi-axis (from the second moment) oscillates within 5 % of Eq. 6.60's omega and
    damps within 15 % of its lambda.  Measured 0.8 % and 1.8 % (9.9 % for the fit to
    a_x - a_yz; thesis 7.5 % and 5.1 % at r0/dx = 20; 2026-12-24).  With the Morris sum of
    Eq. 4.38 lambda was -2.5 1/s against 25 (the amplitude grows), with 4.41 -1.6: both fail the
    damping bound by a factor of seven.  The margin covers the resolution's spread (r0/dx = 12:
    3.5 % and 32 %, docs/validation.md is the table)."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": 8.0})
    e, m = s["errors"], s["metrics"]
    assert e["omega"] < 0.05, e
    assert e["damping"] < 0.15, e
    # and not below the linear normal mode at this Oh = 0.05 (21.9 1/s; measured 24.5)
    assert m["lambda_fit"] > 0.8 * m["lambda_normal_mode"], m
    assert abs(m["lambda_fit_aspect"] - m["lambda_ref"]) < 0.15 * m["lambda_ref"], m
    assert m["fit_rms_over_amplitude"] < 0.05, m      # the damped cosine describes the motion
    assert s["terms"]["flow"]["retries"] == 0


def test_young_laplace_drop_oscillation_period(tmp_path):
    """The YL ellipsoid of Sec. 6.1.2.2 at r0/dx = 8 (2,135 particles, 192 steps, 37 s on one
    core) against Rayleigh's period (6.19), 0.0314 s: measured 0.0365 s, 16.1 % long (the thesis:
    14.1 % at r0/dx = 25; ours 3.8 % at 12, docs/validation.md).  Bound 0.2 on the error and the
    period on the long side.  The period goes as 1/sqrt(sigma): a Laplace pressure twice too
    large would give 0.0258 s, shorter than Rayleigh's (the second bound), half of it 0.0516 s
    (64 %, the first), while the coarse drop's known slowness passes.  The damped cosine fits
    the x semi-axis to 1.1 % of its amplitude (bound 5 %), and its damping, 18.6 1/s, is within
    9 % of Eq. 6.60's 20.5 at the case's viscosity (bound 30 %: the period's resolution error is
    the larger here)."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"method": "young_laplace", "resolution": 8.0})
    e, m = s["errors"], s["metrics"]
    assert e["period"] < 0.2, e
    assert m["period_fit_s"] > m["period_rayleigh_s"], m
    assert m["fit_rms_over_amplitude"] < 0.05, m
    assert abs(m["lambda_fit"] - m["lambda_ref"]) < 0.3 * m["lambda_ref"], m
    assert s["terms"]["flow"]["retries"] == 0


def test_viscous_drop_normal_mode_reference():
    """The case's second reference, the linear normal mode of a free viscous drop
    (``viscous_drop_mode``): at small Ohnesorge number it is Eq. 6.60 (and for l = 3 Lamb's
    (l - 1)(2l + 1) nu / R^2 = 14 nu / R^2); at the case's Oh = 0.05 it agrees with the root of
    the same three conditions found with mpmath's Bessel functions and numerical derivatives
    (independent code, 30 digits: lambda 21.8735, omega 279.852 1/s) to 1e-5."""
    from parsph.case import load_module
    osc = load_module(str(OSC))
    R, rho, sigma = 1e-3, 1000.0, 0.01
    for l, c in ((2, 5.0), (3, 14.0)):
        eta = 1e-8
        lam, om = osc.viscous_drop_mode(l, R, rho, eta, sigma)
        assert abs(lam / (c * eta / rho / R ** 2) - 1) < 2e-3, (l, lam)
        assert abs(om / (l * (l - 1) * (l + 2) * sigma / (rho * R ** 3)) ** 0.5 - 1) < 1e-6
    lam, om = osc.viscous_drop_mode(2, R, rho, 5e-3, sigma)
    assert abs(lam / 21.8735 - 1) < 1e-5 and abs(om / 279.852 - 1) < 1e-5, (lam, om)


def test_pairwise_tension_pulls_the_p2_drop_round(tmp_path):
    """The pair forces' strength comes from the mean-field Kirkwood-Buff relation. The p2 drop at
    r0/dx = 8 does not oscillate reliably with them: the fit to its half extent gave 0.59 sigma
    (Eq. 6.60 solved for sigma) at cfl 0.25 and no oscillation at cfl 0.2 and 0.3, and 0.08 /
    0.32 / 0 at cfl 0.2 / 0.25 / 0.3 after the change of the steps that land on output times, so
    no frequency is asserted (docs/surface_tension.md). What held in all six runs is the
    relaxation of the deformation: the aspect a_x - a_yz (second moment) fell to half its start
    at 8.4-8.9 ms and ended at 2-12 % of it after two periods (44 ms). The half-time goes as
    1/sqrt(sigma) if the relaxation is inertial and as 1/sigma if viscous, so a strength off by
    a factor of two moves it by 1.4x at least: bounds 6.9-10.8 ms (with sigma = 0.02 and 0.005
    N/m, i.e. the strength doubled and halved: 5.9 and 12.6 ms). A repulsive pair force does not
    pull the drop round (the end bound)."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"method": "pairwise_tension", "resolution": 8.0, "periods": 2.0})
    with open(tmp_path / "monitor_steps.csv") as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["time"]) for r in rows])
    aspect = np.array([float(r["axis_x"]) - float(r["axis_yz"]) for r in rows])
    assert aspect[0] > 0.5 * 0.12e-3, aspect[0]          # the p2 shape's start (1.22e-4 m)
    t_half = t[np.argmax(aspect < 0.5 * aspect[0])]
    assert aspect.min() < 0.5 * aspect[0] and 6.9e-3 < t_half < 10.8e-3, t_half
    assert abs(aspect[-1]) < 0.25 * aspect[0], aspect[-1] / aspect[0]
    assert s["terms"]["flow"]["retries"] == 0


def test_plateau_rayleigh_tear_off_time(plateau_rayleigh_jet):
    """r0/dx = 5 (4,000 particles) to 4.5 t_c with the case's particle shifting: the thread
    tears at t/t_c within 25 % of the thesis's 3.42 and within 20 % of Olejnik & Szewc's SPH
    value 4.49.  Measured 4.06 (18.8 % and 9.5 %; 3.71 at r0/dx = 7); without shifting it tore
    at 1.76, where the bounds fail (docs/validation.md).  The run is the stability suite's
    (tests/conftest.py)."""
    s = plateau_rayleigh_jet[0]
    assert s["metrics"]["torn"] == 1
    e = s["errors"]
    assert e["tear_off_vs_thesis"] < 0.25, e
    assert e["tear_off_vs_olejnik_szewc"] < 0.20, e
