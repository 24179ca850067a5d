"""What a physics term is.

A term is a small object that names what it reads and writes (as PySPH equations do), so the
framework allocates only the fields of declared terms and refreshes only the ghost fields a
term reads:

* ``name``: the name a scene declares it by (``physics=["heat"]``).
* ``material_properties``: properties every material of the scene must have for this term.
* ``fields``: ``{name: (dtype, components)}`` allocated when the term is declared.
* ``reads``: fields whose *ghost* values the term's pair loops read (refreshed before
  :meth:`step`); ``writes``: fields it changes (their ghosts become stale afterwards).
* ``output``: fields written to the ParaView output by default.
* :meth:`initialise` fills the term's fields on the owned particles from materials and the
  blocks' initial conditions; :meth:`dt_limit` returns the local time-step bound of the term
  before the CFL factor (Eq. 4.66); :meth:`step` advances the term by ``dt``.

Physics code never imports mpi4py.
"""
import numpy as np


class Context:
    """What a term sees during a step: particles, the neighbour list and the numerics."""

    def __init__(self, particles, neighbours, scene, timers):
        self.particles = particles
        self.neighbours = neighbours
        self.h = scene.h
        self.dx = float(scene.dx)
        self.dim = scene.dim
        self.timers = timers
        self.time = 0.0


class Term:
    name = "term"
    material_properties = ()
    fields = {}
    reads = ()
    writes = ()
    output = ()
    moves_particles = False

    def __init__(self, scene):
        self.scene = scene

    def initialise(self, particles, scene):
        pass

    def dt_limit(self, particles):
        return np.inf

    def step(self, ctx, dt):
        raise NotImplementedError
