"""Material laws: pure functions of temperature, chosen by name.

A material answers ``value(name, T)`` for each property it has; :meth:`Material.check` tells a
physics which of the properties it needs are missing, so a scene fails before its first step
instead of in a kernel.  Materials register with :func:`register` and are picked by name with
:func:`get`:

* ``constant`` (:class:`Constant`): constant properties, optionally with a melting point and a
  latent heat and separate liquid properties (:class:`Constant` with ``T_melt``), for the
  validation cases;
* ``titanium`` (:class:`Titanium`): pure titanium, thesis Chapter 3 (density 3.1, heat capacity
  3.2-3.10, conductivity 3.12-3.13 and a fit for the solid, surface tension 3.15, viscosity,
  emissivity, transition temperatures and latent heats of Sec. 3.1).

Besides ``value``, a material states its phase transitions (``transitions``: ``(T, h)``
pairs of transition temperature [K] and latent heat [J/kg], used by the effective heat
capacity of Eqs. 4.52-4.57), its melting point ``T_melt`` (None when it does not melt) and the
temperature range its laws hold in (``T_range``; :meth:`Material.check_range` stops a run whose
temperatures leave it).
"""
import numpy as np

from .errors import InputError

PROPERTY_UNITS = {
    "rho": "kg/m^3", "cp": "J/(kg K)", "k": "W/(m K)", "eta": "Pa s", "sigma": "N/m",
    "sigma_T": "N/(m K)",
}


class Material:
    """Base class: ``name`` and :meth:`value`."""

    name = "material"
    properties = ()
    transitions = ()          # ((T_transition [K], latent heat [J/kg]), ...) in rising T
    T_melt = None             # melting point [K]; None: the material does not melt
    T_range = (0.0, np.inf)   # temperatures [K] its laws hold in (open at 0 K)

    def has(self, prop):
        return prop in self.properties

    def value(self, prop, T=None, n=None):
        raise NotImplementedError

    def check_range(self, T, where):
        """Raise InputError if a temperature is outside ``T_range`` (or not finite), naming how
        many particles and the range; ``T`` is an array of temperatures [K]."""
        lo, hi = self.T_range
        T = np.asarray(T, float)
        bad = ~np.isfinite(T) | (T <= lo) | (T > hi)
        if bad.any():
            n = int(bad.sum())
            worst = T[bad]
            raise InputError(
                f"{where} (material '{self.name}')",
                f"temperatures in ({lo:g}, {hi:g}] K, where its material laws hold",
                f"{n} particle(s) outside it (from {np.nanmin(worst):.6g} to {np.nanmax(worst):.6g} K)"
                if np.isfinite(worst).any() else f"{n} particle(s) with a non-finite temperature")

    def check(self, needed, physics, where):
        for prop in needed:
            if not self.has(prop):
                unit = PROPERTY_UNITS.get(prop, "")
                raise InputError(
                    f"{where}.material '{self.name}'",
                    f"property '{prop}'{' [' + unit + ']' if unit else ''} needed by physics "
                    f"'{physics}'", f"a material with only {sorted(self.properties)}")


