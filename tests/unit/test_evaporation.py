"""Evaporation model of thesis Sec. 2.2.2, Sec. 3.1 and Appendix B (``parsph.evaporation``).

Each test asserts a number and says where its tolerance comes from.  The references are
either literature values (Knight 1979 for the Knudsen-layer jumps, the thesis's phi_max and
p_recoil/p_s), an independent evaluation here (quadrature of Eq. 2.31, the mass balance of
Eqs. 2.28/2.30/2.34), or exact identities of the model (p_s(T_boil) = p_atm, Ma_Kn = 0 at
equilibrium).  The four corrections to printed equations are each pinned by a test that the
printed form fails.
"""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize_scalar
from scipy.special import erfc

from parsph import evaporation as ev
from parsph.errors import InputError
from tests.helpers import load_benchmark

TI, AR = ev.TITANIUM, ev.ARGON
GAMMA = 5.0 / 3.0


@pytest.fixture(scope="module")
def table():
    return ev.EvaporationTable()


# ------------------------------------------------------------------ constants (Sec. 3.1)
def test_thesis_constants():
    # exact: the defaults are the numbers printed in Sec. 3.1 and Secs. 7.3/7.4
    assert (TI.T_boil, TI.h_vap0, TI.T_crit, TI.atomic_mass) == (3558.0, 9.7e6, 11790.0, 47.87)
    assert TI.gamma == AR.gamma == GAMMA
    assert (AR.atomic_mass, AR.p, AR.T) == (39.95, 101325.0, 300.0)
    # m_A h_vap0 / k_B, the temperature scale of Eq. 2.33; 1e-9 covers nothing but rounding
    assert TI.B == pytest.approx(47.87 * 1.66053906660e-27 * 9.7e6 / 1.380649e-23, rel=1e-12)
    assert TI.B == pytest.approx(55847.1, abs=0.1)


# ------------------------------------------------------------------ Clausius-Clapeyron
def test_saturation_pressure_is_p_atm_at_boiling_exactly():
    # exact: both terms of the bracket of Eq. 2.33 cancel bit for bit at T_s = T_boil
    assert float(ev.saturation_pressure(3558.0)) == 101325.0
    assert ev.boiling_temperature(101325.0) == 3558.0


def test_h_vap_eq_2_32():
    # exact formula; 1e-14 relative is float rounding
    assert float(ev.h_vap(0.5 * TI.T_crit)) == pytest.approx(9.7e6 * math.sqrt(0.75), rel=1e-14)
    assert float(ev.h_vap(TI.T_crit)) == 0.0
    assert float(ev.h_vap(3558.0)) == pytest.approx(9.2475e6, rel=1e-4)  # 4 printed digits


def test_clausius_clapeyron_closed_form_is_the_integral_of_eq_2_31():
    """Eq. 2.33 with the corrected (+) sign of the arcsin term equals the quadrature of
    Eq. 2.31 with Eq. 2.32; the printed (-) sign does not."""
    B, Tb, Tc = TI.B, TI.T_boil, TI.T_crit
    for T in (1500.0, 3000.0, 4000.0, 6000.0, 10000.0):
        ref = quad(lambda t: B * math.sqrt(1 - (t / Tc) ** 2) / t ** 2, Tb, T,
                   epsabs=0.0, epsrel=1e-13)[0]
        got = math.log(float(ev.saturation_pressure(T)) / 101325.0)
        # 1e-11 relative: quad's requested 1e-13 plus the rounding of ln of p ~ 1e-5..1e7
        assert got == pytest.approx(ref, rel=1e-11)
        us, ub = T / Tc, Tb / Tc
        printed = -B * (math.sqrt(1 - us * us) / T - math.sqrt(1 - ub * ub) / Tb
                        - (math.asin(us) - math.asin(ub)) / Tc)
        assert abs(printed - ref) > 0.1  # the printed sign is off by > 10 % in p_s
    # at 4000 K the printed sign would give p_s 45 % larger (exp(2.018 - 1.643))
    us, ub = 4000.0 / Tc, Tb / Tc
    printed = -B * (math.sqrt(1 - us * us) / 4000.0 - math.sqrt(1 - ub * ub) / Tb
                    - (math.asin(us) - math.asin(ub)) / Tc)
    ratio = math.exp(printed) * 101325.0 / float(ev.saturation_pressure(4000.0))
    assert ratio == pytest.approx(1.455, abs=0.001)  # 3 digits quoted in the docs


