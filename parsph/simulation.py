"""The run: set-up from a scene or a checkpoint, the time loop, output, checkpoints, summary.

The framework owns everything a case file does not declare: particle generation and layout,
the neighbour list, ghost refreshes for the fields each term reads, the time step (the minimum
of the declared terms' limits times the CFL factor, Eq. 4.66), ParaView output, checkpoints
(at the end, every N steps, every T seconds of wall time and on SIGTERM), the progress line
and ``summary.json``.
"""
import glob
import json
import os
import signal
import time

import numpy as np

from . import __version__
from .decomposition import Reducer, SlabDecomposition
from .errors import InputError, SimulationError
from .io import XdmfSeries, read_attrs, read_rows, write_snapshot
from .io.log import get_logger
from .io.steps import StepTable
from .kernels import NeighbourList
from .particles import Particles
from .physics import Context, build_terms
from .physics.base import land
from .scene import SPECIES, SPECIES_NAMES
from .timing import Timers, read_steal, steal_percent

SIGTERM_EXIT = 143


class Prepared:
    """Everything checked before the first step (no file written, no collective call)."""

    def __init__(self, scene, params, case_path, restart=None):
        self.scene = scene
        self.params = params
        self.case_path = case_path
        self.terms = build_terms(scene)
        self.generated = scene.generate()
        self.domain = scene.domain_bounds(self.generated["x"])
        for term in self.terms:
            term.check(scene, self.generated)
        self.fields = {}
        for term in self.terms:
            self.fields.update(term.fields)
        self._check_initial()
        known = set(self.fields) | {"x", "gid", "species", "block", "vol"}
        for f in scene.output_fields or ():
            if f not in known:
                raise InputError("output_fields", f"fields among {sorted(known)}", repr(f))
        if scene.dt is None and not self.terms:
            raise InputError("dt", "a fixed time step (scene dt) when no declared physics limits it",
                             None)
        self.restart = None
        self.restart_attrs = None
        if restart is not None:
            self._check_restart(restart)

    def _check_initial(self):
        for b in self.scene.blocks:
            for f in b.initial:
                if f not in self.fields:
                    raise InputError(f"block '{b.name}'.{f}",
                                     f"an initial value of a field of the declared physics "
                                     f"({', '.join(sorted(self.fields)) or 'none'})", "an unknown field")
        for term in self.terms:
            for f in getattr(term, "initial_required", ()):
                for b in self.scene.blocks:
                    if f not in b.initial:
                        raise InputError(f"block '{b.name}'.{f}",
                                         f"an initial value (physics '{term.name}' evolves {f})", "none")

    def _check_restart(self, path):
        if os.path.isdir(path):
            path = os.path.join(path, "checkpoints", "latest.h5")
        try:
            attrs = read_attrs(path)
        except (OSError, KeyError, ValueError) as exc:
            raise InputError("--restart", "a readable parsph checkpoint (HDF5)", f"{path!r}: {exc}") from exc
        if attrs.get("kind") != "checkpoint":
            raise InputError("--restart", "a checkpoint (checkpoints/*.h5), not an output snapshot", path)
        if attrs.get("case") != self.scene.name:
            raise InputError("--restart", f"a checkpoint of case '{self.scene.name}'",
                             f"one of case '{attrs.get('case')}'")
        for key, now in (("dx", float(self.scene.dx)), ("h", float(self.scene.h))):
            then = attrs.get(key)
            if then is None or abs(then - now) > 1e-12 * abs(now):
                raise InputError("--restart", f"a checkpoint made with {key} = {now:g} (this scene's)",
                                 f"one made with {key} = {then}")
        need = set(self.fields) | {"x", "gid", "species", "block", "vol"}
        missing = need - set(attrs["fields"])
        if missing:
            raise InputError("--restart", f"a checkpoint holding the fields {sorted(need)}",
                             f"one without {sorted(missing)}")
        self.restart = os.path.realpath(path)
        self.restart_attrs = attrs

    # ---- what `info` prints
    def describe(self, ranks=1):
        s = self.scene
        g = self.generated
        lines = s.summary_lines()
        lo, hi = s.domain_bounds(g["x"])
        lines.append(f"  domain = {np.round(lo, 12).tolist()} .. {np.round(hi, 12).tolist()}, "
                     f"periodic axes = {list(s.periodic) or 'none'}")
        e = s.escape_margin
        lines.append("  particles that leave the domain: " + (
            f"removed beyond {e:g} m outside it (escape_distance)" if e is not None else
            "kept (escape_distance" + (" = inf)" if s.domain is not None else
                                        "; the scene declares no domain)")))
        n = len(g["x"])
        lines.append(f"  particles = {n}")
        for sid, name in SPECIES_NAMES.items():
            c = int(np.sum(g["species"] == sid))
            if c:
                lines.append(f"    {name:7s} {c}")
        for bi, b in enumerate(s.blocks):
            lines.append(f"    block '{b.name}': {int(np.sum(g['block'] == bi))} {b.species} "
                         f"particles, material {b.material!r}")
        p = self.empty_particles()
        bpp = p.bytes_per_particle()
        nbrs = 4.0 / 3.0 * np.pi * (s.r_max / s.dx) ** 3
        ghost_frac = 0.15 if ranks > 1 else 0.05
        mem = n * (bpp * (1 + ghost_frac) + nbrs * 4 + 8 + 3 * 8)
        lines.append(f"  fields = {', '.join(p.fields)} ({bpp} bytes/particle); about "
                     f"{nbrs:.0f} neighbours each")
        lines.append(f"  estimated memory = {mem / 2**20:.1f} MiB in all ({mem / ranks / 2**20:.1f} MiB "
                     f"per rank on {ranks} rank{'s' if ranks > 1 else ''})")
        out_fields = output_fields(s, self.terms)
        if s.output_every:
            n_out = int(np.floor(s.end_time / s.output_every + 1e-9)) + 1
            lines.append(f"  output: every {s.output_every:g} s of simulated time ({n_out} outputs), "
                         f"fields x, {', '.join(out_fields) or '-'}")
        else:
            lines.append(f"  output: first and last state, fields x, {', '.join(out_fields) or '-'}")
        ck = ["at the end", "on SIGTERM"]
        if s.checkpoint_every:
            ck.insert(0, f"every {s.checkpoint_every} steps")
        if s.checkpoint_wall:
            ck.insert(0, f"every {s.checkpoint_wall:g} s of wall time")
        lines.append(f"  checkpoints: {', '.join(ck)} (keep {s.checkpoint_keep})")
        lines.append(f"  end time = {s.end_time:g} s" + (f", max steps = {s.max_steps}" if s.max_steps else ""))
        dt = self.estimate_dt()
        if np.isfinite(dt):
            lines.append(f"  time step (initial estimate) = {dt:.4g} s, about "
                         f"{int(np.ceil(s.end_time / dt))} steps")
        return "\n".join(lines)

    def estimate_dt(self):
        if self.scene.dt is not None:
            return float(self.scene.dt)
        p = self.initial_particles(0, 1)
        lim = min([t.dt_limit(p) for t in self.terms] + [np.inf])
        cap = min([t.dt_max(p) for t in self.terms] + [np.inf])
        return min(self.scene.cfl * lim, cap)

    def empty_particles(self):
        """No particles, but every field of the declared physics allocated."""
        p = Particles()
        for name, (dt, comps) in self.fields.items():
            p.add_field(name, dt, comps)
        return p

    def initial_particles(self, rank, size):
        """This rank's even share of the generated particles, with every field initialised."""
        g = self.generated
        n = len(g["x"])
        lo, hi = rank * n // size, (rank + 1) * n // size
        p = self.empty_particles()
        data = {k: np.zeros((hi - lo,) + v.shape[1:], dtype=v.dtype) for k, v in p.fields.items()}
        data["x"] = g["x"][lo:hi]
        data["gid"] = np.arange(lo, hi, dtype=np.int64)
        data["species"] = g["species"][lo:hi]
        data["block"] = g["block"][lo:hi]
        data["vol"] = np.full(hi - lo, float(self.scene.dx) ** self.scene.dim)
        p.set_owned(data)
        # the blocks' initial values before the terms initialise (material properties may
        # depend on the initial temperature) and after (an explicit initial value wins)
        self._apply_initial(p)
        for term in self.terms:
            term.initialise(p, self.scene)
        self._apply_initial(p)
        return p

    def _apply_initial(self, p):
        x = p.owned("x")
        blocks = p.owned("block")
        for bi, b in enumerate(self.scene.blocks):
            sel = blocks == bi
            for f, val in b.initial.items():
                p.owned(f)[sel] = val(x[sel]) if callable(val) else val


