"""Optical properties of titanium at 1.08 um (``parsph.optics``; thesis Secs. 2.2.1, 3.6, App. A).

References are computed here with plain numpy from the equations (as corrected in
docs/optics.md), independently of the module where that is possible.  The fit-vs-model tests
state the deviation measured on a 10 K grid over 300 K .. T_boil (docs/optics.md, "Fits
against the model") and set the tolerance a little above it: they guard the numbers quoted in
the docs, and the places where the thesis's fits disagree with its own model are asserted as
disagreements (sign and size), not hidden under a loose tolerance.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from parsph import optics as o
from parsph.errors import InputError
from parsph.materials import titanium_density
from tests.helpers import load_benchmark

TM, TB = o.T_MELT, o.T_BOIL
TM_PLUS = np.nextafter(TM, np.inf)
# 300 K .. T_boil every 10 K, with both sides of T_m and T_boil itself
GRID = np.unique(np.r_[np.arange(300.0, TB, 10.0), TM, TM_PLUS, TB])
SOLID = GRID <= TM

# constants as SI values, typed here rather than taken from the module
HBAR, KB, NA, QE, EPS0, ME = (1.054571817e-34, 1.380649e-23, 6.02214076e23, 1.602176634e-19,
                              8.8541878128e-12, 9.1093837015e-31)
OMEGA = 2 * math.pi * 299792458.0 / 1.08e-6


def r_normal(n):
    """Normal-incidence reflectance from vacuum, ((n1-1)^2 + n2^2)/((n1+1)^2 + n2^2)."""
    n = np.asarray(n, complex)
    return ((n.real - 1) ** 2 + n.imag ** 2) / ((n.real + 1) ** 2 + n.imag ** 2)


def rs_rp_vacuum(n, theta):
    """Eqs. 2.22, 2.23 as printed (vacuum/argon on a metal of index n)."""
    c, s2 = np.cos(theta), np.sin(theta) ** 2
    root = np.sqrt(n * n - s2 + 0j)
    return (np.abs((c - root) / (c + root)) ** 2,
            np.abs((n * n * c - root) / (n * n * c + root)) ** 2)


@pytest.fixture(scope="module")
def physical():
    """Physical model on GRID for both surfaces (thesis calibrations), ~10 ms."""
    return {s: o.refractive_index(GRID, s, "physical") for s in o.SURFACES}


# ------------------------------------------------------------------ building blocks
def test_laser_angular_frequency():
    """Eq. 2.14 with lambda = 1.08 um; the thesis quotes 1.74e15 1/s (3 digits)."""
    assert o.OMEGA == pytest.approx(OMEGA, rel=1e-12)
    assert o.OMEGA == pytest.approx(1.74e15, abs=0.005e15)


def test_debye_integral_limits():
    """int_0^x z^4/(e^z-1): series x^4/4 - x^5/10 + x^6/72 - x^8/5760 at x = 0.1 (next term
    x^10/362880 ~ 3e-16, so rel. 1e-11 is quadrature error only), and 4! zeta(5) for large x."""
    x = 0.1
    series = x ** 4 / 4 - x ** 5 / 10 + x ** 6 / 72 - x ** 8 / 5760
    assert float(o.debye_integral(x)) == pytest.approx(series, rel=1e-11)
    zeta5 = sum(k ** -5.0 for k in range(1, 2000))
    # the tail beyond x = 60 is ~ 60^4 e^-60 ~ 1e-19: the integral is 24 zeta(5) to rel. 1e-12
    assert float(o.debye_integral(60.0)) == pytest.approx(24 * zeta5, rel=1e-12)


def test_plasma_frequency_free_electron():
    """Eqs. 3.19, 3.20 with Table 3.3 (z = 4, m*/m_e = 3.2) and rho(300 K) of Eq. 3.1."""
    n_e = 4 * NA * float(titanium_density(300.0)) / 47.87e-3
    wp = math.sqrt(n_e * QE ** 2 / (EPS0 * 3.2 * ME))
    assert o.plasma_frequency_free_electron() == pytest.approx(wp, rel=1e-9)
    assert wp == pytest.approx(1.5027e16, rel=1e-4)      # the value quoted in docs/optics.md


def test_gamma0_solves_eq_3_17():
    """Eq. 3.18 (numerator corrected to omega_p^2) is the small root of Eq. 3.17: put back
    into Eq. 3.17 it gives 2 n1 n2 to round-off (rel. 1e-12), and Gamma_0 < omega."""
    wp = o.plasma_frequency_free_electron()
    g0 = o.collision_frequency_from_index(o.N_CLEAN_REF, wp)
    lhs = 2 * 0.67 * 9.30
    rhs = wp ** 2 / (OMEGA ** 2 + g0 ** 2) * g0 / OMEGA
    assert rhs == pytest.approx(lhs, rel=1e-12)
    assert g0 == pytest.approx(3.0157e14, rel=1e-4)      # docs/optics.md
    assert g0 < OMEGA


def test_percus_yevick_temperature_at_melting():
    """Eq. 2.26 with hbar/k_B (the printed k_B/hbar is not a temperature), S(0) = 0.02 and the
    liquid density of Eq. 3.1 at T_m (4580 - 0.226 T_m = 4140.9 kg/m^3)."""
    m = 47.87e-3 / NA
    rho = 4580.0 - 0.2260 * TM
    th = HBAR / KB * math.sqrt(KB * TM / (m * 0.02)) * (18 * math.pi ** 2 * rho / m) ** (1 / 3)
    assert float(o.percus_yevick_temperature(TM)) == pytest.approx(th, rel=1e-9)
    assert th == pytest.approx(658.7, abs=0.1)


# ------------------------------------------------------------------ the physical model at 300 K
def test_aged_model_reproduces_input_permittivity():
    """Eqs. 3.26/3.27 are exact inversions of Eq. 2.16: the model gives back [91]'s
    eps = -3.96 + 28.02i at 300 K (rel. 1e-12, round-off of a few operations), hence
    n = 3.488 + 4.016i and R = 0.6153 (Table 3.2: 61.53 %)."""
    m = o.physical_model("aged")
    eps = complex(m.permittivity(300.0))
    assert eps == pytest.approx(o.EPS_AGED_REF, rel=1e-12)
    n = complex(o.refractive_index(300.0, "aged", "physical"))
    assert n == pytest.approx(np.sqrt(o.EPS_AGED_REF), rel=1e-12)
    R = float(o.normal_reflectivity(300.0, "aged", "physical"))
    assert R == pytest.approx(0.6153, abs=5e-5)


def test_clean_permittivity_calibration_reproduces_input_index():
    """The same inversion on [215]'s index: n(300 K) = 0.67 + 9.30i (rel. 1e-12), R = 0.9700."""
    n = complex(o.refractive_index(300.0, "clean", "physical", calibration="permittivity"))
    assert n == pytest.approx(o.N_CLEAN_REF, rel=1e-12)
    assert r_normal(n) == pytest.approx(0.9700, abs=5e-5)   # Table 3.2 prints 96.99 %


