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


def test_substrate_side_and_behind_move_only_its_edges():
    """``side`` and ``behind`` (the substrate's half-width in y and its reach behind the drop's
    axis, the wide-substrate runs of docs/validation.md) move those edges and nothing else: the
    drop and the edge ahead keep their particles.  r0/dx = 4, r_max = 5 dx = 1.25 r0: by
    default the substrate ends r0 + 2 r_max = 3.5 r0 behind the axis and r0 + r_max = 2.25 r0
    to the sides (lattice points dx/2 inside)."""
    from mpi4py import MPI

    from parsph.api import prepare_case

    case = ROOT / "cases" / "validation" / "pinning.py"
    sets = {"resolution": 4.0}
    out = {}
    for key, extra in (("default", {}), ("wide", {"side": 3e-3, "behind": 4e-3})):
        g = prepare_case(case, MPI.COMM_SELF, sets=dict(sets, **extra)).generated
        wall, liq = g["x"][g["species"] != 0], g["x"][g["species"] == 0]
        out[key] = (wall[:, 0].min(), np.abs(wall[:, 1]).max(), wall[:, 0].max(), liq)
    dx = 1e-3 / 4
    assert out["default"][0] == pytest.approx(-3.5e-3 + 0.5 * dx, abs=0.51 * dx)
    assert out["default"][1] == pytest.approx(2.25e-3 - 0.5 * dx, abs=0.51 * dx)
    assert out["wide"][0] == pytest.approx(-4e-3 + 0.5 * dx, abs=0.51 * dx)
    assert out["wide"][1] == pytest.approx(3e-3 - 0.5 * dx, abs=0.51 * dx)
    # the lattice is laid from the domain's corner, so positions agree to round-off only
    assert out["wide"][2] == pytest.approx(out["default"][2], abs=1e-9 * dx)
    a, b = out["wide"][3], out["default"][3]
    assert a.shape == b.shape and np.allclose(a, b, rtol=0, atol=1e-9 * dx)
