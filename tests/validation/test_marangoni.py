"""Marangoni forces (thesis Sec. 6.2.2, parsph/physics/marangoni.py) and the heated cavity of
Sec. 6.2.3.6 (cases/validation/marangoni_cavity.py).

Kernel checks on a flat lattice surface (a liquid slab on a wall, h = 2 dx): the one-layer
criterion picks exactly the top layer of every column with full lateral support and nothing
next to the wall; a uniform temperature gives no force; a linear temperature gives the force
of Eq. 6.56 exactly (the corrected gradient 6.55 is exact for linear fields), and its normal
part is removed (6.54).
"""
import numpy as np
from mpi4py import MPI

from parsph.api import run_case
from parsph.kernels import build_neighbours
from parsph.physics.marangoni import (LAYER_DEPTH, LAYER_REACH, lattice_surface_density,
                                      marangoni_accel, single_layer, surface_density)
from parsph.physics.surface_tension import NEIGHBOURS_LIQUID, raw_normals, smooth_normals
from tests.helpers import ROOT

DX = 1e-5
H = 2 * DX
N_XY, N_Z, N_WALL = 20, 6, 4
CAVITY = ROOT / "cases" / "validation" / "marangoni_cavity.py"


def slab():
    """Liquid lattice N_XY x N_XY x N_Z on N_WALL wall layers: x, vol, species, neighbours."""
    g = (np.arange(N_XY) + 0.5) * DX
    gz = (np.arange(-N_WALL, N_Z) + 0.5) * DX
    x = np.stack(np.meshgrid(g, g, gz, indexing="ij"), -1).reshape(-1, 3)
    species = np.where(x[:, 2] > 0, 0, 2).astype(np.int8)
    vol = np.full(len(x), DX ** 3)
    indptr, indices = build_neighbours(x, len(x), 2 * H)
    return x, vol, species, indptr, indices


def normals(x, vol, species, indptr, indices, eps_h=0.1):
    n = len(x)
    raw = np.zeros((n, 3))
    raw_normals(x, vol, species, NEIGHBOURS_LIQUID, True, indptr, indices, H, 3, raw)
    nhat, nmag = np.zeros((n, 3)), np.zeros(n)
    smooth_normals(x, vol, species, raw, NEIGHBOURS_LIQUID, eps_h / H, indptr, indices, H, 3,
                   nhat, nmag)
    return nhat, nmag


def interior(x, margin=2 * H):
    """Columns with full lateral support (``margin`` from the slab's side faces; at 4 h the
    normals' neighbours have full support too, and the normals there are exactly vertical)."""
    lo, hi = margin, N_XY * DX - margin
    return (x[:, 0] > lo) & (x[:, 0] < hi) & (x[:, 1] > lo) & (x[:, 1] < hi)


def layer_of(x, vol, species, indptr, indices):
    nhat, nmag = normals(x, vol, species, indptr, indices)
    out = np.zeros(len(x), np.uint8)
    single_layer(x, species, nmag, nhat, indptr, indices, LAYER_REACH * DX, LAYER_DEPTH * DX, out)
    return out, nhat, nmag


def test_one_layer_on_a_flat_lattice():
    x, vol, species, indptr, indices = slab()
    layer, nhat, nmag = layer_of(x, vol, species, indptr, indices)
    top = np.isclose(x[:, 2], (N_Z - 0.5) * DX)
    inner = interior(x)
    # the liquid-only normals are kept on more than one layer (here also next to the wall)...
    kept_layers = np.unique(np.round(x[inner & (nmag > 0), 2] / DX - 0.5))
    assert len(kept_layers) >= 3
    # ... and the criterion keeps exactly the top one: one particle per column
    assert np.array_equal(layer[inner] == 1, top[inner])
    assert np.all(layer[species != 0] == 0)
    assert not np.any(layer[inner & (x[:, 2] < 0.5 * N_Z * DX)])  # nothing at the wall
    assert np.all(nhat[inner & top, 2] > 0.99)   # up (the side faces tilt it a little)
    assert np.allclose(nhat[interior(x, 4 * H) & top], (0, 0, 1), atol=1e-12)
    # the Shepard criterion of the heat interface (S <= 0.95) would take several layers
    from parsph.kernels.operators import shepard
    S = shepard(x, vol, indptr, indices, H, 3)
    shep_layers = np.unique(np.round(x[inner & (S <= 0.95) & (species == 0), 2] / DX - 0.5))
    assert len(shep_layers) >= 2


def test_one_layer_survives_jitter():
    """Positions jittered by 0.05 dx (a moving lattice): still one particle per column."""
    x, vol, species, indptr, indices = slab()
    rng = np.random.default_rng(3)
    x = x + np.where(species[:, None] == 0, rng.uniform(-0.05, 0.05, x.shape) * DX, 0.0)
    indptr, indices = build_neighbours(x, len(x), 2 * H)
    layer, _, _ = layer_of(x, vol, species, indptr, indices)
    inner = interior(x)
    top = x[:, 2] > (N_Z - 1) * DX
    assert np.array_equal(layer[inner] == 1, top[inner])


