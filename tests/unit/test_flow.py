"""Incompressible flow: restart exactness, failure handling and bad input.

The hydrostatic column (cases/validation/hydrostatic.py) at dx = 0.1 is the small scene.
"""
import json
import subprocess
import sys

import h5py
import numpy as np
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

HYDRO = ROOT / "cases" / "validation" / "hydrostatic.py"
SMALL = {"dx": 0.1}


def _parsph(*args, timeout=180):
    return subprocess.run([sys.executable, "-m", "parsph", str(HYDRO), *map(str, args)], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout)


def test_flow_restart_continues_bit_for_bit(tmp_path):
    a = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=SMALL, max_steps=8)
    run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=SMALL, max_steps=4)
    b = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=SMALL, max_steps=8,
                 restart=str(tmp_path / "b"))
    assert a["steps"] == b["steps"] == 8 and a["sim_time"] == b["sim_time"]
    with h5py.File(tmp_path / "a" / "checkpoints" / "latest.h5") as fa, \
            h5py.File(tmp_path / "b" / "checkpoints" / "latest.h5") as fb:
        for k in ("x", "u", "p", "gid"):
            assert np.array_equal(fa[k][:], fb[k][:]), k
    # the solver really ran and converged every step
    st = a["terms"]["flow"]
    assert st["solves"] == 8 and st["retries"] == 0 and st["iterations_max"] < 100


def test_diverging_solver_retries_then_stops_with_checkpoint(tmp_path):
    """CG assumes a symmetric matrix; the PPE with free-surface and wall rows is not one, and CG
    with GAMG diverges on it.  The run retries with half the time step three times, then stops
    with exit status 1 and a checkpoint of the state before the failed step."""
    out = tmp_path / "cg"
    res = _parsph("--out", out, "--set", "dx=0.1", "--max-steps", "3", "--quiet",
                  "-ppe_ksp_type", "cg", "-ppe_pc_type", "gamg")
    text = res.stdout + res.stderr
    assert res.returncode == 1, text
    log = (out / "run.log").read_text()
    assert log.count("retrying with dt") == 3
    assert "DIVERGED" in log
    with h5py.File(out / "checkpoints" / "latest.h5") as f:
        assert json.loads(f.attrs["reason"]) == "last good state before failure"
        assert json.loads(f.attrs["step"]) == 0          # nothing after the last good state
        assert np.all(f["u"][:] == 0)                     # the state before the failed step
    assert not (out / "summary.json").exists()


def test_rejected_petsc_option_is_bad_input(tmp_path):
    out = tmp_path / "bad"
    res = _parsph("--out", out, "--set", "dx=0.1", "-ppe_ksp_type", "no_such_solver")
    assert res.returncode == 2, res.stdout + res.stderr
    assert "PETSc options (prefix ppe_)" in res.stderr and "no_such_solver" in res.stderr
    assert not out.exists()


def test_walls_without_liquid_is_bad_input(tmp_path):
    case = tmp_path / "dry.py"
    case.write_text(HYDRO.read_text().replace(
        'scene.add("liquid", Box((0, 0, 0), (W, W, H)), species="liquid", material=liquid)', ""))
    res = subprocess.run([sys.executable, "-m", "parsph", str(case), "--out", str(tmp_path / "o"),
                          "--set", "dx=0.1"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "at least one liquid block" in res.stderr, res.stderr
    assert not (tmp_path / "o").exists()


def test_non_positive_viscosity_is_bad_input(tmp_path):
    res = _parsph("--out", tmp_path / "v", "--set", "eta=0.0")
    assert res.returncode == 2 and "eta" in res.stderr, res.stderr
    res = _parsph("--out", tmp_path / "r", "--set", "rho=-1.0")
    assert res.returncode == 2 and "rho" in res.stderr, res.stderr


def test_viscosity_form_441_is_selectable(tmp_path):
    """Eq. 4.41 (numerical density at free-surface particles) as a scene setting: it changes the
    free-surface motion, runs to completion, and an unknown form is bad input."""
    a = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=SMALL, max_steps=5)
    b = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=dict(SMALL, viscosity="4.41"),
                 max_steps=5)
    assert b["steps"] == 5 and b["terms"]["flow"]["retries"] == 0
    assert a["metrics"]["max_speed"] != b["metrics"]["max_speed"]
    res = _parsph("--out", tmp_path / "c", "--set", "dx=0.1", "--set", "viscosity=4.40")
    assert res.returncode == 2 and "viscosity" in res.stderr


def test_wall_settings_are_checked(tmp_path):
    res = _parsph("--out", tmp_path / "w", "--set", "dx=0.1", "--set", "wall_pressure=mirror")
    assert res.returncode == 2 and "wall_pressure" in res.stderr, res.stderr
    res = _parsph("--out", tmp_path / "r", "--set", "dx=0.1", "--set", "wall_relaxation=2.0")
    assert res.returncode == 2 and "wall_relaxation" in res.stderr, res.stderr
    assert not (tmp_path / "w").exists() and not (tmp_path / "r").exists()


