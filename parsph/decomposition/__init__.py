"""Parallel layout of the particles: slab subdomains, ghost layers, migration, reductions."""
from .comm import Reducer, world  # noqa: F401
from .slab import SlabDecomposition  # noqa: F401
