"""Particles that leave the domain are removed (SlabDecomposition.migrate, docs/decomposition.md).

The scene (tests/cases/spill.py): 180 liquid particles pushed off the end of a plate fall under
gravity out of the declared domain.  A particle more than escape_distance (default r_max =
0.12 m) beyond the domain has no neighbour inside it; kept, it falls without limit and its speed
sets the CFL step of the whole run."""
import math

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from parsph.errors import InputError
from parsph.io.snapshot import read_attrs
from tests.helpers import ROOT, by_gid

CASE = ROOT / "tests" / "cases" / "spill.py"
N_LIQUID, N_PLATE = 180, 300
R_MAX, T_PLATE = 0.12, 0.15     # 2 h at h = 1.2 dx, dx = 0.05; the plate is 3 layers thick


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("spill")
    kept = run_case(CASE, MPI.COMM_SELF, out=str(tmp / "kept"), sets={"escape_distance": math.inf})
    removed = run_case(CASE, MPI.COMM_SELF, out=str(tmp / "removed"),
                       sets={"checkpoint_every": 30, "checkpoint_keep": 10})
    return tmp, kept, removed


def test_escaped_particles_are_removed_and_counted(runs):
    tmp, _, s = runs
    m = s["metrics"]
    n = s["particles_escaped"]
    assert n > 0                                            # liquid left over the plate's end
    assert m["liquid_particles"] + n == N_LIQUID            # every liquid particle accounted for
    assert s["particles"] == N_LIQUID + N_PLATE - n         # the count at the run's end
    assert s["particles_by_species"]["wall"] == N_PLATE     # the plate stays whole
    # particles are removed at the next step's migration: at the end, the remaining liquid is
    # at most one step's fall (|u| dt < 0.05 m here) past the removal distance
    assert m["min_z"] > -T_PLATE - R_MAX - 0.05
    assert m["max_x"] < 1.0 + R_MAX + 0.05
    assert s["terms"]["flow"]["retries"] == 0
    log = (tmp / "removed" / "run.log").read_text()
    assert "left the domain" in log and "were removed" in log
    assert log.count("left the domain") <= 5                # then only counted


def test_kept_particles_fall_and_shrink_the_step(runs):
    """The check above can fail: with escape_distance = inf the same particles fall far below
    the domain, and their fall speed shortens the CFL step (measured 102 steps against 61)."""
    _, kept, removed = runs
    assert kept["particles_escaped"] == 0
    assert kept["metrics"]["liquid_particles"] == N_LIQUID
    assert kept["metrics"]["min_z"] < -0.5                  # free fall for about 0.3 s
    assert kept["steps"] > 1.4 * removed["steps"]


def test_restart_keeps_the_escaped_count(runs, tmp_path):
    """A checkpoint carries the count; a restart from mid-run ends with the continuous run's
    particles and count (the same rank count continues bit for bit)."""
    tmp, _, s = runs
    ck = tmp / "removed" / "checkpoints" / "step_00000030.h5"
    mid = read_attrs(str(ck))["particles_escaped"]
    r = run_case(CASE, MPI.COMM_SELF, out=str(tmp_path / "r"), restart=str(ck))
    assert 0 < mid < s["particles_escaped"]     # removals before and after the checkpoint
    assert r["particles_escaped"] == s["particles_escaped"]
    assert r["steps"] == s["steps"]
    x1, = by_gid(tmp / "removed" / "checkpoints" / "latest.h5", "x")
    x2, = by_gid(tmp_path / "r" / "checkpoints" / "latest.h5", "x")
    assert np.array_equal(x1, x2)


@pytest.mark.parametrize("bad", [-1.0, "far", True])
def test_bad_escape_distance(bad, tmp_path):
    with pytest.raises(InputError, match="escape_distance"):
        run_case(CASE, MPI.COMM_SELF, out=str(tmp_path / "b"), sets={"escape_distance": bad},
                 max_steps=1)


@pytest.mark.parametrize("sets, line", [
    ({}, "removed beyond 0.12 m outside it"),
    ({"escape_distance": 0.3}, "removed beyond 0.3 m outside it"),
    ({"escape_distance": math.inf}, "kept (escape_distance = inf)")])
def test_info_says_what_happens_to_escaping_particles(sets, line):
    from parsph.api import prepare_case

    text = prepare_case(CASE, MPI.COMM_SELF, sets=sets).describe()
    assert "particles that leave the domain: " + line in text
