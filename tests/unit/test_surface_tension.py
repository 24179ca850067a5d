"""Surface tension kernels on lattice spheres, bad input, and the cost of not declaring it.

The curvature tests take a sphere cut from the cubic lattice (the initial state of every drop
case) and compare the mean curvature of its outer particle layers with 1/R.
"""
import csv

import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import prepare_case, run_case
from parsph.errors import InputError
from parsph.kernels import NeighbourList
from parsph.physics import surface_tension as st
from parsph.physics.flow import shepard_split, surface_average
from tests.helpers import ROOT, load_benchmark

LAPLACE = ROOT / "cases" / "validation" / "laplace_drop.py"
HYDRO = ROOT / "cases" / "validation" / "hydrostatic.py"


def _sphere(res, hdx=2.5, offset=0.0):
    """A lattice sphere of radius 1 (dx = 1/res, sites shifted by ``offset`` dx): positions,
    volumes, species, neighbour list, S and S^l (the flow's Shepard sums), h."""
    dx = 1.0 / res
    h = hdx * dx
    m = int(res) + 2
    g = (np.arange(-m, m) + 0.5) * dx + offset * dx
    X = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    X = X[np.linalg.norm(X, axis=1) <= 1.0]
    n = len(X)
    vol = np.full(n, dx ** 3)
    sp = np.zeros(n, np.int8)
    nb = NeighbourList(X, n, 2 * h)
    S, Sl = np.zeros(n), np.zeros(n)
    shepard_split(X, vol, sp, nb.indptr, nb.indices, h, 3, S, Sl)
    return X, vol, sp, nb, S, Sl, h


def lattice_sphere(res, hdx, eps_h, tangent, offset=0.0):
    """kappa r0, |n~| h, S^n, S^l and r/r0 of a lattice sphere of radius 1 with dx = 1/res."""
    X, vol, sp, nb, S, Sl, h = _sphere(res, hdx, offset)
    n, dx = len(X), 1.0 / res
    raw = np.zeros((n, 3))
    st.raw_normals(X, vol, sp, st.NEIGHBOURS_LIQUID, True, nb.indptr, nb.indices, h, 3, raw)
    nhat, nmag = np.zeros((n, 3)), np.zeros(n)
    st.smooth_normals(X, vol, sp, raw, st.NEIGHBOURS_LIQUID, eps_h / h, nb.indptr, nb.indices,
                      h, 3, nhat, nmag)
    kappa, Sn = np.zeros(n), np.zeros(n)
    st.liquid_curvature(X, vol, sp, nhat, nmag, tangent, nb.indptr, nb.indices, h, 3, kappa, Sn)
    r = np.linalg.norm(X, axis=1)
    return dict(x=X, r=r, kappa=kappa, nhat=nhat, nmag=nmag * h, Sn=Sn, Sl=Sl, S=S, dx=dx)


@pytest.mark.parametrize("res", [10, 20])
def test_young_laplace_curvature_of_lattice_sphere(res):
    """The tangent-space curvature (6.7-6.14) of the outermost layer (r > 1 - dx) is 1/R to
    within 12 %: measured 1.113 (r0/dx = 10) and 1.064 (20), approaching 1 as dx shrinks; the
    normals point radially out to 1e-3."""
    s = lattice_sphere(res, 2.5, 0.15 if res < 13 else 0.1, True)
    outer = s["r"] > 1 - s["dx"]
    assert np.all(s["nmag"][outer] > 0)
    k = s["kappa"][outer].mean()
    assert 0.97 < k < 1.12, k
    radial = np.sum(s["nhat"][outer] * s["x"][outer], axis=1) / s["r"][outer]
    assert radial.min() > 0.998
    # the bulk keeps no normal: no curvature, no pressure
    assert np.all(s["kappa"][s["r"] < 0.5] == 0.0)


