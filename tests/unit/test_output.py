"""The ParaView output is a valid XDMF time series, read back by an independent reader (meshio)."""
import h5py
import meshio
import numpy as np
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import HEAT_CUBE


def test_xdmf_series_reads_back_with_meshio(tmp_path):
    out = tmp_path / "o"
    s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out), sets={"dx": 0.125})
    with meshio.xdmf.TimeSeriesReader(str(out / "particles.xdmf")) as r:
        points, cells = r.read_points_cells()
        assert points.shape == (s["particles"], 3)
        assert cells[0].type == "vertex" and len(cells[0].data) == s["particles"]
        times = []
        for k in range(r.num_steps):
            t, point_data, _ = r.read_data(k)
            times.append(t)
            assert point_data["T"].shape[0] == s["particles"]
    # output every end_time / 3, from t = 0 to the end, at exactly those times
    assert np.allclose(times, np.linspace(0, 0.03, 4), rtol=0, atol=1e-12)
    # the last output is the final state: its T equals the checkpoint's
    with h5py.File(out / "particles_000003.h5") as f, h5py.File(out / "checkpoints" / "latest.h5") as c:
        assert np.array_equal(f["T"][:], c["T"][:])


def test_steps_land_on_output_times(tmp_path):
    """Outputs are written at their nominal times exactly (the step before is shortened)."""
    out = tmp_path / "t"
    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out), sets={"dx": 0.125, "output_every": 0.007})
    with meshio.xdmf.TimeSeriesReader(str(out / "particles.xdmf")) as r:
        r.read_points_cells()
        times = [r.read_data(k)[0] for k in range(r.num_steps)]
    assert np.allclose(times, [0, 0.007, 0.014, 0.021, 0.028, 0.03], rtol=0, atol=1e-15)
