"""Particle data: a structure of arrays stored as ``[owned | ghost]``.

Every field is a numpy array whose first axis runs over the local particles: the
``n_own`` owned particles first, then ``n_ghost`` ghost copies received from neighbouring
subdomains (or periodic images).  Always present: ``x`` (positions, float64 (n, 3)), ``gid``
(stable global id, int64, survives migration and restart), ``species`` (int8), ``block``
(int32, index of the scene block), ``vol`` (particle volume m/rho, float64).  Everything else
is allocated only when a declared physics asks for it.
"""
import numpy as np

BASE_FIELDS = {"x": (np.float64, 3), "gid": (np.int64, 1), "species": (np.int8, 1),
               "block": (np.int32, 1), "vol": (np.float64, 1)}


class Particles:
    def __init__(self):
        self.fields = {}
        self.spec = {}
        self.n_own = 0
        self.n_ghost = 0
        for name, (dt, comps) in BASE_FIELDS.items():
            self.add_field(name, dt, comps)

    # ---- layout
    @property
    def n_total(self):
        return self.n_own + self.n_ghost

    def add_field(self, name, dtype=np.float64, comps=1, fill=0.0):
        if name in self.fields:
            return self.fields[name]
        self.spec[name] = (np.dtype(dtype), comps)
        shape = (self.n_total,) if comps == 1 else (self.n_total, comps)
        self.fields[name] = np.full(shape, fill, dtype=dtype)
        return self.fields[name]

    def __getitem__(self, name):
        return self.fields[name]

    def __contains__(self, name):
        return name in self.fields

    def owned(self, name):
        return self.fields[name][:self.n_own]

    def nbytes(self):
        return sum(a.nbytes for a in self.fields.values())

    def bytes_per_particle(self):
        return sum(np.dtype(dt).itemsize * c for dt, c in self.spec.values())

    # ---- owned set changes (ghosts are dropped; the decomposition rebuilds them)
    def set_owned(self, data):
        """Replace all particles by ``data`` (dict of owned arrays, every field present)."""
        n = len(data["gid"])
        for name in self.fields:
            self.fields[name] = np.ascontiguousarray(data[name], dtype=self.spec[name][0])
            assert len(self.fields[name]) == n, name
        self.n_own, self.n_ghost = n, 0

    def owned_data(self, idx=None):
        if idx is None:
            return {k: v[:self.n_own] for k, v in self.fields.items()}
        return {k: v[idx] for k, v in self.fields.items()}

    def resize_ghosts(self, n_ghost):
        """Make room for ``n_ghost`` ghosts after the owned particles (ghost values undefined)."""
        n = self.n_own + n_ghost
        for name, a in self.fields.items():
            dt, comps = self.spec[name]
            shape = (n,) if comps == 1 else (n, comps)
            new = np.empty(shape, dtype=dt)
            new[:self.n_own] = a[:self.n_own]
            if dt.kind == "f":
                new[self.n_own:] = np.nan
            self.fields[name] = new
        self.n_ghost = n_ghost
