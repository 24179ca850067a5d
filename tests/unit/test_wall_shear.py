"""The no-slip wall under the viscous terms, on a static lattice slab.

Liquid layers at z = (k + 1/2) dx over four wall layers at z < 0 (h = 2 dx, support 4 dx),
eta = rho = dx = 1, wide enough in x and y that the centre column's neighbours' neighbours
do not reach the sides.  For the thesis's 4.38 the wall particles take Adami's velocity
u~ = 2 u_w - (1/S^l) sum_l V_l u_l W (4.71) and the Morris sum runs over liquid and wall
neighbours.  For the stress form (``viscosity="stress"``) the wall particles within the
liquid's reach carry the odd image of its velocity (:mod:`parsph.physics.wall_image`) and join
the stress divergence.
"""
import numpy as np

from parsph.physics.flow import (shepard_split, stress_divergence, viscous_accel,
                                 viscous_stress, wall_velocity)
from parsph.physics.wall_image import wall_image
from parsph.scene import SPECIES
from tests.helpers import load_benchmark

LAYERS, H = 16, 16.0


def _slab(walls=4, half=9, h=2.0):
    """The lattice slab (benchmarks/viscous_static_column.py's column) and its centre column."""
    x, species, ip, ind, h = load_benchmark("viscous_static_column").column(LAYERS, walls,
                                                                             half, h)
    centre = (np.abs(x[:, 0]) < 1) & (np.abs(x[:, 1]) < 1) & (species == SPECIES["liquid"])
    return x, species, ip, ind, h, centre


def _flow(profile):
    """The slab with u_x = profile(z) in the liquid, its Shepard sum S and the walls' u~."""
    x, species, ip, ind, h, centre = _slab()
    n = len(x)
    one = np.ones(n)
    u = np.zeros((n, 3))
    liquid = species == SPECIES["liquid"]
    u[liquid, 0] = profile(x[liquid, 2])
    S, Sl, uw = np.zeros(n), np.zeros(n), np.zeros((n, 3))
    shepard_split(x, one, species, ip, ind, h, 3, S, Sl)
    wall_velocity(x, one, u, species, Sl, ip, ind, h, 3, uw)
    return x, species, ip, ind, h, centre, one, u, S, uw


def _viscous(profile):
    x, species, ip, ind, h, centre, one, u, S, uw = _flow(profile)
    f = np.zeros((len(x), 3))
    viscous_accel(x, one, one, one, u, uw, species, S, 0.95, False, True, ip, ind, h, 3, f)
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


def _stress_form(profile, image=True):
    """The stress form's acceleration on the slab, the walls at their odd image (as
    ``Flow._stress_form``; the slab's depths and normals are exact: d = -z, n = e_z), or, with
    ``image=False``, as it was before 2026-12-25: the liquid pairs' stress divergence plus the
    Morris sum over wall neighbours at u~."""
    x, species, ip, ind, h, centre, one, u, S, uw = _flow(profile)
    n = len(x)
    liquid = species == SPECIES["liquid"]
    imaged = np.zeros(n, np.int8)
    if image:
        depth = np.where(liquid, 0.0, -x[:, 2])
        normal = np.zeros((n, 3))
        normal[~liquid, 2] = 1.0
        wall_image(x, one, u, species, depth, normal, ip, ind, h, 3, 1.0, uw, imaged)
    im = imaged == 1
    sp = np.where(im, SPECIES["liquid"], species).astype(np.int8)
    u_mix = np.where(im[:, None], uw, u)
    f, M = np.zeros((n, 3)), np.zeros((n, 9))
    viscous_accel(x, one, one, one, u, uw, sp, S, 0.95, False, False, ip, ind, h, 3, f)
    viscous_stress(x, one, one, u_mix, sp, ip, ind, h, 3, M, np.empty((0, 9)), np.empty((0, 9)))
    stress_divergence(x, one, one, one, u_mix, sp, M, M, M, 0.0, ip, ind, h, 3, f)
    return x, f, centre, uw, im


def test_wall_image_is_the_odd_image_of_a_shear():
    """u_x = z: the image at depth d is -d on every wall layer the liquid reaches (three of
    the four: the fourth, 3.5 dx deep, is 4 dx = r_max from the first liquid layer); Adami's
    u~ there is -0.73 / -0.55 / -0.50 (minus the mean height of each layer's liquid
    neighbours)."""
    x, f, centre, uw, im = _stress_form(lambda z: z)
    col = (np.abs(x[:, 0]) < 1) & (np.abs(x[:, 1]) < 1) & (x[:, 2] < 0)
    assert im[col & (x[:, 2] > -3)].all() and not im[col & (x[:, 2] < -3)].any()
    sel = col & im
    assert np.abs(uw[sel, 0] - x[sel, 2]).max() < 1e-12


