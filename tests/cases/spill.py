"""Test scene (particles leaving the domain): liquid runs off the end of a plate and falls.

A block of liquid (0.3 x 0.25 x 0.3 m) stands at the end of a plate 1 m long, periodic across
(y), and is pushed towards the plate's end at ``push`` m/s.  There are no side walls: the
liquid spills over the edge at x = 1 m and falls under gravity out of the declared domain.
Particles farther than ``escape_distance`` (default r_max) beyond the domain are removed by
the decomposition (docs/decomposition.md); with ``escape_distance = math.inf`` they keep
falling, and the free fall sets the CFL step.
"""
import math

from parsph import Box, Scene, materials

PARAMETERS = dict(dx=0.05, h_over_dx=1.2, rho=1000.0, eta=1.0, end_time=0.5, cfl=0.25,
                  push=1.0, escape_distance=None)


def build(p):
    dx = p.dx
    t = math.ceil(2.0 * p.h_over_dx - 1e-9) * dx      # r_max, whole layers
    Lx, Ly, Lz = 1.0, 5 * dx, 0.6
    liquid = materials.Constant("water-like", rho=p.rho, eta=p.eta)
    wall = materials.Constant("wall", rho=p.rho, eta=p.eta)
    scene = Scene("spill", physics=["flow"], dx=dx, h_over_dx=p.h_over_dx, cfl=p.cfl,
                  end_time=p.end_time, output_every=p.end_time / 2, gravity=(0, 0, -9.81),
                  domain=((0.0, 0.0, -t), (Lx, Ly, Lz)), periodic=(1,),
                  escape_distance=p.escape_distance)
    scene.add("water", Box((Lx - 0.3, 0, 0), (Lx, Ly, 0.3)), species="liquid", material=liquid,
              u=(p.push, 0.0, 0.0))
    scene.add("plate", Box((0, 0, -t), (Lx, Ly, 0)), species="wall", material=wall)

    def report(run):
        x = run.x("liquid")
        return {"metrics": {"liquid_particles": run.count("liquid"),
                            "min_z": run.min(x[:, 2].min() if len(x) else math.inf),
                            "max_x": run.max(x[:, 0].max() if len(x) else -math.inf)}}

    scene.report = report
    return scene
