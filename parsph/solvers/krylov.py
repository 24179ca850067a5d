"""A distributed sparse linear solve with PETSc: assembled from local CSR rows, checked.

The matrix is built each solve from the owned rows in CSR form with *global* column indices
(rows of rank r are numbered ``offset_r .. offset_r + n_own - 1``, an exclusive scan of the owned
counts; ghost columns carry their owner's number), which also preallocates it exactly: no fixed
neighbour slots.  The Krylov solver has an options prefix (``ppe_``, ``heat_``); the case's
defaults are applied only where the command line gave none, then ``setFromOptions``.

Preconditioner reuse: building an algebraic multigrid hierarchy costs more than the solve it
serves (docs/performance.md), while the PPE matrix changes little from one step to the next.
``-<prefix>pc_refresh N`` keeps the preconditioner of a fresh build for up to N solves
(PETSc's ``PCSetReusePreconditioner``; N = 1, the default, rebuilds it every solve), and
rebuilds it earlier once a solve needs more than ``-<prefix>pc_refresh_growth`` (2) times the
iterations of the last fresh one: a solve with a reused preconditioner stops there, and is
repeated from its start with a fresh build (also when it fails otherwise) before any failure is
reported; after such a failure reuse is tried again only after 1, 2, 4, ... 64 fresh builds.

Convergence is read from PETSc's converged reason, which every rank gets alike, so all ranks
take the same branch.  A solve that diverges or hits its iteration limit raises
:class:`SolveFailed` with the reason; the caller decides (the flow term retries the step with a
smaller time step, then stops).
"""
import time

import numpy as np

from .options import apply_defaults, petsc


class SolveFailed(Exception):
    def __init__(self, prefix, info):
        self.info = info
        super().__init__(f"{prefix}solve did not converge: {info['reason_name']} after "
                         f"{info['iterations']} iterations (residual {info['residual']:.3e})")


_REASONS = None


def _reason_name(PETSc, code):
    global _REASONS
    if _REASONS is None:
        _REASONS = {getattr(PETSc.KSP.ConvergedReason, k): k for k in dir(PETSc.KSP.ConvergedReason)
                    if k.isupper() or k.startswith(("CONVERGED", "DIVERGED", "ITERATING"))}
    return _REASONS.get(code, str(code))


