"""The solid normal n^sf of the wetting model at a 90-degree edge (Eqs. 6.33-6.35).

A lattice wall fills the quarter space x < 0, z < 0 (the first plane z = 0 ends at the edge
x = 0, the second plane is the face x = 0 below it); probes sit half a spacing above the first
plane's level, from 7.5 dx behind the edge to 3.5 dx beyond it, with h = 2.5 dx as the cases
use.  ``solid_normals="raw"`` is Eq. 6.33 at the probe, normalised: the n^sf that Eqs.
6.36-6.43 write.  ``"smoothed"`` (the default) is Eq. 6.34, the wall particles' own 6.33
averaged over the probe's solid neighbours.  Measured tilt from +z towards +x, in degrees:

    X / dx     -5.5  -4.5  -3.5  -2.5  -1.5  -0.5   0.5   1.5   2.5   3.5
    raw        0.00  0.00  0.27  3.38  12.8  28.5  45.0  57.5  66.5  74.0
    smoothed   0.28  1.68  6.28  15.7  27.7  38.0  45.0  49.0  50.3  47.3

Beyond the edge the raw normal turns on towards the second plane's +x, while the smoothed one
stays below about 50 degrees: with it the correction of 6.37 asks a contact line there for at
most Theta_inf + 50 degrees, not the Theta_inf + 90 of Gibbs' criterion, and the pinning case
lost its drop to two thirds of the thesis's force (docs/wetting.md).
"""
import math

import numpy as np
import pytest

from parsph.kernels.neighbours import build_neighbours
from parsph.kernels.operators import smooth_normals
from parsph.physics.surface_tension import NEIGHBOURS_SOLID
from parsph.physics.wetting import raw_normals, unit_rows
from parsph.scene import SPECIES

DX = 1.0
H = 2.5 * DX
PROBES = np.arange(-8, 4) + 0.5            # X / dx of the probes, 0.5 dx above z = 0


@pytest.fixture(scope="module")
def tilts():
    g = np.arange(-14, 0) + 0.5            # wall lattice cells, 14 deep (> r_max = 5 dx)
    ys = np.arange(-8, 9) * DX             # 17 wide: the probes' supports stay inside
    wall = np.array([(a, y, c) for a in g for y in ys for c in g])
    probes = np.array([(a, 0.0, 0.5 * DX) for a in PROBES])
    x = np.vstack([probes, wall])
    n = len(x)
    species = np.r_[np.full(len(probes), SPECIES["liquid"]),
                    np.full(len(wall), SPECIES["wall"])].astype(np.int8)
    vol = np.full(n, DX ** 3)
    indptr, indices = build_neighbours(x, n, 2 * H)
    raw = np.zeros((n, 3))
    raw_normals(x, vol, species, NEIGHBOURS_SOLID, False, indptr, indices, H, 3, raw)
    smoothed = np.zeros((n, 3))
    smooth_normals(x, vol, species, raw, NEIGHBOURS_SOLID, 0.0, indptr, indices, H, 3,
                   smoothed, np.zeros(n))
    unit = np.zeros((n, 3))
    unit_rows(raw, species, unit)
    assert np.allclose(np.linalg.norm(unit[:len(probes)], axis=1), 1.0)
    assert np.all(unit[len(probes):] == 0.0)          # unit_rows writes liquid rows only

    def tilt(v):
        return np.degrees(np.arctan2(v[:len(probes), 0], v[:len(probes), 2]))

    return tilt(unit), tilt(smoothed)


def test_both_normals_are_the_planes_far_from_the_edge(tilts):
    """Beyond the kernel's reach (r_max = 5 dx) of the edge, both are the first plane's +z;
    the smoothed one reaches twice as far (its average takes wall particles up to r_max away,
    whose own normals see the edge up to r_max beyond them): under 0.3 degrees at 5.5 dx
    (0.28 measured) against 0.01 for the raw one (0.00)."""
    raw, smoothed = tilts
    far = PROBES <= -5.5
    assert np.all(np.abs(raw[far]) < 0.01)
    assert np.all(np.abs(smoothed[far]) < 0.3)
    assert np.all(np.abs(raw[PROBES == -4.5]) < 0.01)


def test_raw_normal_turns_to_the_second_plane_beyond_the_edge(tilts):
    """Half a spacing past the edge the two agree on the bisector (45 degrees, by the
    quarter space's symmetry about it; measured 45.00 for both); 3.5 dx past it the raw normal
    has turned to 74 degrees, on its way to the face's 90, the smoothed one is back at 47."""
    raw, smoothed = tilts
    at = PROBES == 0.5
    assert math.isclose(raw[at][0], 45.0, abs_tol=0.5)
    assert math.isclose(smoothed[at][0], 45.0, abs_tol=0.5)
    beyond = PROBES == 3.5
    assert raw[beyond][0] > 70.0                      # 74.0 measured
    assert smoothed[beyond][0] < 55.0                 # 47.3 measured; at most 50.3 on the row
    assert np.all(np.diff(raw) >= -1e-9)              # the raw normal turns monotonically