def test_clean_free_electron_calibration_matches_only_eps2():
    """The thesis's clean model (omega_p from Eq. 3.19, Gamma_0 from Eq. 3.18) satisfies only
    Eq. 3.17, i.e. eps_2 = 2 n1 n2 = 12.462 at 300 K (rel. 1e-12).  eps_1 then is
    1 - omega_p^2/(omega^2 + Gamma_0^2) = -71.07, not n1^2 - n2^2 = -86.04, so the model's
    n(300 K) is 0.736 + 8.463i (R = 0.9605, vs 0.9700 for [215]): a property of the thesis's
    recipe, documented in docs/optics.md.  The reference below is Eqs. 2.16-2.20 typed here."""
    m = o.physical_model("clean")
    eps = complex(m.permittivity(300.0))
    assert eps.imag == pytest.approx(2 * 0.67 * 9.30, rel=1e-12)
    wp = o.plasma_frequency_free_electron()
    g0 = m.gamma0
    den = OMEGA ** 2 + g0 ** 2
    eps_ref = 1 - wp ** 2 / den + 1j * wp ** 2 * g0 / (OMEGA * den)
    assert eps == pytest.approx(eps_ref, rel=1e-12)
    assert eps.real == pytest.approx(-71.07, abs=0.01)
    n = complex(o.refractive_index(300.0, "clean", "physical"))
    assert n == pytest.approx(np.sqrt(eps_ref), rel=1e-12)
    assert (round(n.real, 3), round(n.imag, 3)) == (0.736, 8.463)
    assert r_normal(n) == pytest.approx(0.9605, abs=5e-5)


# ------------------------------------------------------------------ melting point
def test_physical_model_continuous_at_melting(physical):
    """K^l (Eq. 3.21) makes Gamma^l(T_m) = Gamma^s(T_m), so n is continuous at T_m; the only
    difference left is the change of T by one ulp (rel. 1e-9 is far above it)."""
    for s in o.SURFACES:
        m = o.physical_model(s)
        g = m.collision_frequency(np.array([TM, TM_PLUS]))
        assert g[1] == pytest.approx(g[0], rel=1e-9)
        n = physical[s]
        assert n[GRID == TM_PLUS][0] == pytest.approx(n[GRID == TM][0], rel=1e-9)


