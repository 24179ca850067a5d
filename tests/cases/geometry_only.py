"""Test scene: the heat cube's geometry with no physics declared (a fixed time step).

Used to show that an undeclared effect costs nothing: no temperature or material fields are
allocated, no heat kernel runs and no ghost value beyond positions and volumes is exchanged.
"""
from parsph import Box, Scene, materials

PARAMETERS = dict(dx=1.0 / 16, end_time=1e-3)


def build(p):
    unit = materials.Constant("unit", rho=1.0, cp=1.0, k=1.0)
    w = 3 * p.dx
    scene = Scene("geometry_only", physics=[], dx=p.dx, end_time=p.end_time, dt=p.end_time / 10,
                  domain=((-w,) * 3, (1 + w,) * 3))
    cube = Box((0, 0, 0), (1, 1, 1))
    scene.add("body", cube, species="solid", material=unit)
    scene.add("walls", Box((-w,) * 3, (1 + w,) * 3) - cube, species="wall", material=unit)
    return scene
