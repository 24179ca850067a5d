"""Slab domain decomposition with ghost layers and periodic images.

The domain is cut into ``P`` slabs along one axis (the longest by default), balanced by
particle count from a global histogram.  Each rank owns the particles of its slab
``[c_q, c_{q+1})`` and receives *ghost* copies of every particle within ``r_ghost`` (the kernel
support r_max) of its slab, periodic images included, stored after its owned particles.

* :meth:`distribute` spreads a replicated or block-read particle set and balances it.
* :meth:`update` runs after particles moved: wraps periodic coordinates, migrates particles
  to their owners, re-balances when the imbalance exceeds the threshold (default 10 %) and
  rebuilds the ghost plan.
* :meth:`migrate` also removes owned particles that are farther than ``escape`` (a distance,
  None = never) outside the domain on an axis that is not periodic: such a particle has left
  the scene (say over a wall) and, falling without limit, would set every later CFL step.  A
  particle more than r_max outside has no neighbour inside the domain.  Every rank learns the
  global count and a few examples (:attr:`escaped`), which the time loop reports.
* :meth:`require` refreshes the ghost values of exactly the fields a term declares it reads
  and that are stale; :meth:`invalidate` marks fields a term wrote.  Physics code never sees
  MPI: it reads ghost values that the decomposition keeps current.

A one-rank run goes through the same code (periodic images are ghosts sent to oneself), so a
serial run is a one-rank parallel run.  The order of owned and ghost particles depends only on
the particle data and the cut positions, so a run repeats bit for bit and a restart on the
same rank count continues exactly.
"""
import itertools

import numpy as np
from mpi4py import MPI

from ..timing import Timers


