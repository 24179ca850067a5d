"""The packed CSR rows reach PETSc in its own index type, and on one rank without a copy.

``RowScratch.for_rows(indptr, index_dtype)`` gives scratch columns of the solver's index type
and ``compact`` keeps it, so ``LinearSolver.solve`` builds the matrix on the arrays themselves
(``MatCreateSeqAIJWithArrays``).  Building it from int64 rows instead (a conversion, then
PETSc's copy) cost 51 of the 448 ms of a pinning step at 8,498 particles (docs/performance.md).
"""
import numpy as np
import pytest

from parsph.solvers.csr import RowScratch, compact, merge_row

petsc4py = pytest.importorskip("petsc4py")


def laplacian_rows(n, scratch, index_dtype):
    """The 1-D Dirichlet Laplacian's rows (2 on the diagonal, -1 beside it), written the way the
    assembly kernels write them: the diagonal first, then the neighbours, then merge_row."""
    indptr = np.zeros(n + 1, np.int64)           # a "neighbour list" of the chain
    indptr[1:] = np.cumsum([1 if i in (0, n - 1) else 2 for i in range(n)])
    cols, vals = scratch.for_rows(indptr, index_dtype)
    length = np.zeros(n, np.int64)
    for i in range(n):
        k = start = indptr[i] + i
        cols[k], vals[k] = i, 2.0
        k += 1
        for j in (i + 1, i - 1):                 # descending: merge_row must sort them
            if 0 <= j < n:
                cols[k], vals[k] = j, -1.0
                k += 1
        length[i] = merge_row(cols, vals, start, k)
    return compact(indptr[:n] + np.arange(n), length, cols, vals)


def test_compact_keeps_the_index_type():
    """int32 and int64 scratch give the same rows, each in its own type."""
    p64, c64, v64 = laplacian_rows(7, RowScratch(), np.int64)
    p32, c32, v32 = laplacian_rows(7, RowScratch(), np.int32)
    assert p64.dtype == c64.dtype == np.int64 and p32.dtype == c32.dtype == np.int32
    assert np.array_equal(p64, p32) and np.array_equal(c64, c32) and np.array_equal(v64, v32)
    assert c32[:2].tolist() == [0, 1] and c32[2:5].tolist() == [0, 1, 2]   # ascending


def test_solver_takes_its_index_type_without_a_copy_and_converts_others():
    """One rank: rows in the solver's index type are the matrix's own storage (the arrays its
    __csr__ attribute keeps share our memory); int64 rows still work (converted) and give the same
    solution, which is the Laplacian's to the solver's tolerance."""
    from parsph.solvers.krylov import LinearSolver
    from parsph.solvers.options import petsc
    PETSc = petsc()
    n = 40
    solver = LinearSolver(PETSc.COMM_SELF, "rowtest_",
                          {"ksp_type": "cg", "pc_type": "jacobi", "ksp_rtol": 1e-12})
    rhs = np.linspace(1.0, 2.0, n)
    A = 2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    want = np.linalg.solve(A, rhs)
    scratch = RowScratch()
    ptr, cols, vals = laplacian_rows(n, scratch, solver.index_dtype)
    x_own, _ = solver.solve(n, n, ptr, cols, vals, rhs, np.zeros(n))
    held = solver.A.getAttr("__csr__")
    assert all(np.shares_memory(a, b) for a, b in zip(held, (ptr, cols, vals)))   # no copy
    ptr64, cols64, vals64 = laplacian_rows(n, RowScratch(), np.int64)
    x_conv, _ = solver.solve(n, n, ptr64, cols64, vals64, rhs, np.zeros(n))
    # rtol 1e-12 on a condition number of about 700: 1e-9 relative is the solver's, not ours
    assert np.allclose(x_own, want, rtol=1e-9, atol=0)
    assert np.array_equal(x_own, x_conv)
    solver.destroy()