def output_fields(scene, terms):
    if scene.output_fields is not None:
        return list(scene.output_fields)
    out = []
    for t in terms:
        out += [f for f in t.output if f not in out]
    return out


class RunView:
    """What a case's ``report(run)`` sees: owned values and global reductions, no MPI."""

    def __init__(self, sim):
        self._sim = sim
        self.t = sim.t
        self.step = sim.step
        self.dt = float(sim.dt)   # the step just taken (NaN before the first)
        self.scene = sim.scene
        self.params = sim.params
        red = sim.reducer
        self.sum, self.max, self.min = red.sum, red.max, red.min

    def field(self, name, species=None):
        p = self._sim.particles
        v = p.owned(name)
        if species is None:
            return v
        return v[p.owned("species") == SPECIES[species]]

    def x(self, species=None):
        return self.field("x", species)

    def count(self, species=None):
        return self._sim.reducer.isum(len(self.field("gid", species)))

    @property
    def monitor(self):
        """The rows of the scene's ``monitor`` so far (dicts with ``step``, ``time`` and its
        names), the same on every rank."""
        return list(self._sim.monitor_rows)

    def term_report(self, name):
        """The figures a declared physics reports (its ``report()``, as in summary.json)."""
        for t in self._sim.terms:
            if t.name == name:
                return t.report()
        raise KeyError(f"physics '{name}' is not declared")