def test_csf_divergence_converges_over_the_band():
    """The CSF curvature (6.51) sums over the neighbours with a kept normal (summing the zero
    normals of discarded neighbours, Eq. 6.51 read literally, gave 2.5-3.3/R) with the
    correction matrix over the same neighbours (L^n).  What the CSF pressure jump integrates is
    the curvature over the whole band, so the mean over the free-surface rows (S <= 0.95,
    zero where the normal is discarded) is checked, on lattice spheres at the CSF drop's
    h = 2 dx and epsilon_n = 0.3/h: measured 1.120, 1.038, 1.014 / R at r0/dx = 10, 15, 20,
    and every half-dx layer of kept normals within 0.88-1.22 / R.  With L^l over all liquid
    neighbours (Eq. 6.9) the mean fell with resolution, 0.885, 0.781, 0.748 / R, the inner
    layers 0.47-0.72 / R: the bounds (13, 6 and 4 %) fail there."""
    for res, bound in ((10, 0.13), (15, 0.06), (20, 0.04)):
        s = lattice_sphere(res, 2.0, 0.3, False)
        kept = s["nmag"] > 0
        band = s["S"] <= 0.95
        mean = np.where(kept, s["kappa"], 0.0)[band].mean()
        assert abs(mean - 1.0) < bound, (res, mean)
        depth = np.floor((1.0 - s["r"]) / s["dx"] * 2) / 2
        for d in np.unique(depth[kept]):
            k = s["kappa"][kept & (depth == d)].mean()
            assert 0.85 < k < 1.25, (res, d, k)


def test_curvature_does_not_depend_on_lattice_offset():
    """Shifting the lattice by a fraction of dx changes the outer layer's mean curvature by
    less than 5 % (an asymmetric initial lattice, Fig. 6.2a's r0/dx = 13.3, must not bias it)."""
    a = lattice_sphere(12, 2.5, 0.15, True)
    b = lattice_sphere(12, 2.5, 0.15, True, offset=0.37)
    ka = a["kappa"][a["r"] > 1 - a["dx"]].mean()
    kb = b["kappa"][b["r"] > 1 - b["dx"]].mean()
    assert abs(ka - kb) / ka < 0.05, (ka, kb)


def test_tangent_trace_of_a_known_tensor():
    """t1.K t1 + t2.K t2 for K = diag(1, 2, 3) and n = z is 1 + 2 (the normal's 3 removed); for
    n = y (t1 falls back to n x x) it is 1 + 3."""
    K = np.diag([1.0, 2.0, 3.0])
    assert st._tangent_trace(0.0, 0.0, 1.0, K) == pytest.approx(3.0)
    assert st._tangent_trace(0.0, 1.0, 0.0, K) == pytest.approx(4.0)


@pytest.mark.parametrize("sets, what", [
    ({"normal_threshold": 0.0}, "normal_threshold"),
    ({"normal_threshold": -0.1}, "normal_threshold"),
    ({"sigma": -0.01}, "sigma"),
    ({"method": "both"}, "method"),
    ({"method": "csf", "csf_force": "both"}, "csf_force"),
    ({"method": "csf", "csf_delta": "normalised"}, "csf_delta"),
    ({"shepard_scaling": "round"}, "shepard_scaling"),
    ({"shepard_scaling": 1}, "shepard_scaling"),
    ({"method": "csf", "concave_guard": "yes"}, "concave_guard"),
])
def test_bad_surface_tension_input(sets, what):
    with pytest.raises(InputError) as e:
        prepare_case(LAPLACE, MPI.COMM_SELF, sets=sets)
    assert what in str(e.value)