class Constant(Material):
    """Constant properties given as keywords, e.g. ``Constant('unit', rho=1, cp=1, k=1)``.

    A melting point makes it a two-phase material with a latent heat and, optionally, its own
    liquid properties (the solid's where not given)::

        Constant("ti-like", rho=4318, cp=800, k=31, T_melt=1943, h_melt=303.97e3,
                 liquid=dict(cp=967, k=31.3))

    (the properties switch at ``T_melt``; the latent heat enters through the effective heat
    capacity of the heat physics, Eqs. 4.52-4.57).  Constant laws hold at any temperature
    (validation cases use scaled ones, zero and negative included); ``T_range=(lo, hi)`` narrows
    that."""

    T_range = (-np.inf, np.inf)
    constant = True     # no property depends on T (with T_melt: piecewise constant)

    def __init__(self, name="constant", T_melt=None, h_melt=None, liquid=None, T_range=None,
                 **props):
        self.name = name
        if T_range is not None:
            lo, hi = (float(v) for v in T_range)
            if not lo < hi:
                raise InputError(f"material '{name}'.T_range", "(lo, hi) with lo < hi", T_range)
            self.T_range = (lo, hi)
        self.props = self._checked(props, name)
        self.liquid = dict(self.props)
        self.properties = tuple(self.props)
        if T_melt is None:
            if h_melt is not None or liquid:
                raise InputError(f"material '{name}'.T_melt",
                                 "a melting point when h_melt or liquid properties are given", None)
            return
        self.T_melt = self._checked({"T_melt": T_melt}, name)["T_melt"]
        if h_melt is None:
            raise InputError(f"material '{name}'.h_melt", "a latent heat of melting [J/kg] >= 0", None)
        h = float(h_melt)
        if not np.isfinite(h) or h < 0:
            raise InputError(f"material '{name}'.h_melt", "a finite latent heat [J/kg] >= 0", h_melt)
        self.transitions = ((self.T_melt, h),)
        extra = self._checked(dict(liquid or {}), name + ".liquid")
        unknown = set(extra) - set(self.props)
        if unknown:
            raise InputError(f"material '{name}'.liquid", f"properties among {sorted(self.props)}",
                             sorted(unknown))
        self.liquid.update(extra)

    SIGNED = ("sigma_T",)   # properties that may be zero or negative (dsigma/dT)

    @staticmethod
    def _checked(props, name):
        out = {}
        for key, val in props.items():
            try:
                v = float(val)
            except (TypeError, ValueError):
                v = float("nan")
            if key in Constant.SIGNED and np.isfinite(v):
                out[key] = v
                continue
            if not np.isfinite(v) or v <= 0:
                raise InputError(f"material '{name}'.{key}", "a finite positive number", val)
            out[key] = v
        return out

    def value(self, prop, T=None, n=None):
        if n is None:
            n = 1 if T is None else np.shape(T)[0]
        if self.T_melt is None or T is None or self.liquid[prop] == self.props[prop]:
            return np.full(n, self.props[prop])
        return np.where(np.asarray(T, float) > self.T_melt, self.liquid[prop], self.props[prop])

    def __repr__(self):
        text = ", ".join(f"{k}={v:g}" for k, v in self.props.items())
        if self.T_melt is not None:
            text += f", T_melt={self.T_melt:g}, h_melt={self.transitions[0][1]:g}"
        return f"Constant({self.name!r}, {text})"


_REGISTRY = {}


def register(name, factory):
    _REGISTRY[name] = factory


def get(name, **kwargs):
    """The material registered as ``name``."""
    if name not in _REGISTRY:
        raise InputError("material", f"one of {sorted(_REGISTRY)}", repr(name))
    return _REGISTRY[name](**kwargs)


register("constant", lambda **kw: Constant(**kw))




# --- titanium (thesis Chapter 3) -----------------------------------------------------------
R_GAS = 8.314462618          # J/(mol K)
L_SOMMERFELD = 2.45e-8       # W Ohm / K^2, the Sommerfeld Lorenz number L_e,0 (Sec. 3.4)

#: transition temperatures [K] and latent heats [J/kg] (Sec. 3.1)
TI_T_CRYST = 1166.0
TI_T_MELT = 1943.0
TI_T_BOIL = 3558.0
TI_T_CRIT = 11790.0
TI_H_CRYST = 87.12e3
TI_H_MELT = 303.97e3
TI_H_VAP0 = 9700e3
TI_MOLAR_MASS = 47.87e-3     # kg/mol
TI_DEBYE = 375.0             # K, Theta_D(298 K) of Eq. 3.4

# Table 3.1: rho = A0 + A1 T + A2 T^2 + A3 T^3 for alpha (200 K < T <= T_cryst), beta
# (T_cryst < T <= T_m) and liquid (T > T_m); the table's "o" entries are zeros.
_TI_RHO = np.array(((4546.26, -1.05568e-1, -3.47491e-5, 8.16976e-9),
                    (4471.86, 4.06497e-2, -1.14497e-4, 2.03179e-8),
                    (4580.00, -0.2260, 0.0, 0.0)))