def test_hydrostatic_walls_balance_gravity_in_one_step(tmp_path):
    """One step from rest at dx = H/10: with the thesis's wall rows (4.68 as printed) the
    projection leaves 30 % of g dt in the first layer above the floor (measured max speed
    0.077 m/s after g dt = 0.21 m/s); the wall rows that balance the body force leave 0.01
    m/s, most of it at the free surface's corners."""
    sets = {"dx": 0.05, "free_surface_shepard": 0.999}
    a = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=sets, max_steps=1)
    b = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "b"), sets=dict(sets, wall_pressure="4.68"),
                 max_steps=1)
    g_dt = 9.81 * a["sim_time"]
    assert a["metrics"]["max_speed"] < 0.08 * g_dt
    assert b["metrics"]["max_speed"] > 0.2 * g_dt


def test_preconditioner_reuse(tmp_path):
    """-ppe_pc_refresh 5: the column at rest keeps its BoomerAMG hierarchy for five solves (two
    builds in ten steps) at the iterations of fresh builds (measured 3.6 on average, 4 fresh),
    and gives the same state to the solver tolerance.  In the dam break the matrix changes too
    fast for a hierarchy to last: every reused solve stops at twice the fresh iterations and is
    redone with a fresh build, so the run is the same as without reuse, only a little slower."""
    a = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "a"), sets={"dx": 0.05}, max_steps=10)
    res = _parsph("--out", tmp_path / "b", "--set", "dx=0.05", "--max-steps", "10", "--quiet",
                  "-ppe_pc_refresh", "5")
    assert res.returncode == 0, res.stderr
    b = json.loads((tmp_path / "b" / "summary.json").read_text())
    fa, fb = a["terms"]["flow"], b["terms"]["flow"]
    assert fa["pc_builds"] == 10 and fb["pc_builds"] == 2 and fb["pc_reused"] == 8
    assert fb["iterations_mean"] <= 1.5 * fa["iterations_mean"]
    assert abs(b["metrics"]["max_speed"] - a["metrics"]["max_speed"]) < 1e-6 * 9.81 * a["sim_time"]
    log = (tmp_path / "b" / "run.log").read_text()
    assert "rebuilt every 5 solves at most" in log


def test_ppe_per_step_table(tmp_path):
    """flow_steps.csv holds one row per step (iterations, residual, times); a restart keeps the
    rows up to its checkpoint and appends after them: no step twice, none missing."""
    import csv
    out = tmp_path / "t"
    run_case(HYDRO, MPI.COMM_SELF, out=str(out), sets=SMALL, max_steps=6)
    rows = list(csv.DictReader(open(out / "flow_steps.csv")))
    assert [int(r["step"]) for r in rows] == list(range(1, 7))
    assert all(int(r["iterations"]) > 0 and float(r["solve_s"]) > 0 for r in rows)
    assert all(float(r["residual"]) >= 0 and int(r["converged_reason"]) > 0 for r in rows)
    # restart from the step-3 checkpoint of a second run, then run on to step 6
    out2 = tmp_path / "r"
    run_case(HYDRO, MPI.COMM_SELF, out=str(out2), sets=dict(SMALL, checkpoint_every=3), max_steps=6)
    ck = out2 / "checkpoints" / "step_00000003.h5"
    run_case(HYDRO, MPI.COMM_SELF, out=str(out2), sets=SMALL, max_steps=6, restart=str(ck))
    rows2 = list(csv.DictReader(open(out2 / "flow_steps.csv")))
    assert [int(r["step"]) for r in rows2] == list(range(1, 7))
    assert [r["iterations"] for r in rows2] == [r["iterations"] for r in rows]


def test_energy_budget_closes_and_changes_nothing(tmp_path):
    """``energy_budget``: the work of the viscous, interface, body and pressure accelerations
    adds up to the liquid's kinetic energy (the oscillating CSF drop, r0/dx = 5, released from
    rest: 10 steps) to round-off, since u^{n+1} - u^n is dt times their sum.  Switched on it
    changes no particle (bit-identical checkpoints); off (the default) nothing of it is summed
    or reported."""
    osc = ROOT / "cases" / "validation" / "drop_oscillation.py"
    sets = {"resolution": 5.0}
    a = run_case(osc, MPI.COMM_SELF, out=str(tmp_path / "a"), sets=sets, max_steps=10)
    b = run_case(osc, MPI.COMM_SELF, out=str(tmp_path / "b"),
                 sets=dict(sets, energy_budget=True), max_steps=10)
    w = b["terms"]["flow"]
    total = w["viscous_J"] + w["interface_J"] + w["body_J"] + w["pressure_J"]
    assert w["kinetic_J"] > 0 and w["interface_J"] > 0 and w["viscous_J"] < 0
    assert abs(total - w["kinetic_J"]) < 1e-9 * abs(w["interface_J"]), w
    assert "kinetic_J" not in a["terms"]["flow"]
    with h5py.File(tmp_path / "a" / "checkpoints" / "latest.h5") as fa, \
            h5py.File(tmp_path / "b" / "checkpoints" / "latest.h5") as fb:
        for k in ("x", "u", "p"):
            assert np.array_equal(fa[k][:], fb[k][:]), k
    res = _parsph("--out", tmp_path / "c", "--set", "dx=0.1", "--set", "energy_budget=2")
    assert res.returncode == 2 and "energy_budget" in res.stderr, res.stderr
