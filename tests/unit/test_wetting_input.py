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
