"""The odd image of the liquid's velocity in a no-slip wall, for the viscous stress form.

The stress form (``viscosity="stress"``, docs/flow.md) takes the divergence of the Newtonian
stress sigma = eta (G + G^T) between particles.  Next to a wall it needs the wall particles'
velocity to continue the liquid's velocity field through the face, so that the wall
particles carry the stress the liquid has there.  Adami's u~ (Eq. 4.71) does not: for a shear
u = gamma z it gives every wall particle -gamma zbar, with zbar the mean height of its liquid
neighbours over the face, where the continuation (the odd image about the face) is
-gamma d_b at the wall particle's depth d_b (docs/flow.md, "The stress form next to a no-slip
wall").

* :func:`wall_geometry`: each wall particle's depth d_b below the wall's face and the face's
  unit normal n_b (out of the wall), once at the start from the generated lattice: a Euclidean
  distance transform of the grid of wall sites gives each the distance to the nearest site
  that is not wall, whose direction is n_b; d_b is that distance less dx/2 (the face lies
  half a spacing beyond the last wall layer).  Exact for a flat lattice wall; at an edge or a
  corner the nearest free site may lie on the diagonal.  The outside of the domain counts as
  wall (a wall's outer side is no face), a periodic axis wraps.
* :func:`wall_image`: u_img = u_w - (d_b / dbar_b) (ubar_b - u_w), with ubar_b the Shepard mean
  of the liquid neighbours' velocity (Adami's, Eq. 4.71: u~ = 2 u_w - ubar) and dbar_b their
  mean height over the face, sum W ((x_a - x_b) . n_b) / sum W - d_b.  It is the odd image of
  any linear velocity field (u~ is the case d_b = dbar_b).  Wall particles without liquid
  neighbours get no image and take no part in the stress form.

Not in the thesis (its walls take u~ in the sum 4.38, which the default viscosity keeps).
"""
import numpy as np

from ..jit import njit, prange
from ..kernels.wendland import alpha, separation, w
from ..scene import SPECIES

WALL = SPECIES["wall"]
LIQUID = SPECIES["liquid"]

# Sites per block of the distance transform: about 90 MB of work arrays (the distances and
# three index arrays), whatever the domain's size.
EDT_CELLS = 1 << 22


def wall_geometry(scene, generated, cells=EDT_CELLS):
    """(depth, normal) of every generated particle: d_b [m] and the unit n_b for wall
    particles, 0 elsewhere (see the module's doc).  The transform runs in blocks of about
    ``cells`` sites (:func:`nearest_free`); wall particles deeper than r_max + 2 dx, which
    never have a liquid neighbour, then get that depth and no normal."""
    x = generated["x"]
    species = generated["species"]
    n = len(x)
    depth = np.zeros(n)
    normal = np.zeros((n, 3))
    wall = species == WALL
    if not wall.any():
        return depth, normal
    dx = float(scene.dx)
    origin = np.asarray(scene.lattice_origin(), float)
    f = (x - origin) / dx - 0.5
    idx = np.rint(f).astype(np.int64)
    if np.abs(f - idx).max() > 1e-6:
        raise ValueError("wall_geometry: particles off the scene's lattice")
    dlo, dhi = scene.domain_bounds(x)     # the grid spans the domain: its empty sites are free
    lo = np.minimum(np.floor((dlo - origin) / dx + 1e-9).astype(np.int64), idx.min(axis=0))
    top = np.maximum(np.ceil((dhi - origin) / dx - 1e-9).astype(np.int64), idx.max(axis=0) + 1)
    shape = top - lo
    idx -= lo
    grid = np.zeros(tuple(shape), bool)
    grid[tuple(idx[wall].T)] = True
    reach = int(np.ceil(scene.r_max / dx)) + 2       # only depths within r_max matter
    per = set(scene.periodic)
    grid = np.pad(grid, [(reach, reach) if ax in per else (0, 0) for ax in range(3)], mode="wrap")
    padded = np.pad(grid, [(0, 0) if ax in per else (reach, reach) for ax in range(3)],
                    constant_values=True)            # outside the domain: wall
    sites = idx[wall] + reach
    dist, near = nearest_free(padded, sites, reach, cells)
    depth[wall] = dist * dx - 0.5 * dx
    near = near - sites
    length = np.linalg.norm(near, axis=1)
    normal[wall] = near / np.maximum(length, 1e-300)[:, None]
    deep = np.flatnonzero(wall)[~np.isfinite(dist)]    # no free site within reach: never imaged
    depth[deep] = (reach + 0.5) * dx
    normal[deep] = 0.0
    return depth, normal


