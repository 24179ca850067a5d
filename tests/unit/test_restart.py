"""Output and restart are one mechanism: checkpoints continue a run exactly.

On the same rank count a restart reads back each rank's own rows in their order and the same
slab cuts, so 100 steps straight and 50 + restart + 50 give identical arrays (bit for bit).
"""
import json
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from parsph.io import write_snapshot
from tests.helpers import HEAT_CUBE, ROOT, by_gid

SETS = {"dx": 0.0625}


def _fields(path):
    with h5py.File(path, "r") as f:
        return {k: f[k][:] for k in f.keys()}


def test_restart_continues_bit_for_bit(tmp_path):
    straight = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=SETS,
                        end_time=10.0, max_steps=100)
    first = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=SETS,
                     end_time=10.0, max_steps=50)
    ck = tmp_path / "b" / "checkpoints" / "step_00000050.h5"
    assert ck.exists()
    resumed = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=SETS,
                       end_time=10.0, max_steps=100, restart=str(ck))
    assert straight["steps"] == resumed["steps"] == 100
    assert resumed["steps_this_run"] == 50
    # wall_time_s counts the restarts in, as steps does: the checkpoint carries the first
    # part's loop time (written before its summary's clock stopped, so at most that)
    before = resumed["wall_time_before_s"]
    assert 0 < before <= first["wall_time_s"]
    assert resumed["wall_time_s"] == before + resumed["wall_time_this_run_s"]
    assert resumed["sim_time"] == straight["sim_time"]
    a = _fields(tmp_path / "a" / "checkpoints" / "latest.h5")
    b = _fields(tmp_path / "b" / "checkpoints" / "latest.h5")
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    # the ParaView series of the resumed run still lists the outputs written before the restart
    # (plus the output written when the first part stopped at step 50)
    import re

    def times(run):
        text = (tmp_path / run / "particles.xdmf").read_text()
        return [float(t) for t in re.findall(r'<Time Value="([^"]+)"', text)]

    assert set(times("a")) <= set(times("b"))
    assert len(times("b")) == len(times("a")) + 1


def test_restart_from_results_folder_uses_latest(tmp_path):
    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "r"), sets=SETS, end_time=10.0,
             max_steps=20)
    latest = tmp_path / "r" / "checkpoints" / "latest.h5"
    assert os.path.islink(latest) and os.readlink(latest) == "step_00000020.h5"
    s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "r"), sets=SETS, end_time=10.0,
                 max_steps=30, restart=str(tmp_path / "r"))
    # the summary names the file the symlink pointed to, not the symlink
    assert s["steps"] == 30 and s["restarted_from"].endswith("step_00000020.h5")


def test_checkpoint_write_failure_keeps_previous(tmp_path, monkeypatch):
    """A write that dies half-way leaves the previous file intact and no partial file."""
    path = str(tmp_path / "ck.h5")
    good = {"gid": np.arange(10), "T": np.linspace(0, 1, 10)}
    write_snapshot(MPI.COMM_SELF, path, good, {"kind": "checkpoint"})

    calls = {"n": 0}
    real_setitem = h5py.Dataset.__setitem__

    def dying_setitem(self, key, value):  # the second dataset write "dies"
        calls["n"] += 1
        if calls["n"] == 2:
            raise RuntimeError("killed mid-write")
        return real_setitem(self, key, value)

    monkeypatch.setattr(h5py.Dataset, "__setitem__", dying_setitem)
    with pytest.raises(OSError, match="killed mid-write"):
        write_snapshot(MPI.COMM_SELF, path, {"gid": np.arange(10), "T": -good["T"]},
                       {"kind": "checkpoint"})
    monkeypatch.undo()
    assert not os.path.exists(path + ".tmp")
    with h5py.File(path, "r") as f:
        assert np.array_equal(f["T"][:], good["T"])


def test_sigterm_writes_checkpoint_and_restart_completes(tmp_path):
    """Slurm sends SIGTERM before it kills a job: the run checkpoints, exits 143, resumes."""
    out = tmp_path / "sig"
    env = dict(os.environ, OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    cmd = [sys.executable, "-m", "parsph", str(HEAT_CUBE), "--out", str(out), "--set",
           "dx=0.03125", "--end-time", "5", "--max-steps", "4000", "--set", "progress_every=0.2"]
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    deadline = time.time() + 120
    log = out / "run.log"
    while time.time() < deadline:  # wait until the loop is running (a progress line exists)
        if log.exists() and "steps/s" in log.read_text():
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    text, _ = proc.communicate(timeout=120)
    assert proc.returncode == 143, text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    stopped = summary["steps"]
    assert 0 < stopped < 4000
    with h5py.File(out / "checkpoints" / "latest.h5", "r") as f:
        assert json.loads(f.attrs["reason"]) == "SIGTERM"
        assert json.loads(f.attrs["step"]) == stopped
    # resume for a few steps: the run continues from the interrupted step
    s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out), sets={"dx": 0.03125}, end_time=5.0,
                 max_steps=stopped + 3, restart=str(out))
    assert s["steps"] == stopped + 3 and s["status"] == "completed"