def test_boiling_temperature_inverts_eq_2_33():
    for p_atm in (0.01, 0.1, 0.5, 2.0, 10.0):
        T = ev.boiling_temperature(p_atm * 101325.0)
        # brentq to xtol 1e-12 K: p_s back to ~1e-13 relative; 1e-10 leaves margin
        assert float(ev.saturation_pressure(T)) == pytest.approx(p_atm * 101325.0, rel=1e-10)
    # regression of the values in docs/evaporation.md, 0.01 K = their quoted digits
    assert ev.boiling_temperature(0.1 * 101325.0) == pytest.approx(3086.24, abs=0.01)
    assert ev.boiling_temperature(10 * 101325.0) == pytest.approx(4212.20, abs=0.01)


# ------------------------------------------------------------------ Knudsen layer
def test_knight_jumps_at_sonic():
    """Knight (1979), gamma = 5/3, Ma_Kn = 1: T_Kn/T_s = 0.669, rho_Kn/rho_s = 0.308
    (READING_NOTES quotes 0.307; both round Knight's 0.3081)."""
    rT = float(ev.temperature_jump(1.0))
    rr = float(ev.density_jump(1.0))
    # 1e-3: the literature values carry three digits
    assert rT == pytest.approx(0.669, abs=1e-3)
    assert rr == pytest.approx(0.3075, abs=1e-3)
    # the values this code gets, to 1e-10 (regression; the formulas are closed form)
    assert rT == pytest.approx(0.6691164507, abs=1e-10)
    assert rr == pytest.approx(0.3081449039, abs=1e-10)
    assert float(ev.pressure_jump(1.0)) == pytest.approx(rr * rT, rel=1e-15)


def test_speed_ratio_needs_the_square_root_of_eq_2_37():
    # exact: S_Kn = sqrt(gamma/2) Ma_Kn
    assert float(ev.speed_ratio(1.0)) == pytest.approx(math.sqrt(5.0 / 6.0), rel=1e-15)
    # the printed S = (gamma/2) Ma gives T_Kn/T_s = 0.693 (not Knight's 0.669) and
    # phi(Ma=1) = 0.897 (not the thesis's 0.82): 3-digit values quoted in the docs
    S = np.float64(5.0 / 6.0)
    sq = ev._sqrt_temperature_jump(S, GAMMA)
    phi = math.sqrt(2 * math.pi * GAMMA) * ev._density_jump(S, sq) * sq
    assert sq * sq == pytest.approx(0.693, abs=5e-4)
    assert phi == pytest.approx(0.897, abs=5e-4)


def test_jumps_vanish_at_equilibrium():
    # exact at Ma = 0: no jump, no net flux
    assert float(ev.temperature_jump(0.0)) == 1.0
    assert float(ev.density_jump(0.0)) == pytest.approx(1.0, rel=1e-15)
    assert float(ev.evaporation_coefficient(0.0)) == 0.0
    assert float(ev.condensation_factor_beta(0.0)) == pytest.approx(1.0, rel=1e-15)