class SlabDecomposition:
    def __init__(self, comm, lo, hi, periodic=(), axis=None, r_ghost=0.0,
                 rebalance_threshold=0.10, timers=None, escape=None):
        self.comm = comm
        self.rank = comm.Get_rank()
        self.size = comm.Get_size()
        self.lo = np.asarray(lo, float)
        self.hi = np.asarray(hi, float)
        self.length = self.hi - self.lo
        self.periodic = tuple(sorted(set(periodic)))
        self.axis = int(np.argmax(self.length)) if axis is None else int(axis)
        self.r = float(r_ghost)
        self.threshold = float(rebalance_threshold)
        self.timers = timers or Timers()
        self.escape = None if escape is None or not np.isfinite(escape) else float(escape)
        self._bounded = [d for d in range(3) if d not in self.periodic]
        #: particles removed since the last :meth:`take_escaped`: ``(count, examples)`` with the
        #: same global count on every rank and up to ``max_examples`` ``{gid, x, species[, u]}``
        self.escaped = (0, [])
        self.max_examples = 3
        self.cuts = None          # P + 1 slab boundaries along self.axis
        self.version = 0          # increments whenever the ghost plan changes
        self.fresh = set()        # fields whose ghost values are current
        self.stats = {"migrated": 0, "rebalances": 0, "refreshes": 0, "refreshed_fields": {},
                      "halo_bytes": 0}
        self._send_idx = None
        self._send_shift = None
        self._scounts = None
        self._rcounts = None
        for ax in self.periodic:
            if ax == self.axis and self.size > 1 and self.length[ax] <= 0:
                raise ValueError("periodic slab axis needs a finite domain")

    # ------------------------------------------------------------------ cuts
    def _edges(self):
        c = np.array(self.cuts, float)
        if self.axis not in self.periodic:
            c[0], c[-1] = -np.inf, np.inf
        return c

    def owner_of(self, coord):
        """Rank that owns a coordinate along the slab axis."""
        return np.searchsorted(self.cuts[1:-1], coord, side="right")

    def balanced_cuts(self, x_axis, bins=4096):
        """Slab boundaries that split the particles evenly, from a global histogram."""
        P = self.size
        glo = self.comm.allreduce(float(x_axis.min()) if len(x_axis) else np.inf, op=MPI.MIN)
        ghi = self.comm.allreduce(float(x_axis.max()) if len(x_axis) else -np.inf, op=MPI.MAX)
        lo = self.lo[self.axis] if self.axis in self.periodic else glo
        hi = self.hi[self.axis] if self.axis in self.periodic else ghi
        if P == 1 or not np.isfinite(lo) or hi <= lo:
            return np.array([lo, *([hi] * (P - 1)), hi]) if P > 1 else np.array([lo, hi])
        edges = np.linspace(lo, hi, bins + 1)
        hist = np.histogram(np.clip(x_axis, lo, hi), bins=edges)[0].astype(np.int64)
        total = np.empty_like(hist)
        self.comm.Allreduce(hist, total, op=MPI.SUM)
        cum = np.cumsum(total)
        n = cum[-1]
        cuts = [lo]
        for q in range(1, P):
            k = int(np.searchsorted(cum, q * n / P))  # first bin whose cumulative count reaches
            # choose the bin edge (k or k+1) that gives the closer split
            left = cum[k - 1] if k > 0 else 0
            edge = k if abs(left - q * n / P) <= abs(cum[k] - q * n / P) else k + 1
            cuts.append(max(edges[min(edge, bins)], cuts[-1]))
        cuts.append(hi)
        return np.array(cuts)

    def imbalance(self, n_own):
        counts = self.comm.allgather(int(n_own))
        mean = sum(counts) / len(counts)
        return (max(counts) / mean - 1.0) if mean > 0 else 0.0

    # ------------------------------------------------------------------ migration
    def wrap(self, x):
        for ax in self.periodic:
            x[:, ax] = self.lo[ax] + np.mod(x[:, ax] - self.lo[ax], self.length[ax])

    def _exchange_rows(self, particles, dest):
        """Send owned particles with ``dest != rank`` to ``dest``; keep the rest in order."""
        names = list(particles.fields)
        cols = [particles.spec[n][1] for n in names]
        order = np.argsort(dest, kind="stable")
        leave = dest[order] != self.rank
        send = order[leave]
        counts = np.bincount(dest[send], minlength=self.size).astype(np.int64)
        rcounts = np.empty_like(counts)
        self.comm.Alltoall(counts, rcounts)
        width = sum(cols)
        buf = np.empty((len(send), width))
        c = 0
        for n, k in zip(names, cols):
            buf[:, c:c + k] = particles.fields[n][send].reshape(len(send), k)
            c += k
        rbuf = np.empty((int(rcounts.sum()), width))
        sd = np.concatenate([[0], np.cumsum(counts)[:-1]]) * width
        rd = np.concatenate([[0], np.cumsum(rcounts)[:-1]]) * width
        self.comm.Alltoallv([buf, (counts * width, sd), MPI.DOUBLE],
                            [rbuf, (rcounts * width, rd), MPI.DOUBLE])
        keep = np.sort(order[~leave])
        data = {}
        c = 0
        for n, k in zip(names, cols):
            dt = particles.spec[n][0]
            mine = particles.fields[n][keep]
            got = rbuf[:, c:c + k] if k > 1 else rbuf[:, c]
            data[n] = np.concatenate([mine, got.astype(dt)])
            c += k
        particles.set_owned(data)
        self.stats["migrated"] += int(counts.sum())

    def migrate(self, particles):
        with self.timers("migrate"):
            particles.n_ghost = 0
            for n in particles.fields:
                particles.fields[n] = particles.fields[n][:particles.n_own]
            x = particles.fields["x"]
            self.wrap(x)
            if self.escape is not None:
                self._remove_escaped(particles)
                x = particles.fields["x"]
            dest = self.owner_of(x[:, self.axis])
            self._exchange_rows(particles, dest)

    def _remove_escaped(self, particles):
        """Drop owned particles beyond the domain by more than ``escape`` on a bounded axis."""
        x = particles.fields["x"]
        d = self._bounded
        out = np.any((x[:, d] < self.lo[d] - self.escape) | (x[:, d] > self.hi[d] + self.escape),
                     axis=1) if d else np.zeros(len(x), bool)
        n_out = int(out.sum())
        total = self.comm.allreduce(n_out, op=MPI.SUM)
        if total == 0:
            return
        idx = np.nonzero(out)[0][:self.max_examples]
        mine = [{"gid": int(particles.fields["gid"][i]), "x": x[i].tolist(),
                 "species": int(particles.fields["species"][i]),
                 **({"u": particles.fields["u"][i].tolist()} if "u" in particles.fields else {})}
                for i in idx]
        examples = [e for part in self.comm.allgather(mine) for e in part][:self.max_examples]
        count, before = self.escaped
        self.escaped = (count + total, (before + examples)[:self.max_examples])
        if n_out:
            keep = ~out
            particles.set_owned({n: a[keep] for n, a in particles.fields.items()})

    def take_escaped(self):
        """The particles removed since the last call, ``(count, examples)``; resets them."""
        out, self.escaped = self.escaped, (0, [])
        return out

    def distribute(self, particles, cuts=None):
        """Balance (or adopt ``cuts``), migrate and build ghosts: the initial layout."""
        self.wrap(particles.fields["x"])
        self.cuts = np.asarray(cuts, float) if cuts is not None else \
            self.balanced_cuts(particles.owned("x")[:, self.axis])
        self.migrate(particles)
        self.build_ghosts(particles)

    def update(self, particles):
        """After particles moved: migrate, re-balance if needed, rebuild ghosts."""
        self.migrate(particles)
        if self.size > 1 and self.imbalance(particles.n_own) > self.threshold:
            self.cuts = self.balanced_cuts(particles.owned("x")[:, self.axis])
            self.migrate(particles)
            self.stats["rebalances"] += 1
        self.build_ghosts(particles)

    # ------------------------------------------------------------------ ghosts
    def build_ghosts(self, particles):
        with self.timers("ghost_plan"):
            x = particles.owned("x")
            r = self.r
            c = self._edges()
            ax = self.axis
            shifts = [s for s in itertools.product(*[(-1, 0, 1) if d in self.periodic else (0,)
                                                      for d in range(3)])]
            dests, idxs, sids = [], [], []
            for si, s in enumerate(shifts):
                s = np.asarray(s, float)
                y = x + s * self.length
                ok = np.ones(len(x), bool)
                for d in range(3):
                    if s[d] != 0:
                        ok &= (y[:, d] >= self.lo[d] - r) & (y[:, d] <= self.hi[d] + r)
                cand = np.nonzero(ok)[0]
                ya = y[cand, ax]
                qmin = np.searchsorted(c[1:] + r, ya, side="left")
                qmax = np.searchsorted(c[:-1] - r, ya, side="right") - 1
                span = int((qmax - qmin).max()) + 1 if len(cand) else 0
                for k in range(span):
                    q = qmin + k
                    sel = q <= qmax
                    if not s.any():
                        sel &= q != self.rank
                    dests.append(q[sel])
                    idxs.append(cand[sel])
                    sids.append(np.full(int(sel.sum()), si))
            dest = np.concatenate(dests) if dests else np.zeros(0, int)
            idx = np.concatenate(idxs) if idxs else np.zeros(0, int)
            sid = np.concatenate(sids) if sids else np.zeros(0, int)
            order = np.lexsort((idx, sid, dest))
            dest, idx, sid = dest[order], idx[order], sid[order]
            self._send_idx = idx
            self._send_shift = np.asarray(shifts, float)[sid] * self.length if len(sid) else np.zeros((0, 3))
            self._scounts = np.bincount(dest, minlength=self.size).astype(np.int64)
            self._rcounts = np.empty_like(self._scounts)
            self.comm.Alltoall(self._scounts, self._rcounts)
            particles.resize_ghosts(int(self._rcounts.sum()))
            self.version += 1
            self.fresh = set()
        self.refresh(particles, ["x", "vol"])

    def require(self, particles, names):
        """Refresh the ghost values of those ``names`` that are stale."""
        stale = [n for n in names if n not in self.fresh]
        if stale:
            self.refresh(particles, stale)

    def invalidate(self, names):
        self.fresh.difference_update(names)

    def refresh(self, particles, names):
        """Send the current owned values of ``names`` to the ranks that hold them as ghosts."""
        with self.timers("halo"):
            names = [n for n in names if n in particles.fields]
            cols = [particles.spec[n][1] for n in names]
            width = sum(cols)
            idx = self._send_idx
            buf = np.empty((len(idx), width))
            c = 0
            for n, k in zip(names, cols):
                v = particles.fields[n][idx]
                if n == "x":
                    v = v + self._send_shift
                buf[:, c:c + k] = v.reshape(len(idx), k)
                c += k
            rbuf = np.empty((particles.n_ghost, width))
            sc, rc = self._scounts * width, self._rcounts * width
            sd = np.concatenate([[0], np.cumsum(sc)[:-1]])
            rd = np.concatenate([[0], np.cumsum(rc)[:-1]])
            self.comm.Alltoallv([buf, (sc, sd), MPI.DOUBLE], [rbuf, (rc, rd), MPI.DOUBLE])
            n0 = particles.n_own
            c = 0
            for n, k in zip(names, cols):
                dt = particles.spec[n][0]
                dst = particles.fields[n]
                dst[n0:] = (rbuf[:, c:c + k] if k > 1 else rbuf[:, c]).astype(dt)
                c += k
                self.fresh.add(n)
                self.stats["refreshed_fields"][n] = self.stats["refreshed_fields"].get(n, 0) + 1
            self.stats["refreshes"] += 1
            self.stats["halo_bytes"] += int(buf.nbytes)
