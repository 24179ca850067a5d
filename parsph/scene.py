"""Scene declaration: what a case file builds.

A case file defines ``PARAMETERS`` (a dict of names a user may override with ``--set``) and
``build(p)``, which returns a :class:`Scene`.  A scene holds particle blocks (a shape filled on
the global lattice of spacing ``dx``, with a species and a material), the periodic axes, the
physics by name, the numerical parameters and run control, and the metrics it reports::

    scene = Scene("heat_cube", physics=["heat"], dx=p.dx, end_time=0.02,
                  domain=((-w, -w, -w), (L + w, L + w, L + w)))
    scene.add("body", Box((0, 0, 0), (L, L, L)), species="solid", material=unit, T=initial)
    scene.add("walls", Box(lo, hi) - Box((0, 0, 0), (L, L, L)), species="wall", material=unit, T=0.0)
    scene.report = report          # report(run) -> {"metrics": ..., "reference": ..., "errors": ...}

Particles sit at ``domain_lo + (i + 1/2) dx`` so that blocks that touch tile without gaps and
without overlap.  The framework generates the particles, checks the scene (unknown physics,
missing material properties, dx <= 0, particles outside the domain, overlapping blocks) and
owns the time loop.
"""
import numpy as np

from .errors import InputError
from .materials import Material

SPECIES = {"liquid": 0, "fluid": 0, "solid": 1, "wall": 2}
SPECIES_NAMES = {0: "liquid", 1: "solid", 2: "wall"}


# --------------------------------------------------------------------------- shapes
class Shape:
    """A region of space: ``contains(x)`` for an (n, 3) array, and a bounding box."""

    def contains(self, x):
        raise NotImplementedError

    def bounds(self):
        raise NotImplementedError

    def __sub__(self, other):
        return Difference(self, other)

    def __or__(self, other):
        return Union(self, other)


class Box(Shape):
    def __init__(self, lo, hi):
        self.lo = np.asarray(lo, float)
        self.hi = np.asarray(hi, float)
        if self.lo.shape != (3,) or self.hi.shape != (3,) or np.any(self.hi <= self.lo):
            raise InputError("Box", "lo and hi of three coordinates with hi > lo", (lo, hi))

    def contains(self, x):
        return np.all((x >= self.lo) & (x <= self.hi), axis=1)

    def bounds(self):
        return self.lo, self.hi


class Sphere(Shape):
    def __init__(self, center, radius):
        self.c = np.asarray(center, float)
        self.r = float(radius)
        if self.r <= 0:
            raise InputError("Sphere.radius", "a positive number", radius)

    def contains(self, x):
        return np.sum((x - self.c) ** 2, axis=1) <= self.r ** 2

    def bounds(self):
        return self.c - self.r, self.c + self.r


class Cylinder(Shape):
    """A solid cylinder of ``radius`` whose axis runs from ``p0`` to ``p1``."""

    def __init__(self, p0, p1, radius):
        self.p0 = np.asarray(p0, float)
        self.p1 = np.asarray(p1, float)
        self.r = float(radius)
        self.axis = self.p1 - self.p0
        self.len = float(np.linalg.norm(self.axis))
        if self.r <= 0 or self.len <= 0:
            raise InputError("Cylinder", "radius > 0 and p1 != p0", (p0, p1, radius))
        self.axis /= self.len

    def contains(self, x):
        d = x - self.p0
        s = d @ self.axis
        radial = np.sum(d ** 2, axis=1) - s ** 2
        return (s >= 0) & (s <= self.len) & (radial <= self.r ** 2)

    def bounds(self):
        lo = np.minimum(self.p0, self.p1) - self.r
        hi = np.maximum(self.p0, self.p1) + self.r
        return lo, hi


