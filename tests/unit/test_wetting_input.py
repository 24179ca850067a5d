"""Bad input to ``wetting``: stopped before the first step with a message that names it."""
import pytest
from mpi4py import MPI

from parsph import Box, Scene, materials
from parsph.api import prepare_case
from parsph.errors import InputError
from parsph.simulation import Prepared
from tests.helpers import ROOT

SESSILE = ROOT / "cases" / "validation" / "sessile_drop.py"


@pytest.mark.parametrize("key, value", [
    ("contact_angle", 0.0), ("contact_angle", 180.0), ("contact_angle", -5.0),
    ("contact_angle", 200.0), ("contact_angle", float("nan")),
    ("contact_angle_solid", 0.0), ("contact_angle_solid", 190.0),
])
def test_contact_angle_out_of_range(key, value):
    with pytest.raises(InputError) as err:
        prepare_case(SESSILE, MPI.COMM_SELF, sets={"r0_over_dx": 3.0, key: value})
    assert key in str(err.value)


def _scene(physics, **kw):
    liquid = materials.Constant("liquid", rho=1000.0, eta=0.05, sigma=0.01)
    wall = materials.Constant("wall", rho=1000.0, eta=0.05, sigma=0.01)
    s = Scene("w", physics=physics, dx=1e-4, h_over_dx=1.2, end_time=1e-3,
              domain=((0, 0, -3e-4), (1e-3, 1e-3, 1e-3)), **kw)
    s.add("l", Box((0, 0, 0), (4e-4, 4e-4, 4e-4)), species="liquid", material=liquid)
    s.add("w", Box((0, 0, -3e-4), (1e-3, 1e-3, 0.0)), species="wall", material=wall)
    return s


def test_wetting_needs_csf():
    with pytest.raises(InputError, match="wetting needs csf"):
        Prepared(_scene(["flow", "wetting"], contact_angle=60.0), {}, "x.py")
    with pytest.raises(InputError, match="wetting needs csf"):
        Prepared(_scene(["flow", "young_laplace", "wetting"], contact_angle=60.0), {}, "x.py")


def test_wetting_needs_a_contact_angle():
    with pytest.raises(InputError, match="contact_angle"):
        Prepared(_scene(["flow", "csf", "wetting"]), {}, "x.py")


def test_good_wetting_scene_is_accepted():
    prep = Prepared(_scene(["flow", "csf", "wetting"], contact_angle=60.0,
                           contact_angle_solid=65.0), {}, "x.py")
    csf = next(t for t in prep.terms if t.name == "csf")
    wet = next(t for t in prep.terms if t.name == "wetting")
    assert csf.wetting is wet and wet.theta == 60.0 and wet.theta_s == 65.0
    prep = Prepared(_scene(["flow", "csf", "wetting"], contact_angle=150.0), {}, "x.py")
    wet = next(t for t in prep.terms if t.name == "wetting")
    assert not wet.wetting_branch


def test_bad_nonwetting_normals():
    with pytest.raises(InputError, match="nonwetting_normals"):
        prepare_case(SESSILE, MPI.COMM_SELF, sets={"r0_over_dx": 3.0, "contact_angle": 120.0,
                                                   "nonwetting_normals": "wall"})


def test_nonwetting_normals_from_all_neighbours_leave_the_base_alone(tmp_path):
    """Non-wetting branch, one step of the 120-degree drop at r0/dx = 8: with the thesis's
    liquid-only normals (6.47) the drop's bottom layer within 0.5 r0 = 4 dx of the axis has kept
    normals pointing down, into the wall or turned to Eq. 6.49's angle (the
    base is a free surface to the CSF);
    with ``nonwetting_normals="all"`` the wall's particles fill the sum and every one of them is
    dropped by epsilon_n (measured: the first kept one of the bottom layer is 4.7 dx from the
    axis, 3.3 dx inside the rim, where the gas outside enters the kernel's 5 dx).  The free
    surface above keeps its normals either way: the top layer's are kept and point up."""
    import numpy as np

    from parsph.simulation import Simulation

    kept = {}
    for mode in ("liquid", "all"):
        prep = prepare_case(SESSILE, MPI.COMM_SELF, sets={"r0_over_dx": 8.0,
                                                          "contact_angle": 120.0,
                                                          "nonwetting_normals": mode},
                            max_steps=1)
        sim = Simulation(prep, MPI.COMM_SELF, str(tmp_path / mode), quiet=True)
        sim.run()
        p = sim.particles
        liq = p.owned("species") == 0
        x, nhat, nmag = p.owned("x")[liq], p.owned("n_hat")[liq], p.owned("n_mag")[liq]
        dx = prep.scene.dx
        r0 = 8.0 * dx
        z0 = x[:, 2].min()
        base = (x[:, 2] < z0 + 0.5 * dx) & (np.hypot(x[:, 0], x[:, 1]) < 0.5 * r0)
        top = x[:, 2] > x[:, 2].max() - 0.5 * dx
        assert base.sum() >= 20 and top.sum() >= 1
        kept[mode] = (int((nmag[base] > 0).sum()), int(base.sum()))
        assert np.all(nmag[top] > 0) and np.all(nhat[top, 2] > 0.9), mode
        if mode == "liquid":
            # into the wall, or, on the first layer (f = 0 in 6.48), Eq. 6.49's n_inf =
            # t sin(120) + n^sf cos(120) with t the base's radial tilt: z = -0.5
            assert np.all(nhat[base][nmag[base] > 0, 2] < -0.45)
    assert kept["liquid"][0] == kept["liquid"][1], kept   # every base particle is "surface"
    assert kept["all"][0] == 0, kept


@pytest.mark.parametrize("key, value", [("surface", "wetting"), ("measure", "volume"),
                                        ("initial_shape", "cube")])
def test_bad_sessile_settings(key, value):
    with pytest.raises(InputError, match=key):
        prepare_case(SESSILE, MPI.COMM_SELF, sets={"r0_over_dx": 3.0, key: value})


def test_sessile_cap_and_pair_forces():
    """The equilibrium cap holds the hemisphere's volume (6.65: the particle counts differ by
    the lattice's staircase, measured 448 and 460 against 456 for 45 and 135 degrees at
    r0/dx = 6, 3,640 against 3,604 at 12; the bound is 5 %), and ``surface="pairwise_tension"``
    declares the pair forces instead of csf + wetting (the angle then comes from s_ls/s_ll)."""
    import numpy as np

    def liquid(**sets):
        prep = prepare_case(SESSILE, MPI.COMM_SELF, sets=dict(r0_over_dx=6.0, **sets))
        return prep, int(np.sum(prep.generated["species"] == 0))

    _, hemi = liquid(contact_angle=45.0)
    for angle in (45.0, 135.0):
        _, cap = liquid(contact_angle=angle, initial_shape="cap")
        assert abs(cap - hemi) < 0.05 * hemi, (angle, cap, hemi)
    prep, _ = liquid(contact_angle=120.0, surface="pairwise_tension")
    assert list(prep.scene.physics) == ["flow", "pairwise_tension"]
    pair = next(t for t in prep.terms if t.name == "pairwise_tension")
    assert pair.s_ls == pytest.approx(0.25 * pair.s_ll)      # (1 + cos 120) / 2


def test_bad_solid_normals():
    with pytest.raises(InputError, match="solid_normals"):
        prepare_case(SESSILE, MPI.COMM_SELF, sets={"r0_over_dx": 3.0, "contact_angle": 60.0,
                                                   "solid_normals": "wall"})