def test_phi_max_and_shape():
    """phi (Eq. 2.44) peaks at 0.8196 at Ma = 0.879 (thesis: phi_max = 0.82, Fig. 2.11), then
    falls by 0.5 % to 0.8157 at Ma = 1."""
    res = minimize_scalar(lambda m: -float(ev.evaporation_coefficient(m)), bounds=(0.5, 1.0),
                          method="bounded", options={"xatol": 1e-9})
    phi_max, ma_peak = -res.fun, res.x
    # 1e-6 on phi: the maximum is flat, so xatol 1e-9 in Ma puts phi within ~1e-15
    assert phi_max == pytest.approx(0.819610, abs=1e-6)
    assert ma_peak == pytest.approx(0.8792, abs=1e-4)  # xatol 1e-9, 4 digits quoted
    assert phi_max == pytest.approx(0.82, abs=0.005)   # the thesis rounds to 2 digits
    assert float(ev.evaporation_coefficient(1.0)) == pytest.approx(0.815681, abs=1e-6)
    # strictly increasing up to the peak, decreasing after it, by less than 0.5 %
    M = np.linspace(0.0, 1.0, 20001)
    phi = ev.evaporation_coefficient(M)
    up = M <= ma_peak
    assert np.all(np.diff(phi[up]) > 0.0)
    assert np.all(np.diff(phi[~up]) < 0.0)
    assert 1.0 - phi[-1] / phi_max == pytest.approx(0.0048, abs=1e-4)


def test_beta_of_eq_2_35_closes_the_mass_balance():
    """With Knight's beta- (Eq. 2.35 plus its lost factor exp(S^2) rho_s/rho_Kn
    sqrt(T_s/T_Kn)), j+ - j- of Eqs. 2.30 and 2.34 is j_net = phi j+ (Eq. 2.28)."""
    M = np.linspace(0.0, 1.0, 101)
    S = np.sqrt(GAMMA / 2) * M
    rT, rr, phi = ev.temperature_jump(M), ev.density_jump(M), ev.evaporation_coefficient(M)
    F = ev.condensation_factor_F(M)
    np.testing.assert_allclose(F, np.exp(-S * S) - np.sqrt(np.pi) * S * erfc(S), rtol=1e-13)
    beta = ev.condensation_factor_beta(M)
    # j-/j+ = (p_Kn/p_s) sqrt(T_s/T_Kn) beta F = rr sqrt(rT) beta F; 1e-12: round-off only
    np.testing.assert_allclose(rr * np.sqrt(rT) * beta * F, 1.0 - phi, rtol=1e-12, atol=1e-14)
    printed = (2 * S[-1] ** 2 + 1) - np.sqrt(np.pi) * S[-1] / np.sqrt(rT[-1])
    assert beta[-1] == pytest.approx(6.2863, abs=1e-4)  # 4 digits quoted in the docs
    assert printed < 0.7                                 # printed 2.35: 0.689, 9x too small


# ------------------------------------------------------------------ recoil pressure
def test_recoil_pressure_ratio_limits():
    # exact at equilibrium: Eq. 2.46 with p_Kn = p_s, phi = 0 gives p_s
    assert float(ev.recoil_pressure_ratio(0.0)) == pytest.approx(1.0, rel=1e-15)
    r1 = float(ev.recoil_pressure_ratio(1.0))
    assert 0.55 <= r1 <= 0.56                     # the thesis's "0.56 p_s" (Sec. 2.2.2)
    assert r1 == pytest.approx(0.555581, abs=1e-6)  # this code, 6 digits quoted
    # p_Kn/p_s from the ideal gas (B.12, B.13) is rr*rT; the printed sqrt(rT) would give 0.5577
    rT, rr, phi = 0.6691164507, 0.3081449039, 0.8156806362
    assert 0.5 * (1 + 0.5 * (1 - phi) * (1 + rr * math.sqrt(rT))) == pytest.approx(0.5577, abs=1e-4)
    M = np.linspace(0.0, 1.0, 2001)
    r = ev.recoil_pressure_ratio(M)
    assert r.min() == pytest.approx(0.555444, abs=1e-5)  # at Ma = 0.957; grid step 5e-4
    # cross-check: Knight's momentum flux p_Kn (1 + gamma Ma^2) agrees within 1.3 %
    # (measured: 1.28 % below it at Ma = 0.19, 1.05 % above it at Ma = 1)
    dev = r / ev.momentum_flux_ratio(M) - 1
    assert np.max(np.abs(dev)) < 0.013
    assert dev[-1] == pytest.approx(0.0105, abs=1e-4)