def test_stress_form_with_the_wall_image_is_consistent():
    """Couette (u_x = z): the force on the layers next to the wall should vanish; with the
    image it is -0.076 / -0.012 on the first two (the fourth wall layer has no image, and the
    third's correction matrix L misses it; with the exact image on all four layers -0.012 /
    -0.001), where the stress form before (walls in the Morris sum at u~) left +0.49 / -0.16.
    Poiseuille (u_x = z (2H - z)): the lower half takes the wall shear 4.25 % too large, the
    first layer -3.54 where -2 is exact, the layers from 5 dx up -2.000 (before: the Morris
    wall pairs on top of a traction-free stress, the first layer at +12.4).  Bounds: 0.1 and
    7 % (4.38 with u~: 0.043 and 5.8 % short), 0.025 in the bulk as for 4.38."""
    x, f, centre, _, _ = _stress_form(lambda z: z)
    low = centre & (x[:, 2] < 4.0)
    assert np.abs(f[low, 0]).max() < 0.1, f[low, 0]
    assert np.abs(f[low, 1:]).max() < 1e-9
    x, f, centre, _, _ = _stress_form(lambda z: z * (2 * H - z))
    low = centre & (x[:, 2] < H / 2)
    columns = centre.sum() // LAYERS
    missing = (f[low, 0].sum() / columns + 2.0 * H / 2) / (2.0 * H)
    assert abs(missing) < 0.07, missing
    mid = centre & (x[:, 2] > 5.0) & (x[:, 2] < 8.0)
    assert np.abs(f[mid, 0] + 2.0).max() < 0.025, f[mid, 0]


def test_stress_form_without_the_image_fails_the_bounds():
    """The check above can fail: the stress form as it was leaves +0.49 next to the wall."""
    x, f, centre, _, _ = _stress_form(lambda z: z, image=False)
    low = centre & (x[:, 2] < 4.0)
    assert np.abs(f[low, 0]).max() > 0.4


def test_wall_geometry_of_the_marangoni_cavity():
    """Depth and normal from the lattice (``wall_geometry``) in the cavity at L/dx = 24: a
    floor 4 layers deep, side walls 4 dx thick standing 2 dx above the 3-dx liquid, periodic
    in y.  Under the middle the floor's layers are 0.5-3.5 dx deep with the normal +z; the
    side walls' inner layer at mid-height faces the liquid (+x on the left, -x on the right);
    the periodic axis has no face (no normal has a y component)."""
    from mpi4py import MPI

    from parsph.api import prepare_case
    from parsph.physics.wall_image import wall_geometry
    from tests.helpers import ROOT

    prep = prepare_case(ROOT / "cases" / "validation" / "marangoni_cavity.py", MPI.COMM_SELF,
                        sets={"L_over_dx": 24, "ny": 8, "viscosity": "stress"})
    s, g = prep.scene, prep.generated
    dx = s.dx
    depth, normal = wall_geometry(s, g)
    x = g["x"] / dx
    wall = g["species"] == SPECIES["wall"]
    assert np.all(depth[~wall] == 0) and np.all(normal[~wall] == 0)
    floor = wall & (np.abs(x[:, 0] - 12) < 1) & (x[:, 2] < 0)
    assert np.allclose(depth[floor] / dx, -x[floor, 2], atol=1e-9)
    assert np.allclose(normal[floor], [0, 0, 1])
    left = wall & (np.abs(x[:, 0] + 0.5) < 1e-6) & (np.abs(x[:, 2] - 1.5) < 1e-6)
    right = wall & (np.abs(x[:, 0] - 24.5) < 1e-6) & (np.abs(x[:, 2] - 1.5) < 1e-6)
    assert left.sum() == right.sum() == 8
    assert np.allclose(depth[left | right] / dx, 0.5)
    assert np.allclose(normal[left], [1, 0, 0]) and np.allclose(normal[right], [-1, 0, 0])
    assert np.abs(normal[wall, 1]).max() == 0.0


def test_nearest_free_in_blocks_is_the_plain_transform_within_its_margin():
    """The distance transform in blocks of planes (``nearest_free``, which bounds
    ``wall_geometry``'s memory on a large domain) against scipy's on the whole grid: a grid of
    thick random walls (70 % wall), blocks of 600 sites (one to two planes plus the margin
    of 3 either side): every site within 3 of a free site gets the same distance and the
    same nearest site (ties included), every farther one inf; and the cavity's depths and
    normals are the same in blocks of 5,000 sites as in one."""
    from mpi4py import MPI
    from scipy.ndimage import distance_transform_edt

    from parsph.api import prepare_case
    from parsph.physics.wall_image import nearest_free, wall_geometry
    from tests.helpers import ROOT

    grid = np.random.default_rng(3).random((40, 17, 23)) < 0.7
    grid[:, :8, :] = True                       # a slab with no free site near its middle
    sites = np.argwhere(grid)
    d_all, i_all = distance_transform_edt(grid, return_indices=True)
    d, near = nearest_free(grid, sites, 3, cells=600)
    full = d_all[tuple(sites.T)]
    within = full <= 3
    assert within.sum() > 1000 and (~within).sum() > 100
    assert np.array_equal(d[within], full[within]) and np.all(np.isinf(d[~within]))
    assert np.array_equal(near[within], np.stack([i[tuple(sites.T)] for i in i_all], 1)[within])
    prep = prepare_case(ROOT / "cases" / "validation" / "marangoni_cavity.py", MPI.COMM_SELF,
                        sets={"L_over_dx": 40, "ny": 8, "viscosity": "stress"})
    one, blocks = wall_geometry(prep.scene, prep.generated), wall_geometry(
        prep.scene, prep.generated, cells=5000)
    assert np.array_equal(one[0], blocks[0]) and np.array_equal(one[1], blocks[1])