def test_two_normal_models_and_missing_flow_are_refused():
    from parsph import Scene, Sphere, materials
    from parsph.physics import build_terms

    liquid = materials.Constant("l", rho=1000, eta=0.01, sigma=0.01)
    for physics, what in ((["flow", "young_laplace", "csf"], "one normal surface-tension"),
                          (["young_laplace"], "'flow' declared with 'young_laplace'")):
        s = Scene("x", physics=physics, dx=0.1, end_time=1.0)
        s.add("d", Sphere((0, 0, 0), 0.5), species="liquid", material=liquid)
        with pytest.raises(InputError) as e:
            terms = build_terms(s)
            for t in terms:
                t.check(s, s.generate())
        assert what in str(e.value)
    # a liquid without sigma
    s = Scene("x", physics=["flow", "csf"], dx=0.1, end_time=1.0)
    s.add("d", Sphere((0, 0, 0), 0.5), species="liquid",
          material=materials.Constant("l", rho=1000, eta=0.01))
    with pytest.raises(InputError) as e:
        build_terms(s)
    assert "sigma" in str(e.value)


def test_undeclared_surface_tension_costs_nothing(tmp_path):
    """A flow scene without surface tension (nor wetting, Marangoni, pair forces) allocates no
    normal, curvature, solid-normal or Marangoni field, registers no interface term (p_ext is
    never touched) and has no surface-tension timer or report; the Laplace drop has them."""
    from parsph.physics.marangoni import Marangoni
    from parsph.physics.wetting import Wetting

    fields = set(st.YoungLaplace.fields) | set(st.CSF.fields)
    hydro = prepare_case(HYDRO, MPI.COMM_SELF, sets={"dx": 0.1})
    every = fields | set(Wetting.fields) | set(Marangoni.fields)   # n_sf, f_marangoni, grad_T, ...
    assert not every & set(hydro.initial_particles(0, 1).fields)
    flow = [t for t in hydro.terms if t.name == "flow"][0]
    assert flow.interface_terms == []
    s = run_case(HYDRO, MPI.COMM_SELF, out=str(tmp_path / "h"), sets={"dx": 0.1}, max_steps=2)
    names = {"young_laplace", "csf", "wetting", "marangoni", "pairwise_tension"}
    assert not names & (set(s["timers"][0]) | set(s["terms"]))
    drop = prepare_case(LAPLACE, MPI.COMM_SELF, sets={"resolution": 4.0})
    assert fields <= set(drop.initial_particles(0, 1).fields)
    assert [t.name for t in [t for t in drop.terms if t.name == "flow"][0].interface_terms] \
        == ["young_laplace"]


def test_undeclared_concave_guard_and_flat_factor_cost_nothing(tmp_path, monkeypatch):
    """Without ``concave_guard`` and ``shepard_scaling="flat"`` a CSF scene never computes
    S_flat (the lattice sum of :func:`st.flat_face_shepard` is made to fail) and reports no
    ``guarded_max``; each setting alone computes it once, and the guard reports its count."""
    calls = []

    def refuse(h_over_dx):
        raise AssertionError("S_flat computed in a scene that asked for neither setting")

    base = {"method": "csf", "resolution": 4.0}
    monkeypatch.setattr(st, "flat_face_shepard", refuse)
    s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path / "plain"), sets=base, max_steps=2)
    assert s["steps"] == 2 and "guarded_max" not in s["terms"]["csf"]
    monkeypatch.undo()
    real = st.flat_face_shepard
    monkeypatch.setattr(st, "flat_face_shepard", lambda hdx: calls.append(hdx) or real(hdx))
    for name, sets in (("guard", {"concave_guard": True}),
                       ("flat", {"shepard_scaling": "flat"}),
                       ("both", {"concave_guard": True, "shepard_scaling": "flat"})):
        calls.clear()
        s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path / name), sets=dict(base, **sets),
                     max_steps=2)
        assert calls == [2.0], (name, calls)          # once, at the CSF's h/dx
        assert ("guarded_max" in s["terms"]["csf"]) == ("concave_guard" in sets), name


