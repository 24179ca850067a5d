"""The ParaView output is a valid XDMF time series, read back by an independent reader (meshio)."""
import h5py
import meshio
import numpy as np
from mpi4py import MPI

from parsph.api import run_case
from parsph.physics.base import land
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
    """Outputs are written at their nominal times exactly (the steps before are shortened,
    :func:`parsph.physics.base.land`)."""
    out = tmp_path / "t"
    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out), sets={"dx": 0.125, "output_every": 0.007})
    with meshio.xdmf.TimeSeriesReader(str(out / "particles.xdmf")) as r:
        r.read_points_cells()
        times = [r.read_data(k)[0] for k in range(r.num_steps)]
    assert np.allclose(times, [0, 0.007, 0.014, 0.021, 0.028, 0.03], rtol=0, atol=1e-15)


def test_land_never_leaves_a_sliver_of_a_step():
    """A target within one step is reached in it; one within two steps in two equal halves,
    so no step is shorter than half the stable one (the old rule took the full step and left
    the remainder, down to 1e-6 dt, for the next)."""
    assert land(1.0, 0.0, (5.0,)) == 1.0                  # target beyond two steps
    assert land(1.0, 0.0, (0.3,)) == 0.3                  # within one step: land on it
    assert land(1.0, 0.0, (1.0 + 1e-13,)) == 1.0 + 1e-13  # round-off past one step: land
    assert land(1.0, 0.0, (1.5,)) == 0.75                 # within two: the first half
    assert land(1.0, 0.75, (1.5,)) == 0.75                # and the second lands exactly
    assert land(1.0, 0.0, (1.9, 0.4)) == 0.4              # the nearer target wins
    assert land(1.0, 2.0, (1.5,)) == 1.0                  # targets behind are ignored
    # marching with a stable step of 0.3 to 1.0: 0.3, 0.3, then 0.4 split in two halves
    t, steps = 0.0, []
    while t < 1.0 - 1e-15:
        dt = land(0.3, t, (1.0,))
        steps.append(dt)
        t += dt
    assert np.allclose(steps, [0.3, 0.3, 0.2, 0.2]) and abs(t - 1.0) < 1e-15


def test_run_case_reads_set_texts_as_the_command_line(tmp_path):
    """``set_texts`` (a driver's own ``--set`` list, benchmarks/csf_flat_slab.py) is converted
    as the command line converts it: a float from its text, a scene setting from its text, and
    a value of the wrong type stops the run before the first step."""
    import pytest

    from parsph import InputError

    s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "a"),
                 set_texts=["dx=0.125", "output_every=0.015"])
    t = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "b"),
                 sets={"dx": 0.125, "output_every": 0.015})
    assert s["dx"] == t["dx"] == 0.125 and s["particles"] == t["particles"]
    assert s["steps"] == t["steps"] and s["metrics"] == t["metrics"]
    assert len(list((tmp_path / "a").glob("particles_*.h5"))) == 3   # t = 0, 0.015, 0.03
    # summary.json's command is the command line of the same run
    assert s["command"][2:] == ["--set", "dx=0.125", "--set", "output_every=0.015",
                                "--out", str(tmp_path / "a")]
    assert t["command"][2:6] == ["--set", "dx=0.125", "--set", "output_every=0.015"]
    with pytest.raises(InputError, match="dx"):
        run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "c"), set_texts=["dx=fine"])