def _force(T, sigma_T=-5e-5, rho=4318.0):
    x, vol, species, indptr, indices = slab()
    layer, nhat, nmag = layer_of(x, vol, species, indptr, indices)
    n = len(x)
    grad, f = np.zeros((n, 3)), np.zeros((n, 3))
    marangoni_accel(x, vol, np.full(n, rho), T(x), np.full(n, sigma_T), layer, nhat, indptr,
                    indices, H, 3, DX, grad, f)
    return x, layer, grad, f


def test_uniform_temperature_gives_no_force():
    x, layer, grad, f = _force(lambda x: np.full(len(x), 1234.5))
    assert layer.sum() > 0
    assert np.max(np.abs(f)) == 0.0 and np.max(np.abs(grad)) == 0.0


def test_linear_temperature_gives_eq_6_56():
    """T = T0 + a x + b z: grad T exact (6.55 with L, 4.26) on the top layer, f = sigma_T a /
    (rho dx) e_x (the normal part b is removed by 6.54); zero off the layer."""
    a, b, sT, rho = 5e5, -3e5, -5e-5, 4318.0
    x, layer, grad, f = _force(lambda x: 300.0 + a * x[:, 0] + b * x[:, 2], sT, rho)
    on = layer == 1
    assert np.allclose(grad[on], (a, 0.0, b), rtol=1e-9, atol=1e-6 * a)
    inner = on & interior(x, 4 * H)
    assert inner.sum() >= 16
    expect = sT * a / (rho * DX)
    assert np.allclose(f[inner, 0], expect, rtol=1e-9)
    assert np.allclose(f[inner, 1:], 0.0, atol=1e-9 * abs(expect))
    assert np.all(f[~on] == 0.0)


def _density(x, species, layer, nhat, indptr, indices):
    out = np.zeros(len(x))
    surface_density(x, species, layer, nhat, indptr, indices, H, 3, DX, LAYER_DEPTH * DX, out)
    return out


def test_normalised_delta_on_a_lattice():
    """The areal density of the one-layer set is the lattice value on a flat surface (so the
    normalised delta_s is 1/dx there exactly), and where a quarter of the layer is missing the
    force per area is kept: the scaled force summed over the inner columns is 0.95 of the full
    layer's (0.75 with delta_s = 1/dx)."""
    x, vol, species, indptr, indices = slab()
    layer, nhat, _ = layer_of(x, vol, species, indptr, indices)
    s_lat = lattice_surface_density(2.0, 3)
    inner = (layer == 1) & interior(x, 4 * H)
    d = _density(x, species, layer, nhat, indptr, indices)
    assert np.allclose(d[inner], s_lat, rtol=1e-12)
    holes = layer.copy()
    holes[np.where(layer == 1)[0][::4]] = 0
    d = _density(x, species, holes, nhat, indptr, indices)
    kept = (holes == 1) & interior(x, 4 * H)
    share = np.sum(s_lat / d[kept]) / inner.sum()
    assert 0.93 < share < 1.0
    assert abs(kept.sum() / inner.sum() - 0.75) < 0.05


def test_heated_cavity(tmp_path):
    """The cavity at L/dx = 40 (H = 5 dx, 8 periodic layers; 942 steps, about two minutes on one
    core) to t = 0.015 s, three decay times of the slowest viscous mode (5e-3 s), the profile
    averaged over the last third: the y-averaged u_x at x = L/2 against Eq. 6.74, with the
    case's free-surface threshold 0.99 (docs/marangoni.md, "The free-surface threshold").
    Measured: mean error 0.0365 of u_max (layers weighted by their particle counts), the
    surface layer 0.055 off Eq. 6.74 at its height, its speed spreading by 0.019 of u_max
    between samples, the column's mean height 0.13 % under H/2, the force per area over the
    centre half 0.975 of tau = sigma_T Delta T/L.  With the thesis's threshold 0.95 the same run
    gives 0.066, a spread of 0.10 (a sloshing surface) and a column swollen by 2.6 %: the bounds
    on the profile (0.05), the spread (0.05) and the height (1 %) tell the two apart; 0.999
    gave 0.034 and -0.5 %.  Without the force the errors are about 0.3 (u = 0), with its sign
    reversed about 0.6.  The cone layer Omega^v holds 1.26 particles per column here (1.09-1.31
    over L/dx = 24-120 with this threshold, 1.36 with 0.999 at 80; 0.73-0.97 with 0.95, where
    the swollen column's top layer rides higher): the bound 1.4 keeps it one layer (two would
    be 2).  At L/dx = 24 (H = 3 dx, every particle within a kernel of the surface or the wall)
    the threshold 0.99 gives 0.088 against 0.053 with 0.95: too shallow to test the profile."""
    s = run_case(CAVITY, MPI.COMM_SELF, out=str(tmp_path / "cavity"),
                 sets={"L_over_dx": 40.0, "ny": 8, "end_time": 0.015})
    m, e = s["metrics"], s["errors"]
    assert m["u_surface"] < 0                        # towards the cold wall (sigma_T < 0)
    assert e["u_x_profile"] < 0.05
    assert e["u_surface"] < 0.15
    assert m["u_surface_std_over_u_max"] < 0.05      # no sloshing surface
    assert abs(m["column_height_change"]) < 0.01     # the column neither swells nor sinks
    assert m["layer_particles_over_columns"] <= 1.4  # one layer
    assert 0.88 < m["force_per_area_over_tau"] < 1.02
    assert abs(m["surface_gradT_over_dT_L"] - 1) < 0.1
