"""Material laws: pure functions of temperature, chosen by name.

For now parsph has the constant-property material (validation cases).  A material answers
``value(name, T)`` for each property it has; :meth:`Material.check` tells a physics which
of the properties it needs are missing, so a scene fails before its first step instead of
in a kernel.  Temperature-dependent materials (titanium, thesis Chapter 3) register here
with :func:`register` and are picked by name with :func:`get`.
"""
import numpy as np

from .errors import InputError

PROPERTY_UNITS = {
    "rho": "kg/m^3", "cp": "J/(kg K)", "k": "W/(m K)", "eta": "Pa s", "sigma": "N/m",
}


class Material:
    """Base class: ``name`` and :meth:`value`."""

    name = "material"
    properties = ()

    def has(self, prop):
        return prop in self.properties

    def value(self, prop, T=None, n=None):
        raise NotImplementedError

    def check(self, needed, physics, where):
        for prop in needed:
            if not self.has(prop):
                unit = PROPERTY_UNITS.get(prop, "")
                raise InputError(
                    f"{where}.material '{self.name}'",
                    f"property '{prop}'{' [' + unit + ']' if unit else ''} needed by physics "
                    f"'{physics}'", f"a material with only {sorted(self.properties)}")


class Constant(Material):
    """Constant properties given as keywords, e.g. ``Constant('unit', rho=1, cp=1, k=1)``."""

    def __init__(self, name="constant", **props):
        self.name = name
        for key, val in props.items():
            v = float(val)
            if not np.isfinite(v) or v <= 0:
                raise InputError(f"material '{name}'.{key}", "a finite positive number", val)
        self.props = {k: float(v) for k, v in props.items()}
        self.properties = tuple(self.props)

    def value(self, prop, T=None, n=None):
        if n is None:
            n = 1 if T is None else np.shape(T)[0]
        return np.full(n, self.props[prop])

    def __repr__(self):
        return f"Constant({self.name!r}, {', '.join(f'{k}={v:g}' for k, v in self.props.items())})"


_REGISTRY = {}


def register(name, factory):
    _REGISTRY[name] = factory


def get(name, **kwargs):
    """The material registered as ``name``."""
    if name not in _REGISTRY:
        raise InputError("material", f"one of {sorted(_REGISTRY)}", repr(name))
    return _REGISTRY[name](**kwargs)


register("constant", lambda **kw: Constant(**kw))