# ------------------------------------------------------------------ Rankine-Hugoniot, flow state
def test_rankine_hugoniot():
    T = np.array([3000.0, 4000.0, 6000.0])
    # exact: no flow, no pressure jump
    np.testing.assert_array_equal(ev.pressure_ratio_rh(0.0, T), 1.0)
    M = np.linspace(0.0, 1.0, 1001)
    assert np.all(np.diff(ev.pressure_ratio_rh(M, 4000.0)) > 0.0)  # monotone: unique root
    # c_Kn/c_a of Eq. 2.41 is the ratio of the sound speeds of Eq. 2.42
    c = ev.sound_speed_ratio(1.0, 4000.0)
    ref = (ev.sound_speed(4000.0 * ev.temperature_jump(1.0), 47.87, GAMMA)
           / ev.sound_speed(300.0, 39.95, GAMMA))
    assert float(c) == pytest.approx(float(ref), rel=1e-14)


def test_choke_temperature(table):
    T_ch = ev.choke_temperature()
    # the intersection at Ma = 1: both pressure ratios agree to brentq's 1e-12 K
    assert float(ev.pressure_ratio_rh(1.0, T_ch)) == pytest.approx(
        float(ev.pressure_ratio_cc(T_ch)), rel=1e-10)
    assert T_ch == pytest.approx(5278.92, abs=0.01)  # regression, 2 decimals quoted
    assert table.T_choke == T_ch
    # lower ambient pressure, or hotter ambient gas: choked earlier
    assert ev.choke_temperature(gas=ev.AmbientGas(p=0.1 * 101325.0)) == pytest.approx(4193.62,
                                                                                       abs=0.01)
    assert ev.choke_temperature(gas=ev.AmbientGas(T=1000.0)) < T_ch


def test_mach_number_from_the_intersection(table):
    T = table.T
    Ma = table.values[ev.FIELDS.index("mach")]
    assert np.all(Ma[T <= 3558.0] == 0.0)          # exact: no net evaporation
    assert np.all(Ma[T >= table.T_choke] == 1.0)   # exact: choked
    assert np.all(np.diff(Ma) >= 0.0)
    mid = (T > 3558.0) & (T < table.T_choke)
    # residual of Eq. 2.45: bisection to 2^-60 in Ma, so only the rounding of the logs
    # (|ln p| < 5, ~1e-15) remains; 1e-12 leaves margin
    res = np.log(ev.pressure_ratio_rh(Ma[mid], T[mid])) - np.log(ev.pressure_ratio_cc(T[mid]))
    assert np.max(np.abs(res)) < 1e-12
    # continuous at the choke temperature: 1e-6 below it Ma is within 1e-6 of 1
    assert float(ev.mach_number(table.T_choke - 1e-6)) == pytest.approx(1.0, abs=1e-6)
    assert float(ev.mach_number(4000.0)) == pytest.approx(0.254047, abs=1e-6)  # regression


def test_linear_mach_model():
    T = np.array([3000.0, 3558.0, 4000.0, 5000.0, 5278.915492138245, 6000.0])
    lin = ev.mach_number(T, model="linear")
    ex = ev.mach_number(T)
    np.testing.assert_array_equal(lin[[0, 1, 5]], [0.0, 0.0, 1.0])
    # the thesis's linear reading of Fig. 3.1 is within 0.007 of the intersection
    assert np.max(np.abs(lin - ex)) < 0.007
    assert float(lin[2]) == pytest.approx((4000 - 3558) / (ev.choke_temperature() - 3558),
                                          rel=1e-14)


