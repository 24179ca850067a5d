"""parsph: Incompressible SPH for laser melting of metals, parallel over MPI.

Case files import what they declare a scene with from here::

    from parsph import Scene, Box, Sphere, Cylinder, SDF, Mask, materials
"""
from . import materials  # noqa: F401
from .errors import InputError, SimulationError  # noqa: F401
from .scene import Box, Cylinder, Mask, Scene, SDF, Sphere  # noqa: F401

__version__ = "0.1.0"