def test_csf_as_a_boundary_pressure_balances_a_drop_at_rest(tmp_path):
    """``csf_force="boundary"`` hands CSF's normal force to the free-surface rows as p_o
    (docs/surface_tension.md, "CSF as a boundary pressure"): it allocates the band average's
    field and the flow's outer pressure, which the thesis's body force does not.  One
    projection from rest (the lattice sphere, r0/dx = 6, no initial flow): the body force leaves
    its band unbalanced (measured largest speed 7.3 mm/s with (1 + 1/S), 4.1 without), the
    boundary pressure balances it up to the curvature's variation along the surface (0.60 and
    0.24 mm/s).  The bounds sit between the two by a factor of two or more either way."""

    speeds = {}
    for force in ("body", "boundary"):
        sets = {"method": "csf", "resolution": 6.0, "csf_force": force}
        prep = prepare_case(LAPLACE, MPI.COMM_SELF, sets=sets)
        csf = [t for t in prep.terms if t.name == "csf"][0]
        flow = [t for t in prep.terms if t.name == "flow"][0]
        assert ("laplace" in prep.initial_particles(0, 1).fields) == (force == "boundary")
        assert flow.sets_p_o == (force == "boundary") and csf.force == force
        for scaling in (True, False):
            s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path / f"{force}{scaling}"),
                         sets=dict(sets, shepard_scaling=scaling), max_steps=1)
            speeds[force, scaling] = s["metrics"]["max_speed"]
    for scaling in (True, False):
        assert speeds["body", scaling] > 2e-3, speeds
        assert speeds["boundary", scaling] < 1.2e-3, speeds


@pytest.fixture
def flat_slab(monkeypatch):
    """benchmarks/csf_flat_slab.py's periodic slab (16 layers, CSF at the fixed mean curvature
    kappa0 = 1/mm, 2 sigma kappa0 = 20 Pa), on the exact lattice (no jitter), with its curvature
    patch (its ``fixed_curvature``) applied through ``monkeypatch`` so that it ends with the
    test."""
    from parsph.case import load_module

    path = ROOT / "benchmarks" / "csf_flat_slab.py"
    monkeypatch.setattr(st, "liquid_curvature",
                        load_module(str(path)).fixed_curvature(st.liquid_curvature))
    return path