def test_restart_matches_snapshot_rows(tmp_path):
    """A checkpoint holds every particle once, with the fields the physics declares."""
    s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "c"), sets=SETS, max_steps=2)
    gid, T = by_gid(tmp_path / "c" / "checkpoints" / "latest.h5", "gid", "T")
    assert np.array_equal(gid, np.arange(s["particles"]))
    assert np.all(np.isfinite(T))


def test_restart_with_other_resolution_is_refused(tmp_path):
    """Checkpointed particles carry their spacing: restarting them with another dx is bad input."""
    from parsph import InputError

    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "d"), sets=SETS, max_steps=2)
    with pytest.raises(InputError, match="dx"):
        run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(tmp_path / "e"), sets={"dx": 0.125},
                 max_steps=4, restart=str(tmp_path / "d"))
    assert not (tmp_path / "e").exists()


def test_checkpoint_cadence_by_steps_and_wall_time(tmp_path):
    out = tmp_path / "cad"
    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out), end_time=10.0, max_steps=12,
             sets={"dx": 0.0625, "checkpoint_every": 5, "checkpoint_keep": 10})
    names = sorted(p.name for p in (out / "checkpoints").glob("step_*.h5"))
    assert names == ["step_00000005.h5", "step_00000010.h5", "step_00000012.h5"]
    out2 = tmp_path / "wall"
    run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(out2), end_time=10.0, max_steps=6,
             sets={"dx": 0.0625, "checkpoint_wall": 1e-9, "checkpoint_keep": 2})
    log = (out2 / "run.log").read_text()
    assert log.count("checkpoint (wall time)") >= 5   # due before every step after the first
    assert len(list((out2 / "checkpoints").glob("step_*.h5"))) == 2  # older ones pruned


def test_thermal_restart_keeps_the_controller_and_the_energy_count(tmp_path):
    """The heated titanium block (phase changes, the controller of Eq. 7.11): the run straight
    (1,602 steps) and 1,300 + restart + the rest give the same fields bit for bit, because the
    checkpoint carries the controller's history and last change and the energy put in so far."""
    block = ROOT / "cases" / "validation" / "heated_block.py"
    sets = {"n": 6, "end_time": 0.08}
    straight = run_case(block, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=sets)
    first = run_case(block, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=sets, max_steps=1300)
    assert first["terms"]["heat"]["melted"] > 0        # the restart falls inside the melting
    resumed = run_case(block, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=sets,
                       restart=str(tmp_path / "b"))
    a = _fields(tmp_path / "a" / "checkpoints" / "latest.h5")
    b = _fields(tmp_path / "b" / "checkpoints" / "latest.h5")
    for k in ("T", "cp", "k", "species"):
        assert np.array_equal(a[k], b[k]), k
    assert resumed["sim_time"] == straight["sim_time"]
    assert resumed["steps"] == straight["steps"]
    assert resumed["terms"]["heat"]["energy_in_J"] == straight["terms"]["heat"]["energy_in_J"]


def test_restart_into_another_folder_keeps_the_monitor_series(tmp_path):
    """A run restarted from a checkpoint into another ``--out`` continues the scene's monitor
    series: the new folder's monitor_steps.csv holds the rows before the checkpoint (read from
    the folder it was written in) and the rows after it, identical to an uninterrupted run's
    (the restart is bit for bit), and the report, which averages the last fifth of the monitor
    samples, gives the same metrics."""
    import csv

    case = os.path.join(ROOT, "cases", "validation", "laplace_drop.py")
    sets = {"resolution": 5.0, "end_time": 0.01, "samples": 10}
    straight = run_case(case, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=sets)
    run_case(case, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=sets, max_steps=20)
    resumed = run_case(case, MPI.COMM_SELF, out=str(tmp_path / "c"), sets=sets,
                       restart=str(tmp_path / "b"))
    assert resumed["restarted_from"].endswith("step_00000020.h5")

    def rows(run):
        with open(tmp_path / run / "monitor_steps.csv", newline="") as f:
            return list(csv.reader(f))

    a, c = rows("a"), rows("c")
    assert len(a) > 5 and int(a[1][0]) == 0 and int(a[-1][0]) > 20
    assert c == a
    assert resumed["metrics"] == straight["metrics"]
