"""Shared helpers for the test suites."""
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HEAT_CUBE = ROOT / "cases" / "validation" / "heat_cube.py"
PERIODIC_HEAT = ROOT / "tests" / "cases" / "periodic_heat.py"


def by_gid(path, *fields):
    """Fields of a snapshot or checkpoint, rows sorted by global id."""
    with h5py.File(path, "r") as f:
        order = np.argsort(f["gid"][:])
        return [f[name][:][order] for name in fields]


def rel_diff(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))