# ------------------------------------------------------------------ fluxes in T
def test_fluxes_and_pressures_in_temperature(table):
    T = table.T
    v = {f: table.values[i] for i, f in enumerate(ev.FIELDS)}
    assert np.all(v["j_net"] >= 0.0)
    assert np.all(v["j_net"][T <= 3558.0] == 0.0)       # exact: phi = 0
    assert np.all(v["q_vap"][T <= 3558.0] == 0.0)
    assert np.all(v["dp_recoil"][T <= 3558.0] == 0.0)
    # j_net = phi j+ (Eq. 2.28), 1e-14: the same products in another order
    np.testing.assert_allclose(v["j_net"], v["phi"] * ev.evaporation_flux(T), rtol=1e-14)
    # p_recoil = p_s below boiling (equilibrium), p_a at it, and rises everywhere on the grid
    np.testing.assert_allclose(v["p_recoil"][T <= 3558.0], v["p_sat"][T <= 3558.0], rtol=1e-15)
    assert v["p_recoil"][T == 3558.0][0] == 101325.0
    assert np.all(np.diff(v["p_recoil"]) > 0.0)
    # q_vap rises from T_boil to its peak at 9963 K, where h_vap -> 0 near T_crit takes over
    hot = T >= 3558.0
    i_peak = int(np.argmax(v["q_vap"]))
    assert T[i_peak] == pytest.approx(9963.0, abs=1.0)   # grid step 1 K
    assert np.all(np.diff(v["q_vap"][hot & (T <= T[i_peak])]) > 0.0)
    # j_net rises up to 11725 K (grid step 1 K): p_s's growth B sqrt(1-u^2)/T^2 -> 0 at T_crit
    assert T[int(np.argmax(v["j_net"]))] == pytest.approx(11725.0, abs=1.0)


def test_key_values():
    """The table of docs/evaporation.md (regression; digits as quoted there)."""
    s = ev.evaporation_state(np.array([4000.0, 5000.0, 6000.0]))
    np.testing.assert_allclose(s["p_recoil"], [3.5951e5, 3.8647e6, 2.0044e7], rtol=1e-4)
    np.testing.assert_allclose(s["phi"], [0.54263, 0.81897, 0.81568], atol=1e-5)
    np.testing.assert_allclose(s["j_net"], [136.10, 2433.2, 11500.0], rtol=1e-4)
    np.testing.assert_allclose(s["q_vap"], [1.2419e9, 2.1375e10, 9.6025e10], rtol=1e-4)


# ------------------------------------------------------------------ table
def test_table_grid(table):
    assert table.T0 == 300.0 and table.T_end == 11790.0 and table.T.size == 11491
    assert 3558.0 in table.T            # T_boil(p_a) is a node: the kink is exact
    low = ev.EvaporationTable(gas=ev.AmbientGas(p=0.5 * 101325.0), dT=0.7)
    k = round((low.T_boil - low.T0) / 0.7)
    assert low.T[k] == low.T_boil and low.T0 <= 300.0 < low.T0 + 0.7


def test_table_interpolation_error(table):
    """Linear interpolation on the 1 K grid against direct evaluation, 20000 random T.

    Bounds (measured, on 4e5 points: 3.0e-3, 5.1e-4, 4.6e-5, 1.1e-6): the first cell above
    T_boil carries the curvature of Ma(T) where the relative size of j_net is tiny; above it
    the worst is the same curvature one cell later; Ma has its kink at the choke temperature;
    p_recoil is smooth.
    """
    rng = np.random.default_rng(7)
    T = np.concatenate([rng.uniform(3558.0, 3559.0, 2000), rng.uniform(3559.0, 11700.0, 18000)])
    got, ref = table.state(T), table.direct(T)
    first = T < 3559.0

    def rel(f, m):
        return np.max(np.abs(got[f][m] - ref[f][m]) / np.abs(ref[f][m]))

    assert max(rel(f, first) for f in ("j_net", "q_vap", "phi", "dp_recoil")) < 3.5e-3
    assert max(rel(f, ~first) for f in ("j_net", "q_vap", "phi", "dp_recoil")) < 6e-4
    assert rel("mach", ~first) < 5e-5
    assert rel("p_recoil", slice(None)) < 2e-6
    # exact at the nodes (the table is direct evaluation there)
    nodes = table.T[::997]
    for f in ev.FIELDS:
        np.testing.assert_allclose(table.lookup(f, nodes), table.direct(nodes)[f], rtol=1e-15)


