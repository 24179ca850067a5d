"""One mechanism for output and restart: HDF5 snapshots of the owned particles.

A snapshot is one HDF5 file with one dataset per field, global size, rows in rank order, and
attributes (``attrs``; anything JSON-serialisable).  Every rank writes its own rows into the
same file in turn (rank 0 creates the file; a token passes from rank to rank), which works
with the serial h5py that Debian ships.  The file is written under a temporary name and renamed
into place only after every rank has written, so a run killed mid-write leaves the previous
file intact.

Reading: with the rank count and cut positions of the writer (``rank_counts`` attribute) a rank
reads exactly the rows it wrote, so a restart on the same rank count continues bit for bit;
with another rank count each rank reads an even block of rows and the decomposition migrates
them to their owners.  Particle ids are global, so the result does not depend on the layout.
"""
import json
import os

import h5py
import numpy as np


def _sync_dir(path):
    try:
        fd = os.open(os.path.dirname(os.path.abspath(path)) or ".", os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:
        pass


def write_snapshot(comm, path, fields, attrs, atomic=True, compression=None):
    """Write the owned ``fields`` (dict name -> local array) of every rank into ``path``."""
    rank, size = comm.Get_rank(), comm.Get_size()
    n_local = len(next(iter(fields.values()))) if fields else 0
    counts = np.array(comm.allgather(n_local), np.int64)
    offset = int(counts[:rank].sum())
    total = int(counts.sum())
    tmp = path + ".tmp" if atomic else path
    meta = {k: np.asarray(v).dtype.str for k, v in fields.items()}
    shapes = {k: np.asarray(v).shape[1:] for k, v in fields.items()}
    error = None
    if rank == 0:
        try:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with h5py.File(tmp, "w") as f:
                for k in fields:
                    f.create_dataset(k, shape=(total,) + shapes[k], dtype=np.dtype(meta[k]),
                                     compression=compression)
                for k, v in attrs.items():
                    f.attrs[k] = json.dumps(v)
                f.attrs["rank_counts"] = json.dumps(counts.tolist())
                f.attrs["parsph_snapshot"] = 1
        except Exception as exc:  # noqa: BLE001 - reported collectively below
            error = f"{type(exc).__name__}: {exc}"
    # token ring: rank r writes after rank r-1 has closed the file
    if rank > 0:
        error = comm.recv(source=rank - 1, tag=77)
    if error is None and n_local:
        try:
            with h5py.File(tmp, "r+") as f:
                for k, v in fields.items():
                    f[k][offset:offset + n_local] = v
        except Exception as exc:  # noqa: BLE001
            error = f"rank {rank}: {type(exc).__name__}: {exc}"
    if rank < size - 1:
        comm.send(error, dest=rank + 1, tag=77)
    error = comm.bcast(error, root=size - 1)
    if error is not None:
        if rank == 0 and atomic and os.path.exists(tmp):
            os.remove(tmp)
        raise OSError(f"writing {path} failed: {error}")
    if rank == 0 and atomic:
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        _sync_dir(path)
    comm.Barrier()


def read_attrs(path):
    """The attributes of a snapshot (decoded), or raise OSError/KeyError if it is not one."""
    with h5py.File(path, "r") as f:
        if "parsph_snapshot" not in f.attrs:
            raise KeyError("not a parsph snapshot (attribute 'parsph_snapshot' missing)")
        out = {k: json.loads(v) for k, v in f.attrs.items() if k != "parsph_snapshot"}
        out["fields"] = {k: (f[k].dtype.str, f[k].shape) for k in f.keys()}
    return out


def read_rows(path, comm, names, same_layout):
    """Read ``names`` for this rank: its own rows if ``same_layout``, else an even block."""
    rank, size = comm.Get_rank(), comm.Get_size()
    with h5py.File(path, "r") as f:
        counts = json.loads(f.attrs["rank_counts"])
        total = int(sum(counts))
        if same_layout:
            lo = int(sum(counts[:rank]))
            hi = lo + int(counts[rank])
        else:
            lo = rank * total // size
            hi = (rank + 1) * total // size
        return {k: f[k][lo:hi] for k in names}
