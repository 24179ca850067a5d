"""Validation of surface tension at small resolutions (thesis Secs. 6.1.2 and 6.2.3).

The thesis's resolutions (up to 268,096 particles) run from ``benchmarks/`` and
``python -m parsph study``; here the coarse ends, with bounds from what they measured
(docs/surface_tension.md) plus a margin for the initial transient of a short run.
"""
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT

LAPLACE = ROOT / "cases" / "validation" / "laplace_drop.py"
OSC = ROOT / "cases" / "validation" / "drop_oscillation.py"


@pytest.mark.parametrize("method, scaling, bound, spacing", [
    ("young_laplace", None, 0.45, 0.8), ("young_laplace", False, 0.22, 0.95),
    ("csf", None, 0.25, 0.7)])
def test_laplace_pressure_jump(tmp_path, method, scaling, bound, spacing):
    """r0/dx = 8 for 0.05 s: the core pressure is 20 Pa within ``bound`` and the drop keeps
    its particles apart (mean nearest-neighbour distance above ``spacing`` dx; 1 on the lattice).

    Young-Laplace with Eq. 6.15's (1 + 1/S) (the default): measured 35.9 %, spacing 0.84 dx
    (26.6 % at r0/dx = 10 and 0.1 s; thesis 13.6 %); with 2 sigma kappa (``shepard_scaling``
    False): 15.5 %, 0.99 dx (9.9 % at 10).  The (1 + 1/S) raises p_o in the outer layers of the
    free-surface band, and with the outer-pressure gradient the core takes the band's mean
    (docs/surface_tension.md).  With the printed gradient and no band average, 6.9 % but 0.38 dx:
    the surface layers had clumped.  CSF: measured 14.2 %, spacing 0.80 dx: its band curvature
    is 19 % high on this lattice and converges from above (docs; thesis 18.0 % at r0/dx = 10;
    5.0 % with the old correction matrix, whose error grew with resolution).  A coarser drop and a
    shorter run are worse, and a sign error in the curvature or the force would give a negative
    pressure or an error near 100 %."""
    sets = {"method": method, "resolution": 8.0, "end_time": 0.05}
    if scaling is not None:
        sets["shepard_scaling"] = scaling
    s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path), sets=sets)
    err = s["errors"]["laplace_pressure"]
    assert s["metrics"]["p_core_Pa"] > 0
    assert err < bound, err
    assert s["terms"]["flow"]["retries"] == 0
    assert s["metrics"]["spacing_mean_over_dx"] > spacing, s["metrics"]


def test_csf_drop_oscillation_frequency_and_damping(tmp_path):
    """r0/dx = 8, 1.5 periods: the fitted frequency within 12 % of Eq. 6.60 (measured 8.5 %,
    9.9 % at r0/dx = 12; thesis 7.5 % at r0/dx = 20).  The damping is a strict expected
    failure: the P2 mode hardly damps (lambda 3.7 1/s against 25; at r0/dx = 12 the amplitude
    even grows).  With the band curvature's old correction matrix (L^l) it was 15.5 % off at
    r0/dx = 8 but 88 % at 12: the coarse drop's compaction noise had supplied the damping
    (docs/surface_tension.md, "CSF curvature over the band").  A potential flow has no
    Laplacian of velocity inside, so its viscous damping is the free surface's stress, which
    the truncated viscous sum (4.38) does not carry; not fixed."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": 8.0})
    e = s["errors"]
    assert e["omega"] < 0.12, e
    assert s["metrics"]["fit_rms_over_dx"] < 0.2      # the damped cosine describes the motion
    assert e["damping"] >= 0.25, "the CSF drop damps within 25 % now: make this check plain"
    pytest.xfail("CSF oscillation: the P2 mode hardly damps (docs/surface_tension.md)")


def test_pairwise_tension_oscillation_gives_its_calibrated_sigma(tmp_path):
    """The pair forces' strength comes from the mean-field Kirkwood-Buff relation, which ignores
    the lattice's discreteness and the truncated support at the surface: the p2 drop's frequency
    (Eq. 6.60 solved for sigma) measured 0.58 sigma at r0/dx = 8 (docs/surface_tension.md).  The
    bounds catch a calibration off by a factor of two or a force of the wrong sign (a repulsive
    pair force does not oscillate back)."""
    s = run_case(OSC, MPI.COMM_SELF, out=str(tmp_path),
                 sets={"method": "pairwise_tension", "resolution": 8.0, "periods": 2.0})
    ratio = s["metrics"]["sigma_from_omega"] / 0.01
    assert 0.4 < ratio < 0.8, ratio
    assert s["terms"]["flow"]["retries"] == 0


def test_plateau_rayleigh_tear_off_time(plateau_rayleigh_jet):
    """r0/dx = 5 (4,000 particles) to 4.5 t_c with the case's particle shifting: the thread
    tears at t/t_c within 25 % of the thesis's 3.42 and within 20 % of Olejnik & Szewc's SPH
    value 4.49.  Measured 4.06 (18.8 % and 9.5 %; 3.71 at r0/dx = 7); without shifting it tore
    at 1.76, where the bounds fail (docs/validation.md).  The run is the stability suite's
    (tests/conftest.py)."""
    s = plateau_rayleigh_jet[0]
    assert s["metrics"]["torn"] == 1
    e = s["errors"]
    assert e["tear_off_vs_thesis"] < 0.25, e
    assert e["tear_off_vs_olejnik_szewc"] < 0.20, e