class LinearSolver:
    """KSP with an options prefix over a matrix rebuilt from CSR rows at every solve."""

    def __init__(self, comm, prefix, defaults):
        PETSc = petsc()
        self.PETSc = PETSc
        self.comm = comm
        self._mpi = comm.tompi4py() if hasattr(comm, "tompi4py") else comm   # for allreduce
        self.prefix = prefix
        self.applied = apply_defaults(prefix, defaults)
        self.ksp = PETSc.KSP().create(comm=comm)
        self.ksp.setOptionsPrefix(prefix)
        self.ksp.setFromOptions()
        self.ksp.setInitialGuessNonzero(True)
        self.A = None
        #: PETSc's index type (int32 unless PETSc was built with 64-bit indices): rows built
        #: with it (:class:`~parsph.solvers.csr.RowScratch`) reach PETSc without a conversion
        self.index_dtype = np.dtype(PETSc.IntType)
        opts = PETSc.Options(prefix)
        self.refresh = max(1, opts.getInt("pc_refresh", 1))
        self.growth = opts.getReal("pc_refresh_growth", 2.0)
        self.age = 0            # solves since the preconditioner was built
        self.fresh_its = None   # iterations of the solve right after the last build
        self.last_its = 0
        self.builds = 0
        self.reused = 0         # solves that converged with a reused preconditioner
        self.skip = 0           # fresh builds to do before trying reuse again
        self.backoff = 1

    def describe(self):
        pc = self.ksp.getPC()
        reuse = f", preconditioner rebuilt every {self.refresh} solves at most" if self.refresh > 1 else ""
        return (f"{self.prefix}: ksp {self.ksp.getType()}, pc {pc.getType()}, "
                f"rtol {self.ksp.getTolerances()[0]:g}{reuse}")

    def solve(self, n_own, n_global, indptr, cols, vals, rhs, x0, nullspace=None):
        """Solve with the owned rows (``indptr``, global ``cols``, ``vals``); warm start ``x0``.

        On one rank the matrix is built on the arrays themselves (PETSc's
        ``MatCreateSeqAIJWithArrays``; the matrix keeps them, so the caller must not write
        into them afterwards: :func:`~parsph.solvers.csr.compact` returns new ones each call);
        on more it copies them.  Index arrays of another type than :attr:`index_dtype` are
        converted first.  The rows' columns must be ascending without duplicates
        (:func:`~parsph.solvers.csr.merge_row`).

        ``nullspace``: a boolean mask of the owned rows on which the constant vector is in the
        matrix's null space (a pure Neumann block); the right-hand side must be consistent."""
        PETSc = self.PETSc
        t0 = time.perf_counter()
        csr = (np.asarray(indptr, self.index_dtype), np.asarray(cols, self.index_dtype),
               np.ascontiguousarray(vals, dtype=PETSc.ScalarType))
        A = PETSc.Mat().createAIJWithArrays(size=((n_own, n_global), (n_own, n_global)),
                                            csr=csr, comm=self.comm)
        A.assemble()
        b = PETSc.Vec().createWithArray(np.ascontiguousarray(rhs, dtype=PETSc.ScalarType),
                                        size=(n_own, n_global), comm=self.comm)
        x = PETSc.Vec().createWithArray(np.array(x0, dtype=PETSc.ScalarType),
                                        size=(n_own, n_global), comm=self.comm)
        ns = None
        if nullspace is not None:
            v = PETSc.Vec().createWithArray(np.asarray(nullspace, dtype=PETSc.ScalarType),
                                            size=(n_own, n_global), comm=self.comm)
            v.normalize()
            ns = PETSc.NullSpace().create(vectors=[v], comm=self.comm)
            A.setNullSpace(ns)
            v.destroy()
        fresh = (self.A is None or self.age >= self.refresh or self.skip > 0
                 or (self.fresh_its is not None and self.last_its > self.growth * max(self.fresh_its, 1)))
        self.skip = max(0, self.skip - 1)
        # particles migrated or were removed: the local sizes changed on some rank; the reset
        # and the fresh build are collective, so every rank must take them together
        if self.A is not None and self._mpi.allreduce(
                int(self.A.getLocalSize() != A.getLocalSize())) > 0:
            self.ksp.reset()
            fresh = True
        t1 = time.perf_counter()
        x_start = x.copy() if not fresh else None
        reason, its = self._solve(A, b, x, fresh)
        if reason <= 0 and not fresh:   # the old preconditioner no longer serves: rebuild once
            x_start.copy(x)
            fresh = True
            self.ksp.reset()            # the operator is unchanged, so PETSc must be told
            wasted = its
            reason, its = self._solve(A, b, x, fresh)
            # the matrix changes faster than a hierarchy lasts: try reuse again only after
            # 1, 2, 4, ... 64 fresh builds
            self.backoff = min(2 * self.backoff, 64)
            self.skip = self.backoff
        else:
            wasted = 0
            if not fresh:
                self.backoff = 1
                self.reused += 1
        if x_start is not None:
            x_start.destroy()
        t2 = time.perf_counter()
        if fresh:
            self.age, self.fresh_its = 0, its
            self.builds += 1
        self.age += 1
        self.last_its = its
        info = {"iterations": its + wasted, "iterations_reused_failed": wasted,
                "residual": float(self.ksp.getResidualNorm()), "reason": int(reason),
                "reason_name": _reason_name(PETSc, reason),
                "assemble_s": t1 - t0, "solve_s": t2 - t1, "pc_rebuilt": bool(fresh)}
        out = x.getArray().copy()
        for obj in (b, x) + ((ns,) if ns is not None else ()):
            obj.destroy()
        if self.A is not None:
            self.A.destroy()
        self.A = A
        if reason <= 0:
            raise SolveFailed(self.prefix, info)
        return out, info

    def _solve(self, A, b, x, fresh):
        """One KSP solve; with a reused preconditioner the iterations are capped at growth x
        those of the last fresh build, so a stale hierarchy costs little before the rebuild."""
        ksp = self.ksp
        ksp.getPC().setReusePreconditioner(not fresh)
        ksp.setOperators(A)
        rtol, atol, dtol, max_it = ksp.getTolerances()
        if not fresh:
            ksp.setTolerances(max_it=min(max_it, int(self.growth * max(self.fresh_its, 1)) + 1))
        try:
            ksp.solve(b, x)
        finally:
            ksp.setTolerances(max_it=max_it)
        return ksp.getConvergedReason(), int(ksp.getIterationNumber())

    def destroy(self):
        if self.A is not None:
            self.A.destroy()
            self.A = None
        self.ksp.destroy()