def titanium_density(T):
    """Density of titanium [kg/m^3], Eq. 3.1 with Table 3.1 (4512 at 300 K, 3776 at T_boil)."""
    T = np.asarray(T, float)
    phase = np.where(T <= TI_T_CRYST, 0, np.where(T <= TI_T_MELT, 1, 2))
    a = _TI_RHO[phase]
    return a[..., 0] + T * (a[..., 1] + T * (a[..., 2] + T * a[..., 3]))


# Gauss-Legendre nodes on [0, 1] for the Debye integral of Eq. 3.6 (its integrand is smooth
# on [0, x]; 24 nodes give the function to 1e-15 for the x = Theta_D/T > 0.05 used here)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


def debye_function(x):
    """D(x) = 3/x^3 int_0^x y^3/(e^y - 1) dy (Eq. 3.6), vectorised; D(0) = 1."""
    x = np.atleast_1d(np.asarray(x, float))
    y = np.multiply.outer(x, _GL_X)                          # (n, 24) nodes on [0, x]
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(y > 0, y ** 3 / np.expm1(y), 0.0)
        out = 3.0 / x ** 2 * (f @ _GL_W)                     # 3/x^3 * x * sum(w f)
    return np.where(x > 1e-8, out, 1.0)


def titanium_cp(T):
    """Specific heat capacity of titanium [J/(kg K)] without latent heat, Eqs. 3.2-3.10.

    alpha (T < T_cryst): (3 R C(Theta_D/T) + 6.40e-3 T + exp(-9.21 + 10.23 T/1000)) / M with the
    Debye term C(x) = 4 D(x) - 3x/(e^x - 1) (3.4-3.6), the electronic and vibrational term 3.7 and
    the magnetic term 3.8 (T in kK in its exponent, READING_NOTES); beta (T_cryst <= T <= T_m):
    (28.66 - 7.28e-3 T + 6.25e-6 T^2) / M (3.9); liquid: 46.29 J/(mol K) / M = 967 J/(kg K) (3.10).
    """
    T = np.asarray(T, float)
    x = TI_DEBYE / T
    debye = 3.0 * R_GAS * (4.0 * debye_function(x).reshape(np.shape(T)) - 3.0 * x / np.expm1(x))
    alpha = (debye + 6.40e-3 * T + np.exp(-9.21 + 10.23e-3 * T)) / TI_MOLAR_MASS
    beta = (28.66 - 7.28e-3 * T + 6.25e-6 * T * T) / TI_MOLAR_MASS
    liquid = 46.29 / TI_MOLAR_MASS
    return np.where(T < TI_T_CRYST, alpha, np.where(T <= TI_T_MELT, beta, liquid))


def titanium_resistivity(T):
    """Electrical resistivity of liquid titanium [Ohm m], Eq. 3.12 (printed in micro-Ohm m)."""
    d = np.asarray(T, float) - TI_T_MELT
    return 1e-6 * (1.672 + 1.589e-4 * d + 6.776e-9 * d * d)


#: recommended thermal conductivity of solid titanium [W/(m K)] used for the solid fit: the
#: values of Ho, Powell & Liley's recommended curve (J. Phys. Chem. Ref. Data 1, 279, 1972,
#: thesis ref. [160]) at 200-1200 K as tabulated in the CRC Handbook ("Thermal conductivity of
#: metals as a function of temperature").  They were entered from that table without the source
#: at hand here (the thesis's own fit, Eq. 3.14, is garbled in the text): check them before
#: quantitative use of solid-phase conduction.
TI_K_SOLID_DATA = ((200.0, 24.5), (300.0, 21.9), (400.0, 20.4), (500.0, 19.7), (600.0, 19.4),
                   (800.0, 19.7), (1000.0, 20.7), (1200.0, 22.0))


def titanium_k_liquid(T):
    """k = 1.1 L_e,0 T / rho_e (Eq. 3.13 with 3.12): 31.3 W/(m K) at T_m."""
    T = np.asarray(T, float)
    return 1.1 * L_SOMMERFELD * T / titanium_resistivity(T)


