"""Measures of a liquid body that cases' ``monitor`` and ``report`` functions share.

Every function takes the :class:`~parsph.simulation.RunView` a case sees and returns global
values (the same on every rank): they reduce over the ranks and never touch MPI directly.
"""
import numpy as np


def centroid(run, species="liquid"):
    """Centre of mass of the ``species`` particles (equal volumes)."""
    x = run.x(species)
    n = max(run.count(species), 1)
    return np.asarray(run.sum(x.sum(axis=0) if len(x) else np.zeros(3)), float) / n


def kinetic_energy(run, rho, dx, species="liquid"):
    """sum_a 1/2 rho dx^3 |u_a|^2 [J] over the ``species`` particles."""
    u = run.field("u", species)
    return 0.5 * rho * dx ** 3 * run.sum(float(np.sum(u * u)))


def max_speed(run, species="liquid"):
    u = run.field("u", species)
    return run.max(float(np.max(np.linalg.norm(u, axis=1))) if len(u) else 0.0)


def half_extents(run, c, dx, species="liquid"):
    """(lower, upper) half extents along x, y, z from ``c``: the largest distance of a particle
    below and above ``c`` on each axis plus dx/2 (the particle's own half spacing)."""
    x = run.x(species) - c
    if len(x):
        both = np.concatenate([-x.min(axis=0), x.max(axis=0)])
    else:
        both = np.full(6, -np.inf)
    both = np.asarray(run.max(both), float)
    return both[:3] + 0.5 * dx, both[3:] + 0.5 * dx


def farthest(run, c, species="liquid"):
    """The largest distance of a particle from ``c``."""
    x = run.x(species) - c
    return run.max(float(np.max(np.linalg.norm(x, axis=1))) if len(x) else 0.0)


def slice_radii(run, axis, lo, length, dx, width=None, species="liquid"):
    """Radius of the body about the coordinate axis ``axis`` in slices of ``width`` (default
    dx) from ``lo`` over ``length`` (periodic): the largest distance of a particle of the slice
    from the axis plus dx/2 (0 for an empty slice).  Returns the radii of all slices."""
    x = run.x(species)
    width = dx if width is None else width
    nbin = int(round(length / width))
    other = [k for k in range(3) if k != axis]
    r = np.zeros(nbin)
    if len(x):
        k = np.floor((x[:, axis] - lo) / width).astype(int) % nbin
        d = np.linalg.norm(x[:, other], axis=1)
        np.maximum.at(r, k, d + 0.5 * dx)
    return np.asarray(run.max(r), float)


def out_of(run, c, radius, species="liquid"):
    """How many particles are farther than ``radius`` from ``c`` (ejected particles)."""
    x = run.x(species) - c
    return int(run.sum(int(np.sum(np.linalg.norm(x, axis=1) > radius))))


def out_of_cylinder(run, radius, axis=0, species="liquid"):
    """How many particles are farther than ``radius`` from the coordinate axis ``axis``."""
    x = run.x(species)
    other = [k for k in range(3) if k != axis]
    return int(run.sum(int(np.sum(np.linalg.norm(x[:, other], axis=1) > radius))))


def spacing(run, dx, species="liquid"):
    """(mean, smallest) distance of a particle to its nearest neighbour over dx, among each
    rank's own ``species`` particles (a pair split by a subdomain cut is not seen): 1 on the
    initial lattice; clumping (pairing) shows as values well below 1."""
    from scipy.spatial import cKDTree

    x = run.x(species)
    if len(x) > 1:
        d, _ = cKDTree(x).query(x, k=2)
        s, m, k = float(d[:, 1].sum()), float(d[:, 1].min()), len(x)
    else:
        s, m, k = 0.0, np.inf, 0
    n = max(run.sum(k), 1)
    return run.sum(s) / n / dx, run.min(m) / dx


def detached(run, h_over_dx, species="liquid"):
    """How many ``species`` particles have left the body: their neighbours of the same species
    together weigh less than the particle itself in its Shepard sum, S^l < 2 V_a W(0) (single
    particles or pairs).  Reads the flow's ``shepard_l`` (the liquid's Shepard sum)."""
    from .kernels.wendland import alpha, w

    own = w(0.0, h_over_dx, alpha(h_over_dx, 3))         # V_a W(0) with V_a = dx^3 = 1
    return int(run.sum(int(np.sum(run.field("shepard_l", species) < 2.0 * own))))