def test_clean_fit_n1_at_melting():
    """READING_NOTES: with A2 = +5.69 (Table 3.4, sign restored) n1 = 3.07 at T_m (solid fit)
    and 3.19 just above (liquid fit): close, not continuous.  The values are the printed
    coefficients evaluated by hand (to 1e-4, their rounding in the last digit written here)."""
    n1s = 0.32 * math.sqrt(TM) - 3.72e-3 * TM - 3.81
    n1l = 1.31e-7 * TM ** 2 - 1.54e-3 * TM + 5.69
    assert (n1s, n1l) == pytest.approx((3.0675, 3.1923), abs=1e-4)
    n = o.fit_index(np.array([TM, TM_PLUS]), "clean")
    assert n.real == pytest.approx([n1s, n1l], abs=1e-9)
    assert round(n.real[0], 2) == 3.07 and round(n.real[1], 2) == 3.19
    # the printed -5.69 would make the liquid index negative
    assert 1.31e-7 * TM ** 2 - 1.54e-3 * TM - 5.69 < 0


def test_fits_positive_over_their_range():
    """Both fits give n1 > 0 and n2 > 0 on 300 .. 5000 K.  Smallest values: n1 = 0.617 (clean,
    300 K), n2 = 0.044 (aged liquid, 5000 K); asserted with margins: n1 > 0.5, n2 > 0.02."""
    T = np.linspace(300.0, 5000.0, 4701)
    for s in o.SURFACES:
        n = o.fit_index(T, s)
        assert n.real.min() > 0.5 and n.imag.min() > 0.02


# ------------------------------------------------------------------ fits against the model
def test_clean_fit_against_model(physical):
    """Clean surface, Eqs. 3.22-3.25 vs the thesis's model, 300 K .. T_boil (10 K grid).

    Measured: solid |dn1| <= 0.120 (at 300 K), liquid |dn1| <= 0.104, liquid |dn2| <= 0.179,
    liquid |dR| <= 0.027: the fits follow the model.  The solid n2 fit (Eq. 3.23) does not: it
    lies above the model everywhere, by 0.29 at 300 K growing to 1.635 at T_m, which makes the
    fit's R(T_m) = 0.803 against the model's 0.713 (dR = +0.004 .. +0.090 in the solid).
    Tolerances: 10-25 % above the measured values."""
    n, f = physical["clean"], o.fit_index(GRID, "clean")
    d, dR = f - n, r_normal(f) - r_normal(n)
    assert np.abs(d.real[SOLID]).max() < 0.135
    assert np.abs(d.real[~SOLID]).max() < 0.12
    assert np.abs(d.imag[~SOLID]).max() < 0.20
    assert np.abs(dR[~SOLID]).max() < 0.032
    # the disagreement: solid n2 fit above the model, by at most 1.64
    assert d.imag[SOLID].min() > 0.25 and d.imag[SOLID].max() < 1.7
    assert dR[SOLID].min() > 0.0 and dR[SOLID].max() < 0.095
    assert r_normal(f[GRID == TM][0]) == pytest.approx(0.803, abs=5e-4)
    assert r_normal(n[GRID == TM][0]) == pytest.approx(0.713, abs=5e-4)


def test_aged_fit_below_model(physical):
    """Aged surface, Eqs. 3.28-3.31 vs the model built as the thesis describes it (Eqs. 3.26,
    3.27 on [91]'s permittivity): the fits lie below the model everywhere in n1, n2 and R.
    Measured: R_fit - R_model in [-0.084, -0.009]; at 300 K the fit gives R = 0.540 where the
    model (and Table 3.2) give 0.615; |dn1| <= 0.807, |dn2| <= 0.896 (both at 300 K)."""
    n, f = physical["aged"], o.fit_index(GRID, "aged")
    d, dR = f - n, r_normal(f) - r_normal(n)
    assert d.real.max() < 0 and d.imag.max() < 0 and dR.max() < 0
    assert dR.min() > -0.09
    assert np.abs(d.real).max() < 0.85 and np.abs(d.imag).max() < 0.95
    assert r_normal(f[0]) == pytest.approx(0.5395, abs=5e-4)
    assert r_normal(n[0]) == pytest.approx(0.6153, abs=5e-4)


