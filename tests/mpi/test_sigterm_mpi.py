"""SIGTERM reaching one rank stops every rank at the same step, with one checkpoint."""
import os
import signal
import threading
import time

import h5py
import json
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import HEAT_CUBE


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(240, method="thread")
def test_sigterm_on_one_rank_stops_all(shared_tmp):
    comm = MPI.COMM_WORLD
    out = shared_tmp / "sig"
    if comm.rank == 1:  # only this rank is signalled, once the time loop runs
        def signal_when_running():
            log = out / "run.log"
            for _ in range(1200):   # up to 120 s: wait for rank 0's first progress line
                if log.exists() and "steps/s" in log.read_text():
                    break
                time.sleep(0.1)
            os.kill(os.getpid(), signal.SIGTERM)

        threading.Thread(target=signal_when_running, daemon=True).start()
    s = run_case(HEAT_CUBE, comm, out=str(out), sets={"dx": 1.0 / 32, "progress_every": 0.2},
                 end_time=50.0, max_steps=200000)
    if comm.rank == 0:
        assert s["status"] == "interrupted" and s["exit_status"] == 143
        assert 0 < s["steps"] < 200000
        with h5py.File(out / "checkpoints" / "latest.h5") as f:
            assert json.loads(f.attrs["reason"]) == "SIGTERM"
            assert json.loads(f.attrs["step"]) == s["steps"]
            assert len(f["gid"]) == s["particles"]   # both ranks wrote their rows