def test_csf_delta_function_on_a_flat_face(flat_slab, tmp_path):
    """Eq. 6.26's delta function on a flat face at a fixed curvature (docs/surface_tension.md,
    "The delta function of Eq. 6.26"): with the raw normal's length (``csf_delta="raw"``) the
    slab's mid-plane pressure is the jump 2 sigma kappa0 = 20 Pa, with the smoothed normal's
    (the default) 70-80 % of it.  On the exact lattice the second layer of both faces changes
    type at once every 40-50 steps (576 or 288 free-surface rows), and the pressure with it:
    raw 21.3-22.3 and 17.7-18.6 Pa, smoothed 16.0-16.3 and 13.4-13.7 Pa; averaged over steps
    10-68 (6 ms) raw 20.9 Pa, smoothed 15.7 Pa (to 12 ms: 20.3 and 13.5 Pa; with the
    benchmark's jitter 20.0-20.7 and 14.1 Pa).  The bounds, 10 % about 20 Pa and below
    17.5 Pa, lie between the two readings."""
    p_mid = {}
    for delta in ("raw", "smoothed"):
        out = tmp_path / delta
        s = run_case(flat_slab, MPI.COMM_SELF, out=str(out),
                     sets={"csf_delta": delta, "jitter": 0.0, "end_time": 0.006,
                           "free_surface_hysteresis": 0.02})
        assert s["status"] == "completed" and s["steps"] > 60
        with open(out / "monitor_steps.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["step"]) >= 10]
        p_mid[delta] = float(np.mean([float(r["p_mid"]) for r in rows]))
    assert p_mid["raw"] == pytest.approx(20.0, rel=0.10), p_mid
    assert p_mid["smoothed"] < 17.5, p_mid


def test_csf_band_sum_of_a_flat_lattice_face():
    """benchmarks/csf_band_integral.py: on a flat lattice face at h = 2 dx and epsilon_n =
    0.3/h the kept normals are the two outer layers (|n~| h = 0.479, 0.301; S^n = 0.620), and
    the band sum of (1 + 1/S^n)|n~| dx is 1.019 (raw normal 1.265): a balance of Eq. 6.28
    across the band alone gives about sigma kappa, half the jump (docs/surface_tension.md,
    "The delta function of Eq. 6.26").  The lattice is exact: the bounds are round-off wide."""
    mod = load_benchmark("csf_band_integral")
    depth, sn, m, raw, smoothed_sum, raw_sum, two_sum = mod.band(2.0, 0.3)
    assert list(depth) == [0.0, 1.0]
    assert m == pytest.approx([0.479, 0.301], abs=1e-3) and sn == pytest.approx(0.620, abs=1e-3)
    assert smoothed_sum == pytest.approx(1.019, abs=1e-3)
    assert raw_sum == pytest.approx(1.265, abs=1e-3)
    assert two_sum == pytest.approx(0.780, abs=1e-3)


def test_pairwise_strength_and_contact_angle():
    """s_ll is positive (repulsive below R/3, attractive beyond, as the Kirkwood-Buff integral
    of the cosine force is negative), scales as sigma dx^6 / R^5, and Young's relation for pair
    forces gives s_ls = s_ll (1 + cos Theta)/2: 90 degrees -> s_ll/2, 0 -> s_ll, 180 -> 0."""
    s1 = st.pairwise_strength(0.01, 1e-4, 4e-4)
    assert s1 > 0
    assert st.pairwise_strength(0.02, 1e-4, 4e-4) == pytest.approx(2 * s1)
    assert st.pairwise_strength(0.01, 2e-4, 8e-4) == pytest.approx(2 * s1)   # 2^6 / 2^5
    from parsph import Box, Scene, materials

    liquid = materials.Constant("l", rho=1000, eta=0.01, sigma=0.01)
    for theta, ratio in ((90.0, 0.5), (60.0, 0.75), (150.0, 0.5 * (1 - np.sqrt(3) / 2))):
        scene = Scene("x", physics=["flow", "pairwise_tension"], dx=1e-4, h_over_dx=2.0,
                      end_time=1.0, contact_angle=theta)
        scene.add("d", Box((0, 0, 0), (1e-3,) * 3), species="liquid", material=liquid)
        t = st.PairwiseTension(scene)
        t.check(scene, None)
        assert t.s_ls / t.s_ll == pytest.approx(ratio)


@pytest.mark.parametrize("kw, what", [({"pairwise_range": 3.0}, "pairwise_range"),
                                      ({"contact_angle": 180.0}, "contact_angle"),
                                      ({"contact_angle": 0.0}, "contact_angle")])
def test_bad_pairwise_input(kw, what):
    from parsph import Box, Scene, materials

    liquid = materials.Constant("l", rho=1000, eta=0.01, sigma=0.01)
    scene = Scene("x", physics=["flow", "pairwise_tension"], dx=1e-4, end_time=1.0, **kw)
    scene.add("d", Box((0, 0, 0), (1e-3,) * 3), species="liquid", material=liquid)
    with pytest.raises(InputError) as e:
        st.PairwiseTension(scene).check(scene, None)
    assert what in str(e.value)


def test_surface_tension_time_step_limit(tmp_path):
    """Eq. 4.66's capillary limit sqrt(h^3 rho / (2 pi sigma)) is the surface terms' dt limit,
    and for the Laplace drop (r0/dx = 4, h = 2.5 dx) it sets the run's step: 0.25 times it
    (the viscous limit h^2 rho / (2 eta) is 2.5 times larger at this resolution)."""
    import math

    s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": 4.0},
                 max_steps=1)
    h = 2.5 * 1e-3 / 4.0
    cap = math.sqrt(h ** 3 * 1000.0 / (2 * math.pi * 0.01))
    assert h * h * 1000.0 / (2 * 0.01) > 2 * cap
    assert s["sim_time"] == pytest.approx(0.25 * cap, rel=1e-12)


