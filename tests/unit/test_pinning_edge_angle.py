"""The pinning case's measure of the liquid wedge at the edge (cases/validation/pinning.py,
``edge_angle``), on lattice wedges of known opening: it is what the docs compare with Gibbs'
Theta_inf + psi, so it must read a wedge's opening and not wrap around below the first plane."""
import math

import numpy as np
import pytest

from parsph.case import load_module
from tests.helpers import ROOT

PIN = load_module(str(ROOT / "cases" / "validation" / "pinning.py"))
DX = 1e-4
XE = 5e-4


def lattice_wedge(opening):
    """Lattice points (spacing DX, centres at half spacings, slab of 4 y layers) about the edge
    at x = XE, z = 0 whose angle from the first plane (the -x direction, through +z) is at most
    ``opening`` degrees."""
    k = np.arange(-8, 8) + 0.5
    X, Y, Z = np.meshgrid(k * DX, np.arange(-2, 2) * DX + 0.5 * DX, k * DX, indexing="ij")
    x = np.c_[X.ravel() + XE, Y.ravel(), Z.ravel()]
    ang = np.degrees(np.arctan2(x[:, 2], -(x[:, 0] - XE))) % 360.0
    return x[ang <= opening]


@pytest.mark.parametrize("opening", [75.0, 120.0, 165.0, 250.0])
def test_edge_angle_reads_the_wedge_opening(opening):
    # the annulus 1-4 dx holds lattice points every atan(1/4) = 14 degrees or closer, so the
    # largest angle inside the wedge lies within 15 degrees below its opening
    got = PIN.edge_angle(lattice_wedge(opening), XE, DX)
    assert opening - 15.0 <= got <= opening, got


def test_edge_angle_without_liquid_at_the_edge_and_below_the_plane():
    far = np.array([[XE - 10 * DX, 0.0, 0.5 * DX]])
    assert PIN.edge_angle(far, XE, DX) == -math.inf
    # a particle sunk 0.2 dx below the first plane's level, 2 dx behind the edge: on the plane
    sunk = np.array([[XE - 2 * DX, 0.0, -0.2 * DX]])
    assert -10.0 < PIN.edge_angle(sunk, XE, DX) < 0.0
