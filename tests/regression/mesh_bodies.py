#!/usr/bin/env python3
"""Mesh bodies (-body<N>_shape mesh): closed STL surfaces the gas flows around and the particles hit.

(a) Gas in a 3D duct (32 x 16 x 16 cells, 0.2 x 0.1 x 0.1 m, inlet 0.1 m/s, nu = 1e-4 m2/s)
    past a cube of 30 mm: as a box body, and as a mesh of the same cube (each face cut into
    8 triangles, listed in a shuffled order), and as that mesh written in millimetres about
    its corner and put back by -body1_scale 0.001 and -body1_offset. The signed distance of the
    mesh equals the box's (tests/unit/test_mesh_walls.cpp), so the gas's force on each agrees
    to round-off: within 1e-9 of the box's at the end.
(b) The same duct past a sphere of R = 20 mm: as a sphere body, and as an icosphere of 1280
    triangles whose vertices lie on the sphere (its faces' centres sit up to 0.09 mm, 0.45 %
    of R, inside it; it holds 0.9 % less volume). The drag on the mesh within 2 % of the
    sphere's (measured 0.4 % lower), and no gas through it: max |u| at the cell centres well
    inside the mesh below 1e-3 of the inlet speed.
(c) Particles on a mesh body: a sphere dropped onto the top of the cube mesh, at rest and
    rising at 5 cm/s, lands and bounces as on the box body's wall: its height at the end
    within 1e-9 m of the box run's, and the mesh body's monitor column
    (cube_particle_impulse_y) equal to the box's within 1e-9. Held at 400 K (-heat,
    -body1_temperature) with the sphere at 300 K: the heat the mesh body conducts into it
    (wall_heat_cube) equals the box body's within 1e-9.
(d) Refusals, one "tsunagi: error:" line each: an open surface as a body, a mesh body in 2D,
    and a particle that starts inside a mesh body.
"""
import math
import os
import random
import time

import numpy as np

import common
from dem_mesh_walls import write_stl

CUBE = ((0.05, 0.035, 0.035), (0.08, 0.065, 0.065))
DUCT = [("-fluid_grid", "32,16,16"), ("-fluid_extent", "0.2,0.1,0.1"), ("-fluid_density", "1"),
        ("-fluid_viscosity", "1e-4"), ("-fluid_bc_xlo", "inlet"), ("-fluid_bc_xlo_velocity", "0.1,0,0"),
        ("-fluid_bc_xhi", "outlet"), ("-end_time", "0.6"), ("-output_every", "0.6"), ("-monitor_every", "0.1")]


def cube_triangles(lo, hi):
    """The box [lo, hi] as a closed, outward surface: each face a 2 x 2 grid of quads, each
    quad two triangles, in a shuffled order."""
    triangles = []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        for side in (0, 1):
            def point(s, t):
                p = [0.0, 0.0, 0.0]
                p[axis] = hi[axis] if side else lo[axis]
                p[u] = lo[u] + s * (hi[u] - lo[u])
                p[v] = lo[v] + t * (hi[v] - lo[v])
                return tuple(p)
            for i in range(2):
                for j in range(2):
                    a, b, c, d = point(i / 2, j / 2), point((i + 1) / 2, j / 2), point((i + 1) / 2, (j + 1) / 2), \
                        point(i / 2, (j + 1) / 2)
                    # (u, v, axis) right-handed: a b c is outward on the high side.
                    outward = side == 1 if (v - u) % 3 == 1 else side == 0
                    quad = [(a, b, c), (a, c, d)] if outward else [(a, c, b), (a, d, c)]
                    triangles += quad
    random.Random(5).shuffle(triangles)
    return triangles


def icosphere(centre, radius, levels):
    """An icosahedron split `levels` times, its vertices pushed onto the sphere (20 4^levels triangles)."""
    g = (1 + math.sqrt(5)) / 2
    vertices = [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g), (0, -1, -g), (0, 1, -g),
                (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    unit = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in vertices]
    for _ in range(levels):
        middle, split = {}, []

        def mid(i, j):
            key = (min(i, j), max(i, j))
            if key not in middle:
                m = [(unit[i][k] + unit[j][k]) / 2 for k in range(3)]
                n = math.sqrt(sum(c * c for c in m))
                unit.append(tuple(c / n for c in m))
                middle[key] = len(unit) - 1
            return middle[key]
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            split += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = split
    point = [tuple(centre[k] + radius * v[k] for k in range(3)) for v in unit]
    return [(point[a], point[b], point[c]) for a, b, c in faces]


