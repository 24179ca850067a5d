"""The no-slip wall of Eqs. 4.70-4.71 under the viscous term 4.38, on a static lattice slab.

Liquid layers at z = (k + 1/2) dx over four wall layers at z < 0 (h = 2 dx, support 4 dx),
eta = rho = dx = 1, wide enough in x and y that the centre column's neighbours' neighbours
do not reach the sides.  The wall particles take Adami's velocity u~ = 2 u_w - (1/S^l)
sum_l V_l u_l W (4.71) and the Morris sum (4.38) runs over liquid and wall neighbours.
"""
import numpy as np

from parsph.kernels import SUPPORT, build_neighbours
from parsph.physics.flow import shepard_split, viscous_accel, wall_velocity
from parsph.scene import SPECIES

LAYERS, H = 16, 16.0


def _slab(walls=4, half=9, h=2.0):
    g = np.arange(-half, half) + 0.5
    X, Y = np.meshgrid(g, g, indexing="ij")
    z = np.r_[np.arange(LAYERS) + 0.5, -(np.arange(walls) + 0.5)]
    x = np.concatenate([np.c_[X.ravel(), Y.ravel(), np.full(X.size, zk)] for zk in z])
    species = np.where(x[:, 2] > 0, SPECIES["liquid"], SPECIES["wall"]).astype(np.int8)
    ip, ind = build_neighbours(x, len(x), SUPPORT * h)
    centre = (np.abs(x[:, 0]) < 1) & (np.abs(x[:, 1]) < 1) & (species == SPECIES["liquid"])
    return x, species, ip, ind, h, centre


def _viscous(profile):
    x, species, ip, ind, h, centre = _slab()
    n = len(x)
    vol, one = np.ones(n), np.ones(n)
    u = np.zeros((n, 3))
    liquid = species == SPECIES["liquid"]
    u[liquid, 0] = profile(x[liquid, 2])
    S, Sl, uw = np.zeros(n), np.zeros(n), np.zeros((n, 3))
    shepard_split(x, vol, species, ip, ind, h, 3, S, Sl)
    wall_velocity(x, vol, u, species, Sl, ip, ind, h, 3, uw)
    f = np.zeros((n, 3))
    viscous_accel(x, vol, one, one, u, uw, species, S, 0.95, False, True, ip, ind, h, 3, f)
    return x, f, centre


def test_couette_shear_feels_no_force_next_to_the_wall():
    """u_x = z over a resting wall: a uniform stress, so no force on the layers the wall
    reaches (z < 4 dx).  The sum over the truncated support and the wall's u~ leave 0.043 on
    the first layer and 0.018 on the second (the lattice error at h = 2 dx; the stress form
    coupled to the same wall terms leaves 0.49 and 0.16, docs/flow.md); a wall at its own
    velocity (u_w = 0 in place of u~) leaves 0.41."""
    x, f, centre = _viscous(lambda z: z)
    low = centre & (x[:, 2] < 4.0)
    assert np.abs(f[low, 0]).max() < 0.05, f[low, 0]
    assert np.abs(f[low, 1:]).max() < 1e-9


def test_poiseuille_profile_takes_the_wall_shear():
    """u_x = z (2H - z), du/dz = 0 at the slab's top z = H: the force is -2 everywhere.  Away
    from the wall and the surface (5 dx < z < 8 dx) the Morris sum gives it to 1.2 % (-1.977:
    its lattice sum at h = 2 dx).  The lower half z < H/2 takes -2 H/2 in all, the wall's shear
    stress 2H less the 2 (H - H/2) from above, so the shortfall of its sum is the share of the
    wall shear the wall terms miss: 5.8 % (Adami's u~ on the wall layers is -22.6 / -17.2 /
    -15.8 / 0, not the mirror image -15.8 / -46.8 / -76.3 / -108 of the profile); the wall at
    its own velocity (u_w = 0 in place of u~) misses 52 %."""
    x, f, centre = _viscous(lambda z: z * (2 * H - z))
    mid = centre & (x[:, 2] > 5.0) & (x[:, 2] < 8.0)
    assert np.abs(f[mid, 0] + 2.0).max() < 0.025, f[mid, 0]
    low = centre & (x[:, 2] < H / 2)
    columns = centre.sum() // LAYERS
    missing = (f[low, 0].sum() / columns + 2.0 * H / 2) / (2.0 * H)
    assert abs(missing) < 0.08, missing
