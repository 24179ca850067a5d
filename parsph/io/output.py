"""ParaView output: one XDMF time series over per-output HDF5 snapshots.

Each output writes ``particles_NNNNNN.h5`` through :func:`parsph.io.snapshot.write_snapshot`
(the same writer as checkpoints) and rewrites ``particles.xdmf``, a temporal collection of
poly-vertex grids, one per output.  Open ``particles.xdmf`` in ParaView (Xdmf3 reader) to get
the time series; every field is a point attribute.
"""
import os
from xml.sax.saxutils import escape

import numpy as np

from .snapshot import write_snapshot


def _attr_xml(name, fname, n, dtype, comps):
    kind = "Float" if dtype.kind == "f" else "Int"
    prec = dtype.itemsize
    atype = {1: "Scalar", 3: "Vector", 9: "Tensor"}.get(comps, "Matrix")
    dims = f"{n} {comps}" if comps > 1 else f"{n}"
    return (f'        <Attribute Name="{escape(name)}" AttributeType="{atype}" Center="Node">\n'
            f'          <DataItem Dimensions="{dims}" NumberType="{kind}" Precision="{prec}" '
            f'Format="HDF">{escape(fname)}:/{escape(name)}</DataItem>\n'
            f'        </Attribute>\n')


class XdmfSeries:
    def __init__(self, comm, out_dir, fields, prefix="particles"):
        self.comm = comm
        self.out_dir = out_dir
        self.fields = list(fields)
        self.prefix = prefix
        self.entries = []  # (time, file name, n, {field: (dtype, comps)})

    def write(self, particles, t, step, index):
        fname = f"{self.prefix}_{index:06d}.h5"
        n_own = particles.n_own
        offset = self.comm.exscan(n_own) or 0
        # explicit poly-vertex connectivity: ParaView does without, meshio and VisIt need it
        data = {"x": particles.owned("x"),
                "topology": np.arange(offset, offset + n_own, dtype=np.int64)[:, None]}
        for f in self.fields:
            if f in particles.fields and f != "x":
                data[f] = particles.owned(f)
        write_snapshot(self.comm, os.path.join(self.out_dir, fname), data,
                       {"time": float(t), "step": int(step)}, atomic=True)
        n = int(self.comm.allreduce(particles.n_own))
        spec = {k: (np.asarray(v).dtype, 1 if np.ndim(v) == 1 else np.shape(v)[1])
                for k, v in data.items() if k not in ("x", "topology")}
        self.entries = [e for e in self.entries if e[0] < t] + [(float(t), fname, n, spec)]
        if self.comm.Get_rank() == 0:
            self._write_xdmf()

    def _write_xdmf(self):
        parts = ['<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n  <Domain>\n'
                 f'    <Grid Name="{self.prefix}" GridType="Collection" CollectionType="Temporal">\n']
        for t, fname, n, spec in self.entries:
            parts.append(f'      <Grid Name="step" GridType="Uniform">\n'
                         f'        <Time Value="{t:.17g}"/>\n'
                         f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" '
                         f'NodesPerElement="1">\n'
                         f'          <DataItem Dimensions="{n} 1" NumberType="Int" Precision="8" '
                         f'Format="HDF">{escape(fname)}:/topology</DataItem>\n'
                         f'        </Topology>\n'
                         f'        <Geometry GeometryType="XYZ">\n'
                         f'          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" '
                         f'Format="HDF">{escape(fname)}:/x</DataItem>\n'
                         f'        </Geometry>\n')
            for name, (dt, comps) in spec.items():
                parts.append(_attr_xml(name, fname, n, dt, comps))
            parts.append('      </Grid>\n')
        parts.append('    </Grid>\n  </Domain>\n</Xdmf>\n')
        path = os.path.join(self.out_dir, f"{self.prefix}.xdmf")
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write("".join(parts))
        os.replace(tmp, path)