class SDF(Shape):
    """Any region given by a signed distance (or any function negative inside) on a box."""

    def __init__(self, fn, lo, hi):
        self.fn = fn
        self.box = Box(lo, hi)

    def contains(self, x):
        return self.box.contains(x) & (np.asarray(self.fn(x)) <= 0)

    def bounds(self):
        return self.box.bounds()


class Mask(Shape):
    """Any region given by a boolean function of the (n, 3) positions, on a box."""

    def __init__(self, fn, lo, hi):
        self.fn = fn
        self.box = Box(lo, hi)

    def contains(self, x):
        return self.box.contains(x) & np.asarray(self.fn(x), bool)

    def bounds(self):
        return self.box.bounds()


class Difference(Shape):
    def __init__(self, a, b):
        self.a, self.b = a, b

    def contains(self, x):
        return self.a.contains(x) & ~self.b.contains(x)

    def bounds(self):
        return self.a.bounds()


class Union(Shape):
    def __init__(self, a, b):
        self.a, self.b = a, b

    def contains(self, x):
        return self.a.contains(x) | self.b.contains(x)

    def bounds(self):
        (l1, h1), (l2, h2) = self.a.bounds(), self.b.bounds()
        return np.minimum(l1, l2), np.maximum(h1, h2)


# --------------------------------------------------------------------------- blocks
class Block:
    """A shape filled with particles of one species and material, with initial fields.

    ``initial`` maps a field name to a number or a function of the (n, 3) positions.
    """

    def __init__(self, name, shape, species, material, initial):
        if species not in SPECIES:
            raise InputError(f"block '{name}'.species", f"one of {sorted(SPECIES)}", repr(species))
        if not isinstance(material, Material):
            raise InputError(f"block '{name}'.material", "a parsph.materials.Material", type(material).__name__)
        self.name = name
        self.shape = shape
        self.species = species
        self.species_id = SPECIES[species]
        self.material = material
        self.initial = dict(initial)