def force(run, name):
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    return np.array([m["%s_force_%s" % (name, c)][-1] for c in "xyz"])


def cubes(args, checks):
    mesh = os.path.join(args.work, "cube.stl")
    write_stl(mesh, cube_triangles(*CUBE), binary=False)
    box = common.run_tsunagi(args.tsunagi, args.work, "duct_box", DUCT + [
        ("-body1_shape", "box"), ("-body1_box", common.csv_list(CUBE[0] + CUBE[1])), ("-body1_name", "cube")])
    meshed = common.run_tsunagi(args.tsunagi, args.work, "duct_cube_mesh", DUCT + [
        ("-body1_shape", "mesh"), ("-body1_file", mesh), ("-body1_name", "cube")])
    # The same cube in millimetres about its own corner, put back by -body1_scale and _offset.
    millimetres = os.path.join(args.work, "cube_mm.stl")
    write_stl(millimetres, [tuple(tuple(1000 * (v[k] - CUBE[0][k]) for k in range(3)) for v in t)
                            for t in cube_triangles(*CUBE)], binary=False)
    scaled = common.run_tsunagi(args.tsunagi, args.work, "duct_cube_mm", DUCT + [
        ("-body1_shape", "mesh"), ("-body1_file", millimetres), ("-body1_scale", "0.001"),
        ("-body1_offset", common.csv_list(CUBE[0])), ("-body1_name", "cube")])
    f_box, f_mesh, f_mm = force(box, "cube"), force(meshed, "cube"), force(scaled, "cube")
    difference = float(np.linalg.norm(f_mesh - f_box) / np.linalg.norm(f_box))
    print("  (a) cube: force on the box body %s N, on the mesh %s N, on the mesh in mm %s N" % (f_box, f_mesh, f_mm))
    checks.at_least("(a) the gas pushes the cube downstream (force_x, N)", float(f_box[0]), 1e-6)
    checks.less("(a) |force(mesh) - force(box)| / |force(box)|", difference, 1e-9)
    checks.less("(a) |force(mesh in mm, scaled and shifted) - force(box)| / |force(box)|",
                float(np.linalg.norm(f_mm - f_box) / np.linalg.norm(f_box)), 1e-9)