def _fit_k_solid():
    """Least-squares fit k_s(T) = c0 + c1 T + c2 T^2 + c3 / T to TI_K_SOLID_DATA with k_s(T_m)
    equal to the liquid law (Eq. 3.13) at T_m, so k is continuous at melting."""
    T, k = (np.array(v) for v in zip(*TI_K_SOLID_DATA))
    basis = lambda t: np.stack([np.ones_like(t), t, t * t, 1.0 / t], axis=-1)  # noqa: E731
    A, b = basis(T), k
    c = basis(np.array([TI_T_MELT]))[0]
    k_m = float(titanium_k_liquid(TI_T_MELT))
    # minimise |A x - b|^2 subject to c . x = k_m (KKT system)
    kkt = np.zeros((5, 5))
    kkt[:4, :4] = 2.0 * A.T @ A
    kkt[:4, 4] = c
    kkt[4, :4] = c
    rhs = np.concatenate([2.0 * A.T @ b, [k_m]])
    return np.linalg.solve(kkt, rhs)[:4]


TI_K_SOLID_COEFFS = _fit_k_solid()


def titanium_k(T):
    """Thermal conductivity of titanium [W/(m K)]: the solid fit ``TI_K_SOLID_COEFFS`` (see
    :func:`_fit_k_solid`, in place of the garbled Eq. 3.14) up to T_m, Eq. 3.13 above."""
    T = np.asarray(T, float)
    c0, c1, c2, c3 = TI_K_SOLID_COEFFS
    solid = c0 + T * (c1 + T * c2) + c3 / T
    return np.where(T <= TI_T_MELT, solid, titanium_k_liquid(T))


TI_SIGMA_T = -2.38e-4   # dsigma/dT of Eq. 3.15 [N/(m K)] (printed "K^-1": the unit lost N/m)


def titanium_sigma(T):
    """Surface tension [N/m], Eq. 3.15: 1.64 - 2.38e-4 (T - T_m)."""
    return 1.64 + TI_SIGMA_T * (np.asarray(T, float) - TI_T_MELT)


class Titanium(Material):
    """Pure titanium in argon at 1 atm (thesis Chapter 3).

    Properties (functions of T [K]): ``rho`` (the SPH density, constant: the thesis's
    simulations are density invariant, Sec. 3.2; default 4318 kg/m^3, the liquid density of its
    Sec. 6.2.3.6; the law of Eq. 3.1 is :func:`titanium_density` and ``density(T)``), ``cp``
    (3.2-3.10, without latent heat), ``k`` (solid fit, 3.13), ``sigma`` (3.15), ``eta`` (3.3e-3
    Pa s) and ``emissivity`` (0.5; both temperature independent, Sec. 3.1).  Transitions: alpha
    to beta at 1166 K (87.12 kJ/kg) and melting at 1943 K (303.97 kJ/kg).  Valid from 200 K (the
    lower end of Table 3.1) to 5000 K (the upper end of the resistivity law 3.12)."""

    name = "titanium"
    properties = ("rho", "cp", "k", "eta", "sigma", "sigma_T", "emissivity")
    transitions = ((TI_T_CRYST, TI_H_CRYST), (TI_T_MELT, TI_H_MELT))
    T_melt = TI_T_MELT
    T_boil = TI_T_BOIL
    T_range = (200.0, 5000.0)
    molar_mass = TI_MOLAR_MASS
    h_vap0 = TI_H_VAP0
    T_crit = TI_T_CRIT

    def __init__(self, rho=4318.0, eta=3.3e-3, emissivity=0.5):
        self.consts = Constant._checked(dict(rho=rho, eta=eta, emissivity=emissivity), self.name)
        self.consts["sigma_T"] = TI_SIGMA_T   # dsigma/dT of Eq. 3.15 [N/(m K)]

    @staticmethod
    def density(T):
        return titanium_density(T)

    def value(self, prop, T=None, n=None):
        if prop in self.consts:
            if n is None:
                n = 1 if T is None else np.shape(T)[0]
            return np.full(n, self.consts[prop])
        if T is None:
            raise InputError(f"material '{self.name}'.{prop}", "a temperature", None)
        law = {"cp": titanium_cp, "k": titanium_k, "sigma": titanium_sigma}[prop]
        return law(np.asarray(T, float))

    def __repr__(self):
        return f"Titanium(rho={self.consts['rho']:g})"


register("titanium", lambda **kw: Titanium(**kw))