def test_aged_fit_matches_model_with_free_electron_plasma_frequency():
    """What the aged fits do agree with: the same model (Eqs. 2.24-2.26, 3.16, 3.21) with the
    free-electron omega_p of Eq. 3.19 and Gamma_0 = 7.20e15 1/s (minimax fit of this one
    parameter, docs/optics.md): max |dn| = 0.0715, max |dR| = 0.0127 over 300 K .. T_boil.
    So the thesis's aged curves come from this model with a different 300 K calibration than
    Eqs. 3.26/3.27 (R(300 K) = 0.549, not 0.615).  Tolerances 20-25 % above measured."""
    m = o.DrudeModel(o.plasma_frequency_free_electron(), 7.20e15)
    n, f = m.refractive_index(GRID), o.fit_index(GRID, "aged")
    d = f - n
    assert max(np.abs(d.real).max(), np.abs(d.imag).max()) < 0.09
    assert np.abs(r_normal(f) - r_normal(n)).max() < 0.016


# ------------------------------------------------------------------ Fresnel
def test_fresnel_matches_eqs_2_22_2_23():
    """fresnel_rs_rp from n = 1 is Eqs. 2.22/2.23 typed in the test (rel. 1e-12, round-off)."""
    theta = np.radians(np.linspace(0, 89.9, 400))
    for n in (o.N_CLEAN_REF, np.sqrt(o.EPS_AGED_REF), 1.2 + 0.8j):
        Rs, Rp = o.fresnel_reflectance(1.0, n, np.cos(theta))
        Rs0, Rp0 = rs_rp_vacuum(n, theta)
        np.testing.assert_allclose(Rs, Rs0, rtol=1e-12)
        np.testing.assert_allclose(Rp, Rp0, rtol=1e-12)


def test_fresnel_matches_real_form_a6():
    """R_s equals Appendix A's real-arithmetic form Eq. A.6/A.7 (rel. 1e-12) for an absorbing
    ambient (n^(1) = 1.3 + 0.1i) on titanium: checks the relative index m = n2/n1 (A.2)."""
    n1, n2 = 1.3 + 0.1j, 3.0 + 6.5j
    m = n2 / n1
    theta = np.radians(np.linspace(0, 89, 90))
    c = np.cos(theta)
    N, K = m.real ** 2 - m.imag ** 2 - np.sin(theta) ** 2, 2 * m.real * m.imag     # A.4
    r = np.sqrt(N ** 2 + K ** 2)
    phi = np.arccos(N / r)                                                          # A.7
    Rs_a6 = (c * c - 2 * c * np.sqrt(r) * np.cos(phi / 2) + r) / (
        c * c + 2 * c * np.sqrt(r) * np.cos(phi / 2) + r)
    Rs, _ = o.fresnel_reflectance(n1, n2, c)
    np.testing.assert_allclose(Rs, Rs_a6, rtol=1e-12)


def test_fresnel_energy_and_reciprocity_for_dielectrics():
    """For real indices (glass 1.5 / water 1.33) R + T = 1 with T from t = 1 + r_s and
    t = (1 + r_p) n1/n2 (Born & Wolf), and R is the same both ways (Stokes): round-off, 1e-12."""
    na, nb = 1.33, 1.5
    theta = np.radians(np.linspace(0, 60, 61))          # below the critical angle from nb
    ci = np.cos(theta)
    ct = np.sqrt(1 - (na / nb * np.sin(theta)) ** 2)
    rs, rp = o.fresnel_rs_rp(na, nb, ci)
    Ts = nb * ct / (na * ci) * np.abs(1 + rs) ** 2
    Tp = nb * ct / (na * ci) * np.abs((1 + rp) * na / nb) ** 2
    np.testing.assert_allclose(np.abs(rs) ** 2 + Ts, 1.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(rp) ** 2 + Tp, 1.0, atol=1e-12)
    Rs_back, Rp_back = o.fresnel_reflectance(nb, na, ct)
    np.testing.assert_allclose(Rs_back, np.abs(rs) ** 2, atol=1e-12)
    np.testing.assert_allclose(Rp_back, np.abs(rp) ** 2, atol=1e-12)


@pytest.mark.parametrize("model", ["fit", "physical"])
@pytest.mark.parametrize("surface", ["clean", "aged"])
def test_reflectivity_bounded(surface, model):
    """0 <= R_s, R_p <= 1 for T = 300 .. 5000 K (every 10 K; the physical model every 100 K)
    and every angle 0 .. 90 deg (every 0.5 deg).  Upper bound 1 + 1e-12: at 90 deg R = 1
    exactly up to round-off."""
    step = 10.0 if model == "fit" else 100.0
    T = np.arange(300.0, 5000.0 + step / 2, step)
    theta = np.radians(np.linspace(0.0, 90.0, 181))
    Rs, Rp = o.reflectivity(T[:, None], theta[None, :], surface, model)
    assert Rs.shape == Rp.shape == (T.size, theta.size)
    for R in (Rs, Rp):
        assert np.isfinite(R).all() and R.min() >= 0.0 and R.max() <= 1.0 + 1e-12