def test_uniform_outer_pressure_exerts_no_force():
    """A liquid at rest whose pressure equals a uniform external pressure p_o = 20 Pa feels no
    pressure force with the outer-pressure gradient (to rounding: |a| < 1e-9 of p_o/(rho h));
    the bulk form 4.35 as printed gives the layers under the free surface (S just above 0.95)
    (p_a + p_o) sum_b V_b grad W_ab / rho, outwards and up to 0.35 p_o/(rho h): the push
    that made drops under a Young-Laplace pressure eject particles (docs/surface_tension.md)."""
    from parsph.physics.flow import pressure_accel

    X, vol, sp, nb, S, _, h = _sphere(8)
    n, rho, po, thr = len(X), np.full(len(X), 1000.0), 20.0, 0.95
    p = np.full(n, po)
    p_ext = np.where(S <= thr, po, 0.0)
    p_out = np.zeros(n)
    surface_average(X, vol, p_ext, sp, S, thr, nb.indptr, nb.indices, h, 3, p_out)
    band = (S > thr) & (p_out > 0)                     # bulk particles next to the surface
    assert band.sum() > 50 and np.allclose(p_out[band], po)
    scale = po / (1000.0 * h)
    acc = np.zeros((n, 3))
    pressure_accel(X, vol, rho, p, p_ext, p_out, sp, S, thr, nb.indptr, nb.indices, h, 3, acc)
    assert np.abs(acc).max() < 1e-9 * scale
    pressure_accel(X, vol, rho, p, p_ext, np.zeros(n), sp, S, thr, nb.indptr, nb.indices, h, 3,
                   acc)
    radial = np.sum(acc * X, axis=1) / np.linalg.norm(X, axis=1)
    assert radial[band].max() > 0.05 * scale and radial[band].min() > -1e-9 * scale


def test_laplace_smoothing_is_an_average_over_the_surface_band():
    """The band average of a constant is that constant, on the band and at the bulk particles
    next to it (their outer pressure), and 0 deeper in; of a field that varies, it lies within
    the field's range on the band and varies less."""
    X, vol, sp, nb, S, _, h = _sphere(14)                    # a core beyond the band's reach
    band = S <= 0.95
    out = np.zeros(len(X))
    surface_average(X, vol, np.where(band, 3.0, 0.0), sp, S, 0.95, nb.indptr, nb.indices,
                    h, 3, out)
    assert np.allclose(out[band], 3.0)
    inner = ~band
    assert np.allclose(out[inner & (out > 0)], 3.0) and np.sum(inner & (out == 0.0)) > 50
    v = np.where(band, 1.0 + X[:, 0], 0.0)
    surface_average(X, vol, v, sp, S, 0.95, nb.indptr, nb.indices, h, 3, out)
    assert out[band].min() >= v[band].min() and out[band].max() <= v[band].max()
    assert np.std(out[band]) < np.std(v[band])


@pytest.mark.parametrize("hdx", [2.0, 2.5])
def test_flat_face_shepard_is_the_top_layer_of_a_lattice_slab(hdx):
    """S_flat of shepard_scaling="flat" is the kernel's own Shepard sum S^l at the middle of the
    top face of a lattice slab (shepard_split over real particles), and the factor is 2 from
    there up and 1 + S_flat/S^l below: on a lattice sphere's outermost particles (S^l under
    the flat face's) it exceeds 2, and by less than the thesis's 1 + 1/S."""
    res = 8
    dx, h = 1.0 / res, hdx / res
    g = (np.arange(-12, 13)) * dx
    X = np.array(np.meshgrid(g, g, g[g <= 0.0], indexing="ij")).reshape(3, -1).T
    n = len(X)
    vol, sp = np.full(n, dx ** 3), np.zeros(n, np.int8)
    nb = NeighbourList(X, n, 2 * h)
    S, Sl = np.zeros(n), np.zeros(n)
    shepard_split(X, vol, sp, nb.indptr, nb.indices, h, 3, S, Sl)
    top = np.argmin(np.linalg.norm(X, axis=1))                  # (0, 0, 0), far from the sides
    s_flat = st.flat_face_shepard(hdx)
    assert s_flat == pytest.approx(Sl[top], rel=1e-12)
    assert s_flat == pytest.approx({2.0: 0.6880, 2.5: 0.6501}[hdx], abs=1e-4)

    class Scene:
        h, dx, shepard_scaling = hdx / res, 1.0 / res, "flat"
    term = st.YoungLaplace(Scene())
    s = np.array([1.0, 0.95, s_flat, 0.5 * s_flat, 0.25 * s_flat])
    assert np.allclose(term.factor(s, s), [2, 2, 2, 3, 5])
    sph = lattice_sphere(10, hdx, 0.1, False)
    outer = sph["Sl"] <= s_flat
    assert outer.sum() > 100
    f = term.factor(sph["Sl"], sph["Sl"])
    assert np.all(f[outer] >= 2.0) and np.all(f[~outer] == 2.0)
    assert np.all(f[outer] < 1.0 + 1.0 / sph["Sl"][outer])


