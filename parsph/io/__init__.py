"""Output (ParaView XDMF + HDF5), checkpoints (the same snapshots, written atomically), logging."""
from .snapshot import read_attrs, read_rows, write_snapshot  # noqa: F401
from .output import XdmfSeries  # noqa: F401
