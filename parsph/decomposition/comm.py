"""The communicator and the one helper through which parsph reduces over ranks.

Only the decomposition, the solvers, the I/O and the run loop touch MPI; physics code gets
numbers from a :class:`Reducer`.
"""
import numpy as np
from mpi4py import MPI


def world():
    return MPI.COMM_WORLD


class Reducer:
    """Global reductions over the ranks of ``comm`` (sum, min, max, any, all)."""

    def __init__(self, comm=None):
        self.comm = comm if comm is not None else MPI.COMM_WORLD
        self.rank = self.comm.Get_rank()
        self.size = self.comm.Get_size()

    def _red(self, value, op):
        arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
        out = np.empty_like(arr)
        self.comm.Allreduce(arr, out, op=op)
        return out if np.ndim(value) else float(out[0])

    def sum(self, value):
        return self._red(value, MPI.SUM)

    def min(self, value):
        return self._red(value, MPI.MIN)

    def max(self, value):
        return self._red(value, MPI.MAX)

    def any(self, flag):
        return bool(self._red(1.0 if flag else 0.0, MPI.MAX) > 0)

    def all(self, flag):
        return bool(self._red(1.0 if flag else 0.0, MPI.MIN) > 0)

    def isum(self, value):
        return int(self.comm.allreduce(int(value), op=MPI.SUM))

    def barrier(self):
        self.comm.Barrier()
