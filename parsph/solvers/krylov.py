"""A distributed sparse linear solve with PETSc: assembled from local CSR rows, checked.

The matrix is built each solve from the owned rows in CSR form with *global* column indices
(rows of rank r are numbered ``offset_r .. offset_r + n_own - 1``, an exclusive scan of the owned
counts; ghost columns carry their owner's number), which also preallocates it exactly: no fixed
neighbour slots.  The Krylov solver has an options prefix (``ppe_``, ``heat_``); the case's
defaults are applied only where the command line gave none, then ``setFromOptions``.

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
        self.prefix = prefix
        self.applied = apply_defaults(prefix, defaults)
        self.ksp = PETSc.KSP().create(comm=comm)
        self.ksp.setOptionsPrefix(prefix)
        self.ksp.setFromOptions()
        self.ksp.setInitialGuessNonzero(True)
        self.A = None

    def describe(self):
        pc = self.ksp.getPC()
        return f"{self.prefix}: ksp {self.ksp.getType()}, pc {pc.getType()}, rtol {self.ksp.getTolerances()[0]:g}"

    def solve(self, n_own, n_global, indptr, cols, vals, rhs, x0, nullspace=None):
        """Solve with the owned rows (``indptr``, global ``cols``, ``vals``); warm start ``x0``.

        ``nullspace``: a boolean mask of the owned rows on which the constant vector is in the
        matrix's null space (a pure Neumann block); the right-hand side must be consistent."""
        PETSc = self.PETSc
        t0 = time.perf_counter()
        A = PETSc.Mat().createAIJ(size=((n_own, n_global), (n_own, n_global)),
                                  csr=(indptr.astype(PETSc.IntType), cols.astype(PETSc.IntType),
                                       vals), comm=self.comm)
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
        if self.A is not None and self.A.getLocalSize() != A.getLocalSize():
            self.ksp.reset()   # particles migrated: the local sizes changed, PETSc needs a reset
        self.ksp.setOperators(A)
        t1 = time.perf_counter()
        self.ksp.solve(b, x)
        t2 = time.perf_counter()
        reason = self.ksp.getConvergedReason()
        info = {"iterations": int(self.ksp.getIterationNumber()),
                "residual": float(self.ksp.getResidualNorm()), "reason": int(reason),
                "reason_name": _reason_name(PETSc, reason), "assemble_s": t1 - t0,
                "solve_s": t2 - t1}
        out = x.getArray().copy()
        for obj in (b, x) + ((ns,) if ns is not None else ()):
            obj.destroy()
        if self.A is not None:
            self.A.destroy()
        self.A = A
        if reason <= 0:
            raise SolveFailed(self.prefix, info)
        return out, info

    def destroy(self):
        if self.A is not None:
            self.A.destroy()
            self.A = None
        self.ksp.destroy()