def test_bad_pressure_gradient_is_refused():
    with pytest.raises(InputError) as e:
        prepare_case(LAPLACE, MPI.COMM_SELF, sets={"pressure_gradient": "both"})
    assert "pressure_gradient" in str(e.value)


def test_interface_terms_have_their_own_timer(tmp_path):
    """The Young-Laplace term works inside the flow's step; its timer holds that time (at least
    the time the term counts itself, ``terms.young_laplace.time_s``), once per step, and the
    flow's own seconds exclude it."""
    s = run_case(LAPLACE, MPI.COMM_SELF, out=str(tmp_path), sets={"resolution": 4.0},
                 max_steps=3)
    t = s["timers"][0]
    yl = t["young_laplace"]
    assert yl["calls"] == 3 and yl["seconds"] >= s["terms"]["young_laplace"]["time_s"] > 0
    assert 0 < t["flow"]["own_seconds"] <= t["flow"]["seconds"] - yl["seconds"] + 1e-9


def test_laplace_plot_groups_runs_by_their_variant():
    """benchmarks/surface_tension_plots.py draws one line per method and variant: a ``--set``
    that picks the resolution or run length, or sets what the case or scene takes anyway
    (normal_threshold=0.3 on CSF, 0.15 on YL at r0/dx = 10, free_surface_hysteresis=0), is no
    variant; a threshold or margin the case would not take is."""
    from parsph.case import load_module

    plots = load_benchmark("surface_tension_plots")
    case = load_module(str(ROOT / "cases" / "validation" / "laplace_drop.py"))

    def run(method, resolution, *sets):
        params = dict(case.PARAMETERS, method=method, resolution=resolution)
        for item in sets:
            k, v = item.split("=", 1)
            if k in params:
                params[k] = float(v)
        cmd = ["python -m parsph", "laplace_drop.py"]
        for item in (f"method={method}", f"resolution={resolution}") + sets:
            cmd += ["--set", item]
        return {"parameters": params, "command": cmd + ["--out", "x"]}

    assert plots.variant(run("csf", 12.0, "normal_threshold=0.3", "end_time=0.3")) == ""
    assert plots.variant(run("csf", 8.0, "free_surface_hysteresis=0.0")) == ""
    assert plots.variant(run("young_laplace", 10.0, "normal_threshold=0.15")) == ""
    assert plots.variant(run("csf", 12.0, "normal_threshold=0.1")) == "normal_threshold=0.1"
    assert plots.variant(run("young_laplace", 20.0, "normal_threshold=0.15")) == \
        "normal_threshold=0.15"                     # the case takes 0.1/h above r0/dx = 13.3
    assert plots.variant(run("csf", 15.0, "free_surface_hysteresis=0.02", "samples=200")) == \
        "free_surface_hysteresis=0.02"
    assert plots.variant(run("csf", 10.0, "csf_delta=raw")) == "csf_delta=raw"