def test_numba_lookup_matches_numpy(table):
    T0, inv_dT, values = table.kernel_arrays()
    T = np.random.default_rng(3).uniform(200.0, 12000.0, 5000)  # also outside the grid
    for f in ("phi", "dp_recoil", "q_vap"):
        i = table.field_index(f)
        out = ev.table_lookup_many(T, T0, inv_dT, values, i, np.empty_like(T))
        # the same arithmetic in another order: 1e-14 relative
        np.testing.assert_allclose(out, table.lookup(f, T), rtol=1e-14, atol=0.0)
    i = table.field_index("p_recoil")
    assert ev.table_lookup(100.0, T0, inv_dT, values, i) == values[i, 0]       # clamped
    assert ev.table_lookup(1e5, T0, inv_dT, values, i) == values[i, -1]        # clamped
    assert math.isnan(ev.table_lookup(math.nan, T0, inv_dT, values, i))
    assert ev.table_lookup(3558.0, T0, inv_dT, values, i) == 101325.0          # a node


# ------------------------------------------------------------------ bad input
def test_bad_temperatures_raise(table):
    bad = np.array([3000.0, -1.0, 0.0, np.nan, np.inf, 4000.0])
    with pytest.raises(ValueError, match=r"4 of 6 values.*") as err:
        ev.evaporation_state(bad)
    assert "0 K < T <= 11790 K" in str(err.value)
    assert isinstance(err.value, InputError)   # exit status 2 from the command line
    with pytest.raises(ValueError, match=r"1 of 1 values"):
        ev.saturation_pressure(12000.0)        # above T_crit: Eq. 2.33 undefined
    with pytest.raises(ValueError, match=r"3 of 3 values") as err:
        table.lookup("phi", [np.nan, -5.0, 0.0])
    assert "T > 0 K" in str(err.value) and "300 K to 11790 K" in str(err.value)
    # above the grid is not an error for the table: end values hold
    assert float(table.lookup("phi", 20000.0)) == table.values[table.field_index("phi"), -1]


def test_bad_mach_and_constants_raise():
    with pytest.raises(ValueError, match=r"0 <= Ma_Kn <= 1.*2 of 3 values"):
        ev.evaporation_coefficient([0.5, 1.2, -0.1])
    with pytest.raises(ValueError, match="T_boil"):
        ev.Metal(T_boil=12000.0)
    with pytest.raises(ValueError, match="p"):
        ev.AmbientGas(p=0.0)
    with pytest.raises(ValueError, match="field"):
        ev.EvaporationTable(dT=50.0).lookup("pressure", 4000.0)
    with pytest.raises(ValueError, match="T_max"):
        ev.EvaporationTable(T_max=3000.0)


def test_another_metal():
    """Any constants can be passed (here iron-like numbers chosen for the test only)."""
    fe = ev.Metal(name="iron-like", T_boil=3134.0, h_vap0=6.3e6, T_crit=9250.0,
                  atomic_mass=55.85)
    assert float(ev.saturation_pressure(3134.0, fe)) == 101325.0  # exact, as for titanium
    tab = ev.EvaporationTable(fe, dT=5.0)
    assert tab.T_boil == 3134.0 and 3134.0 < tab.T_choke < fe.T_crit
    assert float(tab.lookup("mach", tab.T_choke + 10.0)) == 1.0


def test_plot_script_writes_its_figures(tmp_path):
    """benchmarks/plot_evaporation.py is importable and writes its three figures (about 2 s)."""
    import os

    mod = load_benchmark("plot_evaporation")
    out = mod.main(outdir=str(tmp_path), with_timings=False, quiet=True)
    for f in out["figures"].values():
        assert os.path.getsize(f) > 10_000   # a real PNG, not an empty canvas
    # the same key numbers as the tests above (exact: the same functions)
    assert out["values"]["T_choke"] == ev.choke_temperature()
