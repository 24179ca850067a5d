"""Physics terms by name.  A scene declares the names it needs; only those are assembled."""
from ..errors import InputError
from .base import Context, Term  # noqa: F401
from .flow import IncompressibleFlow
from .heat import HeatConduction
from .laser import LaserHeating
from .marangoni import Marangoni
from .surface_losses import EvaporationLoss, SurfaceRadiation
from .surface_tension import CSF, PairwiseTension, YoungLaplace
from .wetting import Wetting

REGISTRY = {cls.name: cls for cls in (HeatConduction, IncompressibleFlow, SurfaceRadiation,
                                      EvaporationLoss, LaserHeating, YoungLaplace, CSF,
                                      PairwiseTension, Marangoni, Wetting)}


def build_terms(scene):
    """The term objects of the scene's declared physics, in declaration order."""
    terms = []
    for name in scene.physics:
        if name not in REGISTRY:
            raise InputError("physics", f"names among {sorted(REGISTRY)}", repr(name))
        terms.append(REGISTRY[name](scene))
    by_name = {t.name: t for t in terms}
    for term in terms:
        if hasattr(term, "attach"):
            term.attach(by_name)
    for term in terms:
        for b in scene.blocks:
            if term.material_species is None or b.species in term.material_species:
                b.material.check(term.material_properties, term.name, f"block '{b.name}'")
    return terms