def test_normal_incidence_s_equals_p():
    """At theta = 0, R_s = R_p = ((n1-1)^2 + n2^2)/((n1+1)^2 + n2^2): the same number by
    three formulas, so round-off (rel. 1e-13) is the tolerance."""
    T = np.linspace(300.0, 5000.0, 471)
    for s in o.SURFACES:
        Rs, Rp = o.reflectivity(T, 0.0, s)
        R = o.normal_reflectivity(T, s)
        np.testing.assert_allclose(Rs, Rp, rtol=1e-13)
        np.testing.assert_allclose(R, Rs, rtol=1e-13)
        np.testing.assert_allclose(R, r_normal(o.fit_index(T, s)), rtol=1e-13)


@pytest.mark.parametrize("T", [300.0, TM, TB])
@pytest.mark.parametrize("surface", ["clean", "aged"])
def test_p_has_pseudo_brewster_minimum(surface, T):
    """R_p has an interior minimum at a large angle (pseudo-Brewster), below R_p(0) and
    R_s there, while R_s rises monotonically to 1.  Measured minima: clean 83.4/82.2/67.4 deg,
    aged 75.9/52.7/45.0 deg (300 K, T_m, T_boil); asserted: between 40 and 89 deg.  For the
    clean surface at 300 K and T_m (|n| >> 1) the minimum is at arctan|n| within 0.11 deg
    (asserted 0.2 deg)."""
    theta = np.radians(np.linspace(0.0, 90.0, 90001))
    Rs, Rp = o.reflectivity(T, theta, surface)
    i = int(np.argmin(Rp))
    assert 40.0 < np.degrees(theta[i]) < 89.0
    assert Rp[i] < Rp[0] and Rp[i] < Rs[i]
    assert np.all(np.diff(Rs) > 0)
    if surface == "clean" and T <= TM:
        n = complex(o.fit_index(T, surface))
        assert np.degrees(theta[i]) == pytest.approx(np.degrees(np.arctan(abs(n))), abs=0.2)


def test_grazing_incidence_reflects_everything():
    """R_s = R_p = 1 at 90 deg (to round-off, 1e-12), and both exceed 0.97 at 89.9 deg
    (measured >= 0.978 for both surfaces at 300 K, T_m, T_boil)."""
    for s in o.SURFACES:
        for T in (300.0, TM, TB):
            Rs, Rp = o.reflectivity(T, np.radians([89.9, 90.0]), s)
            assert Rs[1] == pytest.approx(1.0, abs=1e-12) and Rp[1] == pytest.approx(1.0, abs=1e-12)
            assert Rs[0] > 0.97 and Rp[0] > 0.97


def test_argon_versus_vacuum():
    """Argon's n = 1.00026 [158] changes the normal reflectivity by < 1e-4 (measured 8.7e-5),
    which is why the thesis treats the ambient as vacuum."""
    T = np.linspace(300.0, 5000.0, 471)
    for s in o.SURFACES:
        dR = o.normal_reflectivity(T, s) - o.normal_reflectivity(T, s, n_ambient=o.N_ARGON)
        assert np.abs(dR).max() < 1e-4


# ------------------------------------------------------------------ API
def test_scalar_in_scalar_out_and_shapes():
    """A scalar T gives a complex scalar; an array keeps its shape, for both models."""
    for model in o.MODELS:
        n = o.refractive_index(1000.0, "clean", model)
        assert np.ndim(n) == 0 and isinstance(complex(n), complex)
        assert o.refractive_index(np.full((2, 3), 1000.0), "aged", model).shape == (2, 3)


def test_bad_names_fail_with_input_error():
    with pytest.raises(InputError, match="surface"):
        o.refractive_index(300.0, surface="dirty")
    with pytest.raises(InputError, match="model"):
        o.refractive_index(300.0, model="exact")
    with pytest.raises(InputError, match="calibration"):
        o.physical_model("clean", "guess")


def test_plot_script_writes_figures(tmp_path):
    """benchmarks/plot_optics.py's main() is importable and writes its PNGs (about 2 s)."""
    pytest.importorskip("matplotlib")
    mod = load_benchmark("plot_optics")
    paths = mod.main(outdir=tmp_path)
    assert len(paths) == 2
    for p in paths:
        assert Path(p).is_file() and Path(p).stat().st_size > 10_000
