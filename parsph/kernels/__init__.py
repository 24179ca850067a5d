"""SPH building blocks compiled with numba: the Wendland C2 kernel, the cell-linked-list
neighbour search and the discrete operators of thesis Sec. 4.1."""
from .wendland import SUPPORT, alpha, w, dw  # noqa: F401
from .neighbours import NeighbourList, build_neighbours  # noqa: F401
from . import operators  # noqa: F401