def test_laplace_case_averages_every_step_and_reports_an_alternation():
    """The Laplace case reads its pressures after every step and averages them all: a CSF
    drop whose free-surface rows change type at every step alternates between two core
    pressures (18.8 and 13.0 Pa at r0/dx = 20, docs/validation.md), and samples every 20
    steps of a constant dt all fell on one of them.  Here the report is fed such a series
    (constant dt, 18.85 Pa on even steps, 13.62 on odd ones, a shortened landing step of
    5 Pa at the end): it must give their mean, 16.235 Pa, to rounding, name the alternation
    (5.23 Pa over 20 Pa = 0.2615) and leave the short step out."""
    from types import SimpleNamespace

    from parsph.case import build_scene, load_module

    case = load_module(str(LAPLACE))
    scene, params = build_scene(case, {"method": "csf", "resolution": "6"})
    assert scene.monitor_every == 0           # every step: a cadence can alias the alternation
    dt, steps = 2.5e-5, 4000
    rows = [{"step": k, "time": k * dt, "dt": dt, "p_core": 18.85 if k % 2 == 0 else 13.62,
             "p_shell": 16.0, "p_std_inner": 0.1} for k in range(1, steps + 1)]
    rows[-1].update(dt=0.2 * dt, p_core=5.0)  # the step that lands on the end
    dx = params["r0"] / params["resolution"]
    g = (np.arange(-6, 6) + 0.5) * dx
    X = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    X = X[np.linalg.norm(X, axis=1) <= params["r0"]]
    fields = {"x": X, "p": np.full(len(X), 16.0), "u": np.zeros_like(X)}
    run = SimpleNamespace(monitor=rows, t=steps * dt, x=lambda species=None: X,
                          field=lambda name, species=None: fields[name],
                          count=lambda species=None: len(X), sum=lambda v: v, max=lambda v: v,
                          min=lambda v: v)
    m = scene.report(run)["metrics"]
    assert m["p_core_Pa"] == pytest.approx(0.5 * (18.85 + 13.62), rel=1e-3)   # 800 steps, even
    assert m["p_core_alternation_rel"] == pytest.approx((18.85 - 13.62) / 20.0, rel=1e-3)
    assert m["p_core_step_autocorrelation"] == pytest.approx(-1.0)   # each step flips
    assert m["p_core_blocks_std_rel"] < 1e-3        # 160 steps a block, half on each level
    assert m["samples_after_short_steps"] == 1
    assert m["samples_averaged"] == 0.2 * steps     # every step of the last fifth but the short one


def test_step_alternation_statistics_tell_a_flip_from_a_drift():
    """benchmarks/step_alternation.py (docs/validation.md, the kinetic energies read at every
    step): a decaying series with a (-1)^step part of 5 % of its level must read as
    alternating (lag 1 near -1, amplitude 5 %), the same series without it as drift (lag 1 near
    +1, amplitude 0).  The 9-step running mean takes 1/9 of the alternation with it
    (-1 +1 ... over an odd window leaves one sign), so the amplitude reads 5 % (1 - 1/9) and
    the bound is that to 2 %; the shortened last step is left out."""
    mod = load_benchmark("step_alternation")
    steps = np.arange(1, 401)
    dts = np.full(400, 1e-4)
    dts[-1] = 0.3e-4                       # a step shortened to land on the end
    times = np.cumsum(dts)
    base = np.exp(-times / 0.02)
    flip = mod.step_statistics(times, dts, steps, base * (1 + 0.05 * (-1.0) ** steps))
    drift = mod.step_statistics(times, dts, steps, base)
    assert flip["steps"] == drift["steps"] == 200        # the second half less the short step
    assert flip["lag1"] < -0.95 and drift["lag1"] > 0.9, (flip, drift)
    assert flip["alternating"] == pytest.approx(0.05 * (1 - 1 / 9), rel=0.02)
    assert drift["alternating"] < 1e-3