def spheres(args, checks):
    centre, radius = (0.07, 0.05, 0.05), 0.02
    mesh = os.path.join(args.work, "sphere.stl")
    write_stl(mesh, icosphere(centre, radius, 3), binary=True)
    sphere = common.run_tsunagi(args.tsunagi, args.work, "duct_sphere", DUCT + [
        ("-body1_shape", "sphere"), ("-body1_centre", common.csv_list(centre)), ("-body1_radius", repr(radius)),
        ("-body1_name", "ball")])
    meshed = common.run_tsunagi(args.tsunagi, args.work, "duct_sphere_mesh", DUCT + [
        ("-body1_shape", "mesh"), ("-body1_file", mesh), ("-body1_name", "ball")])
    f_sphere, f_mesh = force(sphere, "ball"), force(meshed, "ball")
    fields = common.load_last_fields(meshed)
    u = np.asarray(fields["velocity"])
    shape = u.shape  # cell centres, (z, y, x, 3) or (x, y, z, 3): the speed's largest inside the sphere
    n = 16
    h = 0.2 / 32
    inside = 0.0
    for index in np.ndindex(*shape[:3]):
        k, j, i = index if shape[0] == n else index[::-1]
        x = ((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h)
        if math.dist(x, centre) < radius * 0.9:  # well inside the facets
            inside = max(inside, float(np.linalg.norm(u[index])))
    print("  (b) sphere: drag on the sphere body %.6g N, on the icosphere %.6g N; max |u| inside the mesh %.3g m/s" %
          (f_sphere[0], f_mesh[0], inside))
    checks.less("(b) |drag(icosphere) / drag(sphere) - 1|", abs(f_mesh[0] / f_sphere[0] - 1), 0.02)
    checks.less("(b) max |u| inside the icosphere / inlet speed", inside / 0.1, 1e-3)


def particles(args, checks):
    mesh = os.path.join(args.work, "cube.stl")  # written by cubes()
    path = os.path.join(args.work, "drop.csv")
    common.write_particle_file(path, [(0.066, 0.08, 0.052, 0.004)])
    base = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,0.2,0.1,0.1"), ("-dem_young", "1e7"), ("-dem_restitution", "0.5"),
            ("-dem_friction", "0.3"), ("-end_time", "0.2"), ("-output_every", "0.2"), ("-monitor_every", "0.05")]
    held = [("-heat", None), ("-body1_temperature", "400"), ("-dem_heat_capacity", "10"),
            ("-dem_conductivity", "1"), ("-dem_initial_temperature", "300")]
    for motion, moving in (("at rest", []), ("rising", [("-body1_velocity", "0,0.05,0")]), ("held at 400 K", held)):
        runs = {}
        for kind, extra in (("box", [("-body1_shape", "box"), ("-body1_box", common.csv_list(CUBE[0] + CUBE[1]))]),
                            ("mesh", [("-body1_shape", "mesh"), ("-body1_file", mesh)])):
            name = "drop_on_%s_%s" % (kind, motion.replace(" ", "_"))
            run = common.run_tsunagi(args.tsunagi, args.work, name, base + extra + moving + [("-body1_name", "cube")])
            m = common.read_csv(os.path.join(run, "monitor.csv"))
            runs[kind] = (float(common.last_particles(run, ("position",))["position"][0][1]),
                          float(m["cube_particle_impulse_y"][-1]), float(m["wall_heat_cube"][-1]) if held == moving else 0)
        (y_box, j_box, q_box), (y_mesh, j_mesh, q_mesh) = runs["box"], runs["mesh"]
        if moving == held:
            print("  (c) held at 400 K: heat into the sphere from the box body %.6g J, from the mesh %.6g J" %
                  (q_box, q_mesh))
            checks.at_least("(c) held body: it heats the sphere (J)", q_mesh, 1e-6)
            checks.less("(c) held body: |heat(mesh) / heat(box) - 1|", abs(q_mesh / q_box - 1), 1e-9)
        print("  (c) drop, body %s: ends at y = %.9f m on the box body, %.9f m on the mesh; impulse on them %.6g, "
              "%.6g N s" % (motion, y_box, y_mesh, j_box, j_mesh))
        top = CUBE[1][1] + (0.05 * 0.2 if motion == "rising" else 0.0)
        checks.less("(c) body %s: the sphere rests on the top (|y - (top + r)|, m)" % motion,
                    abs(y_mesh - (top + 0.004)), 1e-5)
        checks.less("(c) body %s: |y(mesh) - y(box)| (m)" % motion, abs(y_mesh - y_box), 1e-9)
        checks.less("(c) body %s: |impulse(mesh) / impulse(box) - 1|" % motion, abs(j_mesh / j_box - 1), 1e-9)


def refusals(args, checks):
    cube = os.path.join(args.work, "cube.stl")
    lidless = os.path.join(args.work, "lidless.stl")
    write_stl(lidless, [t for t in cube_triangles(*CUBE) if not all(abs(v[1] - CUBE[1][1]) < 1e-12 for v in t)],
              binary=True)
    common.write_particle_file(os.path.join(args.work, "inside.csv"), [(0.065, 0.05, 0.05, 0.004)])
    cases = [
        ("open surface", DUCT + [("-body1_shape", "mesh"), ("-body1_file", lidless)], "not closed"),
        ("2D", [("-fluid_grid", "16,16"), ("-body1_shape", "mesh"), ("-body1_file", cube)], "this scene is 2D"),
        ("a particle inside", [("-particles", None), ("-dem_domain", "0,0,0,0.2,0.1,0.1"), ("-dem_source", "file"),
                               ("-dem_source_file", os.path.join(args.work, "inside.csv")),
                               ("-body1_shape", "mesh"), ("-body1_file", cube)], "is inside body 'body1'"),
    ]
    for name, options, words in cases:
        ok = common.refused_in_one_line(args.tsunagi, args.work, "refused_" + name.replace(" ", "_"), options, words)
        checks.at_least("(d) refused in one line: %s" % name, 1.0 if ok else 0.0, 1)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    os.makedirs(args.work, exist_ok=True)
    checks = common.Checks()
    cubes(args, checks)
    spheres(args, checks)
    particles(args, checks)
    refusals(args, checks)
    return checks.finish("Mesh bodies: cube and sphere in a duct, particles on a mesh body", started)


if __name__ == "__main__":
    common.main_wrapper(main)