# --------------------------------------------------------------------------- scene
class Scene:
    """The declaration of one simulation.

    Numerical parameters: ``dx`` (particle spacing), ``h_over_dx`` (smoothing length in units
    of dx, default 1.2), ``cfl`` (the factor of Eq. 4.66, default 0.25), ``dim`` (3).
    Run control: ``end_time``, ``max_steps`` (total step count, optional), ``output_every``
    (simulated time between ParaView outputs; ``None`` writes the first and last state only),
    ``output_fields`` (fields written besides positions; default: every field the physics
    declares), ``checkpoint_every`` (steps, 0 = only at the end), ``checkpoint_wall`` (seconds
    of wall time, 0 = off), ``checkpoint_keep`` (how many step checkpoints to keep),
    ``progress_every`` (seconds between progress lines).
    Decomposition: ``slab_axis`` (None = the longest axis), ``rebalance_threshold`` (0.10),
    ``escape_distance`` (particles farther than this outside the domain on an axis that is not
    periodic are removed, with a warning and a count, ``particles_escaped``, in the summary;
    None, the default, is r_max where the scene declares its ``domain``, and never where it
    does not (the domain is then only the initial particles' box); ``math.inf``: never).
    Flow (physics ``flow``): ``gravity`` (body acceleration, default 0; three numbers or a
    function of the time t returning three), ``free_surface_shepard``
    (0.95), ``free_surface_hysteresis`` (0: none; delta > 0: a free-surface row stays one
    until its S exceeds the threshold by more than delta), ``max_retries`` (3, pressure
    solves retried with half the step), ``viscosity`` ("4.38", or "4.41" for the numerical
    density at free surfaces, or "stress" for the divergence of the Newtonian stress between
    liquid particles), ``stress_blend`` (with "stress": the share c of the Morris sum 4.38 in
    the viscous acceleration, (1 - c) stress form + c 4.38; 0, the default, is the stress form
    alone, whose operator barely damps a layer-to-layer zig-zag, docs/flow.md),
    ``stress_stabilisation`` (with "stress": the weight s of a stabiliser that damps that
    zig-zag and vanishes for linear fields, 0 = off; docs/flow.md), ``wall_pressure``
    ("hydrostatic": the wall rows of Eq. 4.68 with the body force, or "4.68" as printed),
    ``wall_relaxation`` (0.5: wall rows resist liquid entering the wall; 0 = off), ``shifting``
    (particle shifting coefficient A of Lind et al. 2012; 0 = off, the default),
    ``shifting_surface`` ("fixed": only particles with full support shift; "tangential": the
    others, at free surfaces, shift along the surface), ``shifting_pairing`` (Lind et al.'s
    anti-pairing factor R, 0 = off, the default; they use 0.2),
    ``pressure_gradient`` ("outer": where an interface term sets p_o, the bulk gradient 4.35
    takes pressures relative to the p_o of the nearby free surface; "4.35": as printed),
    ``energy_budget`` (False; True: the flow sums the work of the viscous, interface, body
    and pressure accelerations on the liquid, per step in flow_steps.csv and in the summary).
    Heat (physics ``heat``, docs/thermal.md): ``heat_scheme`` ("explicit", Eq. 4.64, or
    "implicit", Eq. 4.65 with the PETSc prefix ``heat_``), ``mushy_dT`` (Delta T, the half width
    of the mushy band of Eqs. 4.52-4.57, default 2 K), ``dT_control`` (None: no thermal
    sub-steps; a number: the controller of Eq. 7.11 with this temperature change per thermal
    step), ``latent_smoothing`` ("local", default: each particle's own temperature; "sph": the
    neighbour-smoothed latent heat of Eqs. 4.54-4.55, which loses latent heat where temperature
    gradients are steep, docs/thermal.md), ``interface_shepard``
    (0.95: non-wall particles with a Shepard sum at most this are interface particles), and
    ``surface_flux`` (None; a number or a function ``(t, x) -> q`` [W/m^2] heating the
    interface particles).  Surface losses (physics ``radiation``, ``evaporation``): ``ambient_T``
    (T_0 of Eq. 2.54 and the gas temperature of Eq. 2.41, 300 K), ``ambient_pressure`` (p_a,
    101325 Pa).
    Laser (physics ``laser``, docs/laser.md): ``lasers`` (a list of
    :class:`parsph.laser.rays.Laser`), ``ray_density`` (n_ray of Eq. 5.18, 100),
    ``laser_mesh_every`` (n_tr, 5), ``laser_alpha`` (alpha radius in dx, 1.35),
    ``laser_mesh_select`` (None, or a function of the positions giving the particles to mesh),
    ``laser_optics`` ("clean", "aged", "absorber" or a complex index), ``ray_seed`` (0),
    ``ray_radius`` (r_ray,0; None = 2 w0), ``laser_shepard`` (0.95), ``laser_mesh_radius``
    (None: mesh the whole surface; a distance: only within it of a beam axis).
    Surface tension (physics ``young_laplace``, ``csf``, ``wetting``, ``marangoni``,
    docs/surface_tension.md): ``normal_threshold`` (epsilon_n of Eqs. 6.5/6.29 in units of 1/h,
    0.1), ``contact_angle`` (Theta_inf in degrees, for ``wetting``), ``contact_angle_solid``
    (Theta_inf^s of Eq. 6.43 in degrees; None = Theta_inf), ``pairwise_range`` (the pair
    force's range in units of h for ``pairwise_tension``, 2), ``marangoni_layer`` (the
    interfacial layer Marangoni forces act on: None = "mesh" with a laser, else "cone"; see
    :mod:`parsph.physics.marangoni`), ``marangoni_delta`` ("normalised": the surface delta
    scaled by the layer's particles per area; "1/dx" as printed in Eq. 6.56),
    ``shepard_scaling`` (the (1 + 1/S) of Eqs. 6.15 and 6.28, True by default; False: 2 as in
    Eqs. 6.2 and 6.27; "flat": 2 where S^l is at least a flat lattice face's S_flat,
    1 + S_flat/S^l below), ``concave_guard`` (CSF, False: as the thesis; True: no concave
    curvature where S_a < S_flat, see :class:`parsph.physics.surface_tension.CSF`),
    ``nonwetting_normals`` (wetting, Theta_inf > 90: "liquid", the liquid-only normals of
    Eq. 6.6 as the thesis; "all": from all neighbours as Eq. 6.31, see
    :mod:`parsph.physics.wetting`), ``solid_normals`` (wetting: "smoothed", the default, the unit
    solid normal n^sf of Eqs. 6.36-6.43 from Eq. 6.34; "raw": from Eq. 6.33 at the liquid
    particle, as the thesis's symbols read: it holds a drop at an edge better at r0/dx = 6-8,
    not at 12, docs/wetting.md),
    ``laplace_smoothing`` (True: the Young-Laplace p_o averaged over the free-surface band;
    False: per particle as in Eq. 6.16; also for ``csf_force="boundary"``),
    ``csf_force`` ("body": the CSF force of Eq. 6.28 on the particles with a kept normal, as the
    thesis; "boundary": its normal part as the free-surface rows' p_o, see
    :class:`parsph.physics.surface_tension.CSF`), ``csf_delta`` (the body force's delta
    function of Eq. 6.26: "smoothed", the length of the smoothed normal of Eq. 6.5, the
    default; "raw": the length of the raw normal of Eq. 6.4, a probe, not the default, see
    docs/surface_tension.md).
    Time series: ``monitor`` (None, or a function ``(run) -> {name: number}`` evaluated on every
    rank after a step, as a case's ``report``; its rows go to ``<out>/monitor_steps.csv`` and
    to ``run.monitor`` in the report, each with ``step``, ``time`` and ``dt``, the step just
    taken, which is shortened where it lands on an output time or the end) every
    ``monitor_every`` seconds of simulated time (0: every step).
    """

    RUN_CONTROL = ("dx", "h_over_dx", "cfl", "end_time", "max_steps", "output_every",
                   "checkpoint_every", "checkpoint_wall", "checkpoint_keep", "progress_every",
                   "slab_axis", "rebalance_threshold", "escape_distance", "dt", "free_surface_shepard",
                   "free_surface_hysteresis", "max_retries",
                   "viscosity", "wall_pressure", "wall_relaxation", "shifting",
                   "shifting_surface", "shifting_pairing", "pressure_gradient", "heat_scheme",
                   "mushy_dT", "dT_control",
                   "latent_smoothing", "interface_shepard", "surface_flux", "ambient_T",
                   "ambient_pressure", "ray_density", "laser_mesh_every", "laser_alpha",
                   "laser_optics", "ray_seed", "ray_radius", "laser_shepard", "laser_mesh_radius",
                   "normal_threshold", "contact_angle", "contact_angle_solid", "monitor_every",
                   "pairwise_range", "marangoni_layer", "marangoni_delta", "shepard_scaling",
                   "laplace_smoothing", "csf_force", "csf_delta", "concave_guard",
                   "nonwetting_normals", "solid_normals", "energy_budget", "stress_blend",
                   "stress_stabilisation")

    def __init__(self, name, *, physics, dx, end_time, h_over_dx=1.2, cfl=0.25, dim=3,
                 domain=None, periodic=(), max_steps=None, output_every=None, output_fields=None,
                 checkpoint_every=0, checkpoint_wall=0.0, checkpoint_keep=2, progress_every=5.0,
                 slab_axis=None, rebalance_threshold=0.10, escape_distance=None, dt=None, gravity=(0.0, 0.0, 0.0),
                 free_surface_shepard=0.95, free_surface_hysteresis=0.0, max_retries=3,
                 viscosity="4.38",
                 wall_pressure="hydrostatic", wall_relaxation=0.5, shifting=0.0,
                 shifting_surface="fixed", shifting_pairing=0.0, pressure_gradient="outer",
                 energy_budget=False, stress_blend=0.0, stress_stabilisation=0.0,
                 heat_scheme="explicit", mushy_dT=2.0, dT_control=None, latent_smoothing="local",
                 interface_shepard=0.95, surface_flux=None, ambient_T=300.0,
                 ambient_pressure=101325.0, lasers=(), ray_density=100.0, laser_mesh_every=5,
                 laser_alpha=1.35, laser_mesh_select=None, laser_optics="clean", ray_seed=0,
                 ray_radius=None, laser_shepard=0.95, laser_mesh_radius=None,
                 normal_threshold=0.1, contact_angle=None, contact_angle_solid=None,
                 pairwise_range=2.0, marangoni_layer=None, marangoni_delta="normalised",
                 shepard_scaling=None, laplace_smoothing=True, csf_force="body",
                 csf_delta="smoothed", concave_guard=False, nonwetting_normals="liquid",
                 solid_normals="smoothed",
                 monitor=None, monitor_every=0.0, description=""):
        self.name = str(name)
        self.physics = list(physics)
        self.dx = dx
        self.h_over_dx = h_over_dx
        self.cfl = cfl
        self.dim = dim
        self.domain = domain
        self.periodic = tuple(periodic)
        self.end_time = end_time
        self.max_steps = max_steps
        self.output_every = output_every
        self.output_fields = output_fields
        self.checkpoint_every = checkpoint_every
        self.checkpoint_wall = checkpoint_wall
        self.checkpoint_keep = checkpoint_keep
        self.progress_every = progress_every
        self.slab_axis = slab_axis
        self.rebalance_threshold = rebalance_threshold
        self.escape_distance = escape_distance
        self.dt = dt
        # a body acceleration [m/s^2]: three numbers, or a function of time t -> three numbers
        self.gravity = gravity if callable(gravity) else tuple(float(g) for g in gravity)
        self.free_surface_shepard = free_surface_shepard
        self.free_surface_hysteresis = free_surface_hysteresis
        self.max_retries = max_retries
        self.viscosity = viscosity
        self.wall_pressure = wall_pressure
        self.wall_relaxation = wall_relaxation
        self.shifting = shifting
        self.shifting_surface = shifting_surface
        self.shifting_pairing = shifting_pairing
        self.pressure_gradient = pressure_gradient
        self.energy_budget = energy_budget
        self.stress_blend = stress_blend
        self.stress_stabilisation = stress_stabilisation
        self.heat_scheme = heat_scheme
        self.mushy_dT = mushy_dT
        self.dT_control = dT_control
        self.latent_smoothing = latent_smoothing
        self.interface_shepard = interface_shepard
        self.surface_flux = surface_flux
        self.ambient_T = ambient_T
        self.ambient_pressure = ambient_pressure
        self.lasers = list(lasers)
        self.ray_density = ray_density
        self.laser_mesh_every = laser_mesh_every
        self.laser_alpha = laser_alpha
        self.laser_mesh_select = laser_mesh_select
        self.laser_optics = laser_optics
        self.ray_seed = ray_seed
        self.ray_radius = ray_radius
        self.laser_shepard = laser_shepard
        self.laser_mesh_radius = laser_mesh_radius
        self.normal_threshold = normal_threshold
        self.contact_angle = contact_angle
        self.contact_angle_solid = contact_angle_solid
        self.pairwise_range = pairwise_range
        self.marangoni_layer = marangoni_layer
        self.marangoni_delta = marangoni_delta
        self.shepard_scaling = shepard_scaling
        self.laplace_smoothing = laplace_smoothing
        self.csf_force = csf_force
        self.csf_delta = csf_delta
        self.concave_guard = concave_guard
        self.nonwetting_normals = nonwetting_normals
        self.solid_normals = solid_normals
        self.monitor = monitor
        self.monitor_every = monitor_every
        self.description = description
        self.blocks = []
        self.report = None  # report(run) -> dict(metrics=..., reference=..., errors=...)

    # ---- declaration
    def add(self, name, shape, *, species, material, **initial):
        if any(b.name == name for b in self.blocks):
            raise InputError(f"block '{name}'", "a unique block name", "a duplicate")
        self.blocks.append(Block(name, shape, species, material, initial))
        return self

    @property
    def h(self):
        return self.h_over_dx * self.dx

    @property
    def r_max(self):
        return 2.0 * self.h  # Wendland C2 support (Eq. 4.21)

    @property
    def escape_margin(self):
        """How far outside the domain a particle is removed (None: never); see the class doc."""
        if self.escape_distance is None:
            return self.r_max if self.domain is not None else None
        e = float(self.escape_distance)
        return e if np.isfinite(e) else None

    # ---- checks that need no particles
    def check(self):
        if not isinstance(self.dx, (int, float)) or not np.isfinite(self.dx) or self.dx <= 0:
            raise InputError("dx", "a particle spacing > 0", self.dx)
        if not (self.h_over_dx > 0):
            raise InputError("h_over_dx", "a number > 0", self.h_over_dx)
        if not (self.cfl > 0):
            raise InputError("cfl", "a number > 0", self.cfl)
        if self.dim != 3:
            raise InputError("dim", "3 (one- and two-dimensional scenes are not supported yet)", self.dim)
        if self.end_time is None or not (self.end_time > 0):
            raise InputError("end_time", "a simulated end time > 0", self.end_time)
        for ax in self.periodic:
            if ax not in (0, 1, 2):
                raise InputError("periodic", "axes among 0, 1, 2", self.periodic)
        if self.periodic and self.domain is None:
            raise InputError("domain", "an explicit domain (lo, hi) when an axis is periodic", None)
        if self.periodic:
            lo, hi = (np.asarray(v, float) for v in self.domain)
            for ax in self.periodic:
                length = hi[ax] - lo[ax]
                cells = length / float(self.dx)
                if length < 2 * self.r_max:
                    raise InputError(f"domain (periodic axis {ax})",
                                     f"a period of at least 2 r_max = {2 * self.r_max:g}", length)
                if abs(cells - round(cells)) > 1e-6:
                    raise InputError(f"domain (periodic axis {ax})",
                                     f"a period that is a multiple of dx = {self.dx:g} (so the "
                                     "lattice closes on itself)", length)
        e = self.escape_distance
        if e is not None and (isinstance(e, bool) or not isinstance(e, (int, float, np.integer,
                                                                       np.floating)) or not e >= 0):
            raise InputError("escape_distance", "None or a distance >= 0 (math.inf: never remove)",
                             self.escape_distance)
        if self.slab_axis not in (None, 0, 1, 2):
            raise InputError("slab_axis", "None or one of 0, 1, 2", self.slab_axis)
        if not self.blocks:
            raise InputError("blocks", "at least one particle block (scene.add)", "none")
        if self.dt is not None and not (self.dt > 0):
            raise InputError("dt", "None or a fixed time step > 0", self.dt)
        if self.max_steps is not None and (isinstance(self.max_steps, bool) or
                                           not isinstance(self.max_steps, (int, np.integer)) or
                                           self.max_steps < 0):
            raise InputError("max_steps", "None or a step count >= 0", self.max_steps)
        for name in ("checkpoint_every", "checkpoint_wall", "progress_every", "rebalance_threshold"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer)) or not v >= 0:
                raise InputError(name, "a number >= 0", v)
        if isinstance(self.checkpoint_keep, bool) or not isinstance(self.checkpoint_keep, (int, np.integer)) \
                or self.checkpoint_keep < 1:
            raise InputError("checkpoint_keep", "a whole number >= 1", self.checkpoint_keep)
        if self.output_every is not None and (not isinstance(self.output_every, (int, float)) or
                                              not self.output_every >= 0):
            raise InputError("output_every", "None or a simulated time >= 0 between outputs",
                             self.output_every)

    # ---- particle generation (every rank generates the same lattice)
    def lattice_origin(self):
        if self.domain is not None:
            return np.asarray(self.domain[0], float)
        lo = np.min([b.shape.bounds()[0] for b in self.blocks], axis=0)
        return lo

    def generate(self):
        """Positions, block index and species of all particles, checked.

        Returns a dict with ``x`` (n, 3), ``block`` (n,), ``species`` (n,) in block order.
        """
        self.check()
        dx = float(self.dx)
        origin = self.lattice_origin()
        xs, blocks = [], []
        for bi, b in enumerate(self.blocks):
            lo, hi = b.shape.bounds()
            i0 = np.floor((np.asarray(lo) - origin) / dx - 0.5).astype(int)
            i1 = np.ceil((np.asarray(hi) - origin) / dx - 0.5).astype(int)
            axes = [origin[d] + (np.arange(i0[d], i1[d] + 1) + 0.5) * dx for d in range(3)]
            pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
            pts = pts[b.shape.contains(pts)]
            if len(pts) == 0:
                raise InputError(f"block '{b.name}'", "a shape that holds at least one particle "
                                 f"at dx = {dx:g}", "an empty block")
            xs.append(pts)
            blocks.append(np.full(len(pts), bi, np.int32))
        x = np.concatenate(xs)
        block = np.concatenate(blocks)
        species = np.array([b.species_id for b in self.blocks], np.int8)[block]
        self._check_domain(x, block)
        self._check_overlap(xs)
        return dict(x=x, block=block, species=species)

    def domain_bounds(self, x=None):
        if self.domain is not None:
            return np.asarray(self.domain[0], float), np.asarray(self.domain[1], float)
        lo = x.min(axis=0) - 0.5 * self.dx
        hi = x.max(axis=0) + 0.5 * self.dx
        return lo, hi

    def _check_domain(self, x, block):
        if self.domain is None:
            return
        lo, hi = self.domain_bounds()
        if np.any(hi <= lo):
            raise InputError("domain", "(lo, hi) with hi > lo on every axis", self.domain)
        out = np.any((x < lo) | (x > hi), axis=1)
        for ax in self.periodic:  # the periodic end face itself belongs to the next period
            out |= x[:, ax] >= hi[ax]
        if out.any():
            i = int(np.argmax(out))
            raise InputError(f"block '{self.blocks[block[i]].name}'",
                             f"particles inside the domain {lo.tolist()} .. {hi.tolist()}",
                             f"{int(out.sum())} particles outside, e.g. at {x[i].tolist()}")

    def _check_overlap(self, xs):
        from scipy.spatial import cKDTree

        tol = 0.5 * float(self.dx)
        for i in range(len(xs)):
            li, hi_ = xs[i].min(axis=0) - tol, xs[i].max(axis=0) + tol
            tree = None
            for j in range(i + 1, len(xs)):
                cand = xs[j][np.all((xs[j] >= li) & (xs[j] <= hi_), axis=1)]
                if len(cand) == 0:
                    continue
                tree = tree or cKDTree(xs[i])
                d, _ = tree.query(cand, k=1, distance_upper_bound=tol)
                n = int(np.sum(np.isfinite(d)))
                if n:
                    raise InputError(f"blocks '{self.blocks[i].name}' and '{self.blocks[j].name}'",
                                     "blocks that do not overlap",
                                     f"{n} particles closer than dx/2 to the other block")

    def summary_lines(self):
        lines = [f"scene {self.name}: physics = {', '.join(self.physics) or '(none)'}",
                 f"  dx = {self.dx:g}, h = {self.h:g} ({self.h_over_dx:g} dx), r_max = {self.r_max:g}, "
                 f"cfl = {self.cfl:g}"]
        return lines