class Simulation:
    #: removals of escaped particles logged one by one (with examples); later ones are counted
    MAX_ESCAPE_WARNINGS = 5

    def __init__(self, prepared, comm, out_dir, quiet=False, argv=None):
        self.prep = prepared
        self.scene = prepared.scene
        self.params = prepared.params
        self.terms = prepared.terms
        self.comm = comm
        self.rank = comm.Get_rank()
        self.size = comm.Get_size()
        self.reducer = Reducer(comm)
        self.out_dir = out_dir
        self.ckpt_dir = os.path.join(out_dir, "checkpoints")
        self.quiet = quiet
        self.argv = list(argv or [])
        self.log = get_logger()
        self.timers = Timers()
        self.t = 0.0
        self.step = 0
        self.dt = np.nan
        self.output_index = 0
        self.next_output = 0.0
        self.sigterm = False
        self._escape_warnings = 0
        self.dt_first = None
        self.moves = any(t.moves_particles for t in self.terms)
        self.managed_layout = any(t.manages_layout for t in self.terms)
        self.can_retry = any(t.can_retry for t in self.terms)
        self.solvers = []
        self.step_tables = {}
        self.monitor_rows = []
        self.next_monitor = 0.0
        self._setup()

    # ------------------------------------------------------------------ set-up
    def _setup(self):
        s = self.scene
        lo, hi = self.prep.domain
        self.decomp = SlabDecomposition(self.comm, lo, hi, s.periodic, s.slab_axis, s.r_max,
                                        s.rebalance_threshold, self.timers, s.escape_margin)
        prep = self.prep
        if prep.restart is None:
            self.particles = prep.initial_particles(self.rank, self.size)
            self.decomp.distribute(self.particles)
            self.restarted_from = None
            self.wall_before = 0.0
            self.n_escaped = 0
        else:
            a = prep.restart_attrs
            same = a["ranks"] == self.size
            self.particles = prep.empty_particles()
            data = read_rows(prep.restart, self.comm, list(self.particles.fields), same)
            self.particles.set_owned(data)
            self.decomp.distribute(self.particles, cuts=a["cuts"] if same else None)
            self.t = float(a["t"])
            self.step = int(a["step"])
            self.output_index = int(a["output_index"])
            self.next_output = float(a["next_output"])
            self.restarted_from = prep.restart
            # wall time the run had spent before this checkpoint (None: a checkpoint that
            # predates the attribute)
            before = a.get("wall_time_s")
            self.wall_before = None if before is None else float(before)
            self.n_escaped = int(a.get("particles_escaped", 0))
        # a checkpoint holds the positions after a step, before the next step removes those
        # that left; a fresh start has none (the scene checked the domain)
        self.n_escaped += self.decomp.take_escaped()[0]
        self.prep.generated = None  # the replicated lattice is not needed once distributed
        self.neighbours = None
        self._t_wall0 = None       # the time loop's start (run), for the checkpoints' wall time
        self._nbr_version = -1
        self.ctx = Context(self.particles, None, s, self.timers)
        self.ctx.refresh = self._refresh_now
        self.ctx.update_layout = self._update_layout
        self.ctx.numbering = self._numbering
        self.ctx.linear_solver = self._linear_solver
        self.ctx.reduce = self.reducer
        if self.restarted_from is not None:
            for term in self.terms:
                term.restore(prep.restart_attrs.get("terms", {}).get(term.name, {}))
        self.n_global = self.reducer.isum(self.particles.n_own)
        self.series = XdmfSeries(self.comm, self.out_dir, output_fields(s, self.terms))
        if self.restarted_from is not None:
            self.series.entries = self._restore_series()

    def _restore_series(self):
        """Rebuild the XDMF entry list from the output files already on disk (before t)."""
        entries = []
        for path in sorted(glob.glob(os.path.join(self.out_dir, "particles_*.h5"))):
            try:
                a = read_attrs(path)
            except (OSError, KeyError):
                continue
            if a.get("time", np.inf) <= self.t + 1e-15:
                fields = a["fields"]
                spec = {k: (np.dtype(dt), 1 if len(shape) == 1 else shape[1])
                        for k, (dt, shape) in fields.items() if k not in ("x", "topology")}
                entries.append((a["time"], os.path.basename(path), fields["x"][1][0], spec))
        return entries

    def _refresh_now(self, names):
        """A term's explicit refresh: it has just written ``names`` (or needs them current)."""
        self.decomp.invalidate(names)
        self.decomp.require(self.particles, names)

    def _update_layout(self):
        self.decomp.update(self.particles)
        return self._neighbours()

    def _numbering(self, n_own):
        """(offset, total) of a global numbering of ``n_own`` rows per rank (exclusive scan)."""
        offset = self.comm.exscan(int(n_own)) or 0
        return offset, self.reducer.isum(n_own)

    def _linear_solver(self, prefix, defaults):
        from .solvers.krylov import LinearSolver

        solver = LinearSolver(self.comm, prefix, defaults)
        self.solvers.append(solver)
        self.log.info(f"linear solver {solver.describe()}")
        return solver

    def _neighbours(self):
        if self._nbr_version != self.decomp.version:
            with self.timers("neighbours"):
                p = self.particles
                self.neighbours = NeighbourList(p["x"], p.n_own, self.scene.r_max)
            self._nbr_version = self.decomp.version
            self.ctx.neighbours = self.neighbours
        return self.neighbours

    # ------------------------------------------------------------------ time step
    def time_step(self):
        s = self.scene
        if s.dt is not None:
            dt = float(s.dt)
        else:
            lim = min([t.dt_limit(self.particles) for t in self.terms] + [np.inf])
            cap = min([t.dt_max(self.particles) for t in self.terms] + [np.inf])
            lim, cap = self.reducer.min(np.array([lim, cap]))
            dt = min(s.cfl * lim, cap)
        if not np.isfinite(dt) or dt <= 0:
            raise SimulationError(f"time step is {dt} at step {self.step} (t = {self.t:g})")
        if self.dt_first is None:
            self.dt_first = dt
        elif dt < 1e-6 * self.dt_first:  # a CFL step that collapses means the state blew up
            raise SimulationError(f"the time step collapsed to {dt:.3e} s at step {self.step} "
                                  f"(t = {self.t:g}; the run started with {self.dt_first:.3e} s): "
                                  "velocities or accelerations have grown without bound")
        return land(dt, self.t, (s.end_time, self.next_output))

    def advance(self, dt):
        p = self.particles
        if self.moves and not self.managed_layout:
            self.decomp.update(p)
        self._neighbours()
        self.ctx.time = self.t
        for term in self.terms:
            if not term.steps:
                continue
            self.decomp.require(p, term.reads)
            with self.timers(term.name):
                term.step(self.ctx, dt)
            self.decomp.invalidate(term.writes)
        self.t += dt
        self.step += 1

    def advance_with_retry(self, dt):
        """One step; a term that raises RetryStep gets the step again with half the time step,
        up to ``scene.max_retries`` times, then the run stops with a checkpoint of the last good
        state."""
        from .physics.base import RetryStep

        if not self.can_retry:
            self.advance(dt)
            return dt
        saved = {k: v.copy() for k, v in self.particles.owned_data().items()}
        cuts = np.array(self.decomp.cuts)
        states = [t.state() for t in self.terms]
        for attempt in range(int(self.scene.max_retries) + 1):
            try:
                self.advance(dt)
                return dt
            except RetryStep as exc:
                reason = str(exc)
                self.decomp.take_escaped()   # the step is repeated: its removals count then
                self.particles.set_owned({k: v.copy() for k, v in saved.items()})
                self.decomp.distribute(self.particles, cuts=cuts)
                for term, st in zip(self.terms, states):
                    term.restore(st)
                if attempt < self.scene.max_retries:
                    self.log.warning(f"step {self.step + 1}: {reason}; retrying with dt = {dt / 2:.4g}")
                    dt = dt / 2
        self.write_checkpoint("last good state before failure")
        raise SimulationError(f"step {self.step + 1} failed {int(self.scene.max_retries) + 1} times "
                              f"(last: {reason}); the checkpoint holds the state before it")

    def _nonfinite(self):
        p = self.particles
        for term in self.terms:
            for f in term.writes:
                if not np.all(np.isfinite(p.owned(f))):
                    return f
        return None

    # ------------------------------------------------------------------ I/O
    def write_output(self):
        with self.timers("output"):
            self.series.write(self.particles, self.t, self.step, self.output_index)
        self.output_index += 1
        if self.scene.output_every:
            while self.next_output <= self.t * (1 + 1e-12) + 1e-300:
                self.next_output += self.scene.output_every
        else:
            self.next_output = np.inf

    def write_checkpoint(self, reason):
        s = self.scene
        with self.timers("checkpoint"):
            p = self.particles
            path = os.path.join(self.ckpt_dir, f"step_{self.step:08d}.h5")
            attrs = dict(kind="checkpoint", case=self.scene.name, step=self.step, t=self.t,
                         dt=self.dt if np.isfinite(self.dt) else None, ranks=self.size,
                         cuts=np.asarray(self.decomp.cuts).tolist(), params=_jsonable(self.params),
                         dx=float(s.dx), h=float(s.h),
                         physics=self.scene.physics, output_index=self.output_index,
                         next_output=self.next_output if np.isfinite(self.next_output) else 1e300,
                         reason=reason, version=__version__,
                         wall_time_s=self._wall_total(), particles_escaped=self.n_escaped,
                         terms={t.name: t.state() for t in self.terms})
            write_snapshot(self.comm, path, p.owned_data(), attrs, atomic=True)
            if self.rank == 0:
                latest = os.path.join(self.ckpt_dir, "latest.h5")
                tmp = latest + ".tmp"
                if os.path.lexists(tmp):
                    os.remove(tmp)
                os.symlink(os.path.basename(path), tmp)
                os.replace(tmp, latest)
                old = sorted(glob.glob(os.path.join(self.ckpt_dir, "step_*.h5")))
                for f in old[:-max(1, int(self.scene.checkpoint_keep))]:
                    os.remove(f)
            self.comm.Barrier()
        self.log.info(f"checkpoint ({reason}): {path}")
        return path

    def _wall_total(self, wall=None):
        """Wall time of the run's time loops so far, restarts included: the checkpoint's
        recorded total plus this run's (``wall``, or the time since the loop started)."""
        if wall is None:
            wall = 0.0 if self._t_wall0 is None else time.perf_counter() - self._t_wall0
        return (self.wall_before or 0.0) + wall

    # ------------------------------------------------------------------ loop
    def _on_sigterm(self, signum, frame):
        self.sigterm = True

    def run(self, end_time=None, max_steps=None):
        s = self.scene
        end_time = s.end_time if end_time is None else end_time
        s.end_time = end_time
        max_steps = s.max_steps if max_steps is None else max_steps
        log = self.log
        t_wall0 = self._t_wall0 = time.perf_counter()
        steal0 = read_steal()
        if self.rank == 0 and os.path.exists(os.path.join(self.out_dir, "summary.json")):
            os.remove(os.path.join(self.out_dir, "summary.json"))  # never leave a stale one
        old_handler = signal.signal(signal.SIGTERM, self._on_sigterm)
        status = "completed"
        log.info(f"parsph {__version__}: case {s.name} on {self.size} rank(s), "
                 f"{self.n_global} particles")
        log.info(f"physics: {', '.join(s.physics) or '(none)'}")
        if self.restarted_from:
            log.info(f"restart from {self.restarted_from} at step {self.step}, t = {self.t:.6g}")
        if self.restarted_from is None:
            self.write_output()
            self._monitor(force=True)
        else:
            self._reload_monitor()
        last_progress = time.perf_counter()
        last_ckpt_wall = time.perf_counter()
        steps_this_run = 0
        t_start = self.t
        try:
            while True:
                done_time = self.t >= end_time * (1 - 1e-12)
                done_steps = max_steps is not None and self.step >= max_steps
                wall_due = bool(s.checkpoint_wall) and self.rank == 0 and \
                    time.perf_counter() - last_ckpt_wall >= s.checkpoint_wall
                bad = self._nonfinite() if steps_this_run else None
                flags = self.reducer.max(np.array([self.sigterm, wall_due, bad is not None], float))
                if flags[2]:
                    raise SimulationError(f"field '{bad or '?'}' is not finite after step {self.step} "
                                          f"(t = {self.t:.6g}); checkpoints written before hold good states")
                if flags[0]:
                    status = "interrupted"
                    log.warning(f"SIGTERM received: writing a checkpoint at step {self.step} and stopping")
                    break
                if done_time or done_steps:
                    break
                if flags[1]:
                    self.write_checkpoint("wall time")
                    last_ckpt_wall = time.perf_counter()
                self.dt = self.advance_with_retry(self.time_step())
                steps_this_run += 1
                self._report_escaped()
                self._record_step()
                self._monitor()
                if self.t >= self.next_output * (1 - 1e-12):
                    self.write_output()
                if s.checkpoint_every and self.step % s.checkpoint_every == 0:
                    self.write_checkpoint("cadence")
                now = time.perf_counter()
                if self.rank == 0 and now - last_progress >= s.progress_every:
                    last_progress = now
                    log.info(self._progress(now - t_wall0, steps_this_run, t_start, end_time))
        finally:
            signal.signal(signal.SIGTERM, old_handler)
            for table in self.step_tables.values():
                table.close()
            for solver in self.solvers:  # PETSc destructors are collective: all ranks here
                solver.destroy()
            self.solvers = []
        if not self.series.entries or self.series.entries[-1][0] < self.t:
            self.write_output()
        self.write_checkpoint("end" if status == "completed" else "SIGTERM")
        wall = time.perf_counter() - t_wall0
        steal = steal_percent(steal0, read_steal())
        if self.rank == 0:
            log.info(self._progress(wall, steps_this_run, t_start, end_time))
        summary = self.summary(wall, steps_this_run, status, steal)
        return summary

    def _monitor(self, force=False):
        """Evaluate the scene's ``monitor`` (every rank: it may reduce) when it is due."""
        s = self.scene
        if s.monitor is None or (not force and self.t < self.next_monitor * (1 - 1e-12)):
            return
        with self.timers("monitor"):
            row = {"step": self.step, "time": self.t, "dt": float(self.dt)}
            row.update({k: float(v) for k, v in (s.monitor(RunView(self)) or {}).items()})
            self.monitor_rows.append(row)
            self._monitor_due_after(self.t)
            if self.rank == 0:
                if "monitor" not in self.step_tables:
                    self.step_tables["monitor"] = StepTable(
                        self.out_dir, "monitor", self.step - 1 if self.restarted_from else None)
                rec = {k: v for k, v in row.items() if k not in ("step", "time", "dt")}
                self.step_tables["monitor"].append(self.step, self.t, self.dt, rec)

    def _reload_monitor(self):
        """After a restart: the monitor rows up to the checkpoint's step, from monitor_steps.csv
        of the output folder, or, where that has none (a restart into another ``--out``), of the
        folder the checkpoint was written in; those rows are then copied into the new folder's
        table, so that it holds the whole series."""
        import csv

        if self.scene.monitor is None:
            return
        path = os.path.join(self.out_dir, "monitor_steps.csv")
        copy = False
        if not os.path.exists(path):
            origin = os.path.dirname(os.path.dirname(os.path.abspath(self.restarted_from)))
            path = os.path.join(origin, "monitor_steps.csv")
            copy = True
            if not os.path.exists(path):
                return
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["step"]) <= self.step]

        def values(r):
            return {k: float(v) for k, v in r.items() if k not in ("step", "time", "dt")
                    and v not in ("", None)}

        for r in rows:
            self.monitor_rows.append(dict({"step": int(r["step"]), "time": float(r["time"]),
                                           "dt": float(r["dt"])}, **values(r)))
        if copy and rows and self.rank == 0:
            table = StepTable(self.out_dir, "monitor", self.step - 1)
            self.step_tables["monitor"] = table
            for r in rows:
                table.append(int(r["step"]), float(r["time"]), float(r["dt"]), values(r))
        if self.monitor_rows:
            self._monitor_due_after(self.monitor_rows[-1]["time"])

    def _monitor_due_after(self, t):
        """Move the next monitor time past ``t`` on the ``monitor_every`` cadence (0: every step)."""
        every = self.scene.monitor_every
        if every:
            while self.next_monitor <= t * (1 + 1e-12):
                self.next_monitor += every

    def _report_escaped(self):
        """Count and log the particles the decomposition removed in the step just taken."""
        count, examples = self.decomp.take_escaped()
        if not count:
            return
        self.n_escaped += count
        self.n_global -= count
        self._escape_warnings += 1
        if self._escape_warnings > self.MAX_ESCAPE_WARNINGS:
            return
        lo, hi = self.decomp.lo, self.decomp.hi
        ex = "; ".join(
            f"gid {e['gid']} ({SPECIES_NAMES.get(e['species'], e['species'])}) at "
            f"({', '.join(f'{c:.4g}' for c in e['x'])}) m"
            + (f", |u| = {np.linalg.norm(e['u']):.3g} m/s" if "u" in e else "") for e in examples)
        self.log.warning(
            f"step {self.step} (t = {self.t:.6g} s): {count} particle(s) left the domain "
            f"{np.round(lo, 12).tolist()} .. {np.round(hi, 12).tolist()} by more than "
            f"escape_distance = {self.decomp.escape:.4g} m and were removed ({self.n_escaped} "
            f"in all, {self.n_global} left): {ex}"
            + ("; later removals are only counted (the progress line's 'escaped', "
               "summary.json's particles_escaped)"
               if self._escape_warnings == self.MAX_ESCAPE_WARNINGS else ""))

    def _record_step(self):
        if self.rank != 0:
            return
        for term in self.terms:
            rec = term.step_record()
            if rec is None:
                continue
            if term.name not in self.step_tables:
                self.step_tables[term.name] = StepTable(
                    self.out_dir, term.name, self.step - 1 if self.restarted_from else None)
            self.step_tables[term.name].append(self.step, self.t, self.dt, rec)

    def _progress(self, wall, steps, t_start, end_time):
        rate = steps / wall if wall > 0 else 0.0
        frac = self.t / end_time if end_time > 0 else 1.0
        sim_rate = (self.t - t_start) / wall if wall > 0 else 0.0
        eta = (end_time - self.t) / sim_rate if sim_rate > 0 else float("inf")
        eta_s = _hms(eta) if np.isfinite(eta) else "?"
        extra = "".join(f"  {ln}" for ln in (t.log_line() for t in self.terms) if ln)
        if self.n_escaped:
            extra += f"  escaped {self.n_escaped}"
        return (f"step {self.step:7d}  t = {self.t:.4e} / {end_time:.4e} s ({100 * frac:5.1f} %)  "
                f"dt = {self.dt:.3e} s  {rate:7.2f} steps/s  ETA {eta_s}{extra}")

    # ------------------------------------------------------------------ summary
    def summary(self, wall, steps_this_run, status, steal):
        s = self.scene
        report = {}
        if s.report is not None:
            report = s.report(RunView(self)) or {}
        timers = self.comm.gather(self.timers.as_dict(), root=0)
        counts = self.comm.gather(int(self.particles.n_own), root=0)
        ghosts = self.comm.gather(int(self.particles.n_ghost), root=0)
        species = {}
        for sid, name in SPECIES_NAMES.items():
            c = self.reducer.isum(int(np.sum(self.particles.owned("species") == sid)))
            if c:
                species[name] = c
        term_reports = {t.name: t.report() for t in self.terms}   # on every rank: may reduce
        if self.rank != 0:
            return None
        comm_keys = ("halo", "migrate", "ghost_plan")
        step_keys = comm_keys + ("neighbours",) + tuple(t.name for t in self.terms)
        per_rank = []
        for tm in timers:
            comm_s = sum(tm.get(k, {}).get("seconds", 0.0) for k in comm_keys)
            # own seconds: the flow's step includes the halo, neighbour and interface timers
            step_s = sum(tm.get(k, {}).get("own_seconds", 0.0) for k in step_keys)
            per_rank.append({"comm_s": comm_s, "step_s": step_s})
        comm_share = max(r["comm_s"] for r in per_rank) / max(max(r["step_s"] for r in per_rank), 1e-300)
        out = {
            "case": s.name,
            "ranks": self.size,
            "particles": self.n_global,
            "particles_escaped": self.n_escaped,
            "particles_by_species": species,
            "steps": self.step,
            "steps_this_run": steps_this_run,
            "sim_time": self.t,
            "wall_time_s": self._wall_total(wall),
            "wall_time_this_run_s": wall,
            "wall_time_before_s": self.wall_before,
            "physics": list(s.physics),
            "metrics": report.get("metrics", {}),
            "status": status,
            "dt_last": self.dt if np.isfinite(self.dt) else None,
            "parameters": _jsonable(self.params),
            "dx": float(s.dx), "h": float(s.h),
            "decomposition": {"axis": self.decomp.axis, "cuts": np.asarray(self.decomp.cuts).tolist(),
                              "owned": counts, "ghosts": ghosts,
                              "migrated": self.decomp.stats["migrated"],
                              "rebalances": self.decomp.stats["rebalances"],
                              "halo_refreshes": self.decomp.stats["refreshed_fields"]},
            "timers": timers,
            "comm_share": comm_share,
            "steal_percent": steal,
            "restarted_from": self.restarted_from,
            "terms": term_reports,
            "numba_jit": os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0"),
            "command": self.argv,
        }
        for k in ("reference", "errors"):
            if k in report:
                out[k] = report[k]
        path = os.path.join(self.out_dir, "summary.json")
        with open(path + ".tmp", "w") as f:
            json.dump(_jsonable(out), f, indent=2)
        os.replace(path + ".tmp", path)
        self.log.info(f"summary: {path}")
        for label, group in (("metric", out["metrics"]), ("error ", out.get("errors", {}))):
            for k, v in group.items():
                self.log.info(f"  {label} {k} = {v:.6g}" if isinstance(v, (float, int)) else
                              f"  {label} {k} = {v}")
        return out


def _hms(sec):
    sec = int(round(sec))
    return f"{sec // 3600}:{sec % 3600 // 60:02d}:{sec % 60:02d}"


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return float(v) if np.isfinite(v) else None
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, (str, int, bool)) or v is None:
        return v
    return repr(v)