def nearest_free(grid, sites, margin, cells=EDT_CELLS):
    """(distance, index) of the nearest free (False) site of the boolean ``grid`` for each
    of ``sites`` (k, 3): scipy's Euclidean distance transform over blocks of planes along
    axis 0, each with ``margin`` planes of the grid on either side, so that the answer is
    exact wherever that distance is at most ``margin`` (and the blocks' work arrays stay near
    ``cells`` sites).  Sites with no free site within ``margin`` of their block get inf and
    index 0; a grid of at most ``cells`` sites is one block, the plain transform."""
    from scipy.ndimage import distance_transform_edt

    n0 = grid.shape[0]
    plane = max(int(np.prod(grid.shape[1:])), 1)
    step = n0 if grid.size <= cells else max(cells // plane - 2 * margin, 1)
    dist = np.full(len(sites), np.inf)
    near = np.zeros((len(sites), 3), np.int64)
    for a in range(0, n0, step):
        sel = np.flatnonzero((sites[:, 0] >= a) & (sites[:, 0] < a + step))
        if len(sel) == 0:
            continue
        lo, hi = max(a - margin, 0), min(a + step + margin, n0)
        block = grid[lo:hi]
        if block.all():           # no free site at all: every one of these is deep
            continue
        d, inds = distance_transform_edt(block, return_indices=True)
        c = sites[sel].copy()
        c[:, 0] -= lo
        c = tuple(c.T)
        got = d[c]
        ok = got <= margin if step != n0 else np.ones(len(sel), bool)
        dist[sel[ok]] = got[ok]
        near[sel[ok]] = np.stack([inds[k][c][ok] for k in range(3)], axis=1)
        near[sel[ok], 0] += lo
    return dist, near


@njit(parallel=True)
def wall_image(x, vol, u, species, depth, normal, indptr, indices, h, dim, dx, out, imaged):
    """The odd image u_img of the module's doc for wall particles with liquid neighbours
    (``imaged`` = 1), written into ``out``; elsewhere ``out`` is left as it is and imaged = 0."""
    n = indptr.shape[0] - 1
    a = alpha(h, dim)
    for i in prange(n):
        imaged[i] = 0
        if species[i] != WALL:
            continue
        sw = 0.0
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        sd = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if species[j] != LIQUID:
                continue
            d0, d1, d2, r = separation(x, i, j)      # x_i - x_j
            wij = vol[j] * w(r, h, a)
            if wij <= 0.0:
                continue
            sw += wij
            s0 += wij * u[j, 0]
            s1 += wij * u[j, 1]
            s2 += wij * u[j, 2]
            sd += wij * -(d0 * normal[i, 0] + d1 * normal[i, 1] + d2 * normal[i, 2])
        if sw <= 1e-3:            # as Adami's u~ (WALL_SHEPARD): no liquid within reach
            continue
        dbar = max(sd / sw - depth[i], 0.25 * dx)     # the liquid's mean height over the face
        k = depth[i] / dbar
        out[i, 0] = u[i, 0] - k * (s0 / sw - u[i, 0])
        out[i, 1] = u[i, 1] - k * (s1 / sw - u[i, 1])
        out[i, 2] = u[i, 2] - k * (s2 / sw - u[i, 2])
        imaged[i] = 1
