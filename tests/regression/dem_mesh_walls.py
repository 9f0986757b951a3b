#!/usr/bin/env python3
"""Mesh walls (-dem_wall_mesh<N>_*, STL triangles): inclines, shared edges, a drum, ranks.

Glass spheres (E = 48 GPa, nu = 0.2, rho = 2800 kg/m3, Hertz-Mindlin) unless stated.
1. Incline (binary STL: a strip of 18 triangles, cut by cross edges and diagonals that the
   sphere rolls over), a sphere released at rest on it, mu = 0.3 (as the plane wall test of
   dem_walls.py): at 20 deg it rolls, a = (5/7) g sin t; at 50 deg it slides,
   a = g (sin t - mu cos t). The acceleration from the velocities at 0.2 s and 0.4 s within
   0.5 %, and one contact at every monitor row (never two across a shared edge). At 20 deg
   the same sphere on a plane wall: the velocities at 0.4 s within 1e-6 (measured 2e-7, from
   the binary STL's float32 vertices; 1.2e-5 with the friction spring restarted at each edge
   instead of handed over to the next triangle).
2. Shared edges and a vertex (ASCII STL: a floor fanned into 8 triangles about its centre),
   frictionless (-dem_contact_tangential none), e = 0.5: two spheres resting on it slide at
   1 m/s, one exactly along an edge of the fan and through the shared vertex of all eight,
   the other across five of its edges. At every monitor row (every 20 us, a quarter of the
   contact's period of oscillation) two contacts, and the largest overlap within 1 % of the
   Hertz overlap of the weight, delta = (3 m g / (4 E* sqrt(r)))^(2/3): an edge counted twice
   would carry the weight on two springs (0.63 delta each), and a dropped one would let it fall.
3. A ball in an STL drum (the mantle of R = 20 mm in 512 facets along z, a box periodic
   along z), the cases of dem_cylinder.py with the cylinder wall's tolerances: fixed, the
   period of rolling to and fro 4 K(sin(theta0/2)) sqrt(7 (R - r) / (5 g)) within 1 %; the
   mesh turning at 2 rad/s (-dem_wall_mesh1_omega) with the ball spinning at omega R / r at
   its bottom: after 0.5 s within 1e-3 r of the bottom and spinning at omega R / r within
   1e-3 (the facets' sag, R (1 - cos(pi/512)) = 0.4 um, is 4e-4 r).
4. A conveyor: a flat mesh floor moving at 0.1 m/s along x (-dem_wall_mesh1_velocity), a
   sphere put on it at rest: friction drives it to rolling without slip, v = (2/7) V (the
   spin's share of the momentum the belt gives, I = 2/5 m r^2); the mean over 0.05-0.2 s
   within 5e-3 (as the body belt of bodies.py: the elastic contact leaves an oscillation of
   about 0.2 % about it).
5. 1 and 2 ranks: 96 spheres poured into a V-shaped STL trough (16 x 16 triangles on each
   side) for 0.08 s (16000 steps: they land at about 0.05 s) cut across the trough (-dem_processors 2,1,1): positions
   (relative to d) and velocities (relative to the largest) within 1e-9 of the 1-rank run,
   and the mesh's impulse within 1e-9 of the 1-rank run's.
6. Heat: a sphere (300 K) resting on a flat mesh floor held at 400 K
   (-dem_wall_temperatures mesh1:400) against the same sphere on the box's floor (ylo:400):
   the same contact, so its temperature after 0.05 s and the wall heat (wall_heat_mesh1,
   wall_heat_ylo) agree within 1e-9; the particles' enthalpy gain equals the wall heat (1e-8).
7. Refusals, each one "tsunagi: error:" line naming the problem (on 2 ranks for a bad file,
   read on rank 0): a missing file, a text file that is not STL, a truncated ASCII STL, a
   mesh in a 2D scene, -dem_wall_mesh2_* without mesh 1, options of a mesh without its file,
   a rotation axis of 0,0,0, a particle overlapping a triangle, and a thermal patch on a mesh
   (-heat_patch1_wall mesh1: patches are for planes, boxes and cylinders).
"""
import math
import os
import struct
import time

import h5py
import numpy as np

import common
from dem_cylinder import elliptic_k

G = 9.81
GLASS = [("-dem_young", "4.8e10"), ("-dem_poisson", "0.2"), ("-dem_density", "2800")]


def write_stl(path, triangles, binary):
    """An STL file of `triangles` (three (x, y, z) each), binary or ASCII."""
    if binary:
        with open(path, "wb") as f:
            f.write(b"test mesh".ljust(80, b" "))
            f.write(struct.pack("<I", len(triangles)))
            for t in triangles:
                f.write(struct.pack("<12fH", 0, 0, 0, *[c for v in t for c in v], 0))
        return
    with open(path, "w") as f:
        f.write("solid test\n")
        for t in triangles:
            f.write(" facet normal 0 0 0\n  outer loop\n")
            for v in t:
                f.write("   vertex %.17g %.17g %.17g\n" % tuple(v))
            f.write("  endloop\n endfacet\n")
        f.write("endsolid test\n")


def grid_triangles(origin, u, v, nu, nv):
    """A parallelogram origin + s u + t v (s, t in [0, 1]) in nu x nv cells, each cut in two
    by a diagonal that alternates."""
    def point(i, j):
        return tuple(origin[k] + i / nu * u[k] + j / nv * v[k] for k in range(3))
    triangles = []
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)
            triangles += [(a, b, c), (a, c, d)] if (i + j) % 2 else [(a, b, d), (b, c, d)]
    return triangles


def write_particles(path, rows):
    common.write_particle_file(path, rows, "x,y,z,r,vx,vy,vz,wx,wy,wz")


def particle(run_dir, index):
    with h5py.File(os.path.join(run_dir, "particles_%06d.h5" % index), "r") as f:
        return {k: np.array(f[k])[0] for k in ("position", "velocity", "angular_velocity")}


def inclines(args, checks):
    radius, mu = 0.005, 0.3
    for degrees in (20, 50):
        t = math.radians(degrees)
        n = (math.sin(t), math.cos(t), 0.0)
        down = (math.cos(t), -math.sin(t), 0.0)
        mesh = os.path.join(args.work, "incline%d.stl" % degrees)
        start = [-0.45 * down[k] - 0.05 * (k == 2) for k in range(3)]
        write_stl(mesh, grid_triangles(start, [0.9 * c for c in down], (0, 0, 0.1), 9, 1), binary=True)
        path = os.path.join(args.work, "incline%d.csv" % degrees)
        s0 = -0.4  # crosses cells and diagonals on its way down
        write_particles(path, [(s0 * down[0] + radius * n[0], s0 * down[1] + radius * n[1], 0.013, radius,
                                0, 0, 0, 0, 0, 0)])
        run = common.run_tsunagi(args.tsunagi, args.work, "incline%d" % degrees, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "-0.5,-0.5,-0.05,0.5,0.5,0.05"), ("-dem_wall_mesh1_file", mesh),
            ("-dem_friction", repr(mu)), ("-dem_restitution", "0.5"), ("-end_time", "0.4"), ("-output_every", "0.2"),
            ("-monitor_every", "0.001")] + GLASS, timeout=300)
        p1, p2 = particle(run, 1), particle(run, 2)
        a = (p2["velocity"] @ np.array(down) - p1["velocity"] @ np.array(down)) / 0.2
        travelled = (p2["position"] - p1["position"]) @ np.array(down)
        if degrees == 20:
            expected, regime = 5.0 / 7.0 * G * math.sin(t), "rolls"
        else:
            expected, regime = G * (math.sin(t) - mu * math.cos(t)), "slides"
        if degrees == 20:  # the same sphere on a plane wall (dem_walls.py's case)
            plane = common.run_tsunagi(args.tsunagi, args.work, "plane%d" % degrees, [
                ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
                ("-dem_domain", "-0.5,-0.5,-0.05,0.5,0.5,0.05"), ("-dem_wall_planes", "0,0,0,%r,%r,0" % n[:2]),
                ("-dem_friction", repr(mu)), ("-dem_restitution", "0.5"), ("-end_time", "0.4"),
                ("-output_every", "0.2")] + GLASS, timeout=300)
            v_plane, v_mesh = particle(plane, 2)["velocity"], p2["velocity"]
            difference = float(np.linalg.norm(v_mesh - v_plane) / np.linalg.norm(v_plane))
            print("  STL incline 20 deg: |v(mesh) - v(plane)| / |v(plane)| at 0.4 s = %.3g" % difference)
            checks.less("STL incline 20 deg: |v(mesh) - v(plane wall)| / |v| at 0.4 s", difference, 1e-6)
        contacts = common.read_csv(os.path.join(run, "monitor.csv"))["contacts"][1:]
        print("  STL incline %d deg: a = %.5f m/s^2, theory %.5f; %.3f m over the edges; contacts %s" %
              (degrees, a, expected, travelled, sorted(set(int(c) for c in contacts))))
        checks.less("STL incline %d deg (%s): |a / theory - 1|" % (degrees, regime), abs(a / expected - 1), 0.005)
        checks.less("STL incline %d deg: monitor rows without exactly one contact" % degrees,
                    float(np.sum(np.array(contacts) != 1)), 0.5)


def shared_edges(args, checks):
    radius = 0.005
    corners = [(0.3 * math.cos(k * math.pi / 4), 0.0, 0.3 * math.sin(k * math.pi / 4)) for k in range(8)]
    fan = [((0.0, 0.0, 0.0), corners[k], corners[(k + 1) % 8]) for k in range(8)]
    mesh = os.path.join(args.work, "fan.stl")
    write_stl(mesh, fan, binary=False)
    mass = 2800 * 4 / 3 * math.pi * radius ** 3
    e_star = 4.8e10 / (1 - 0.2 ** 2)
    delta = (3 * mass * G / (4 * e_star * math.sqrt(radius))) ** (2 / 3)
    path = os.path.join(args.work, "fan.csv")
    y = radius - delta
    # Along the fan's edge on the x axis through the centre; and along z = 0.05 across edges.
    write_particles(path, [(-0.2, y, 0.0, radius, 1, 0, 0, 0, 0, 0), (-0.2, y, 0.05, radius, 1, 0, 0, 0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "fan", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "-0.31,-0.05,-0.31,0.31,0.05,0.31"), ("-dem_wall_mesh1_file", mesh),
        ("-dem_source_overlap", "1e-4"), ("-dem_contact_tangential", "none"), ("-dem_restitution", "0.5"),
        ("-end_time", "0.4"),
        ("-output_every", "0.4"), ("-monitor_every", "2e-5")] + GLASS, timeout=300)
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    contacts, overlap = np.array(m["contacts"][1:]), np.array(m["max_overlap"][1:]) * radius
    final = common.last_particles(run, ("position", "id"))["position"]
    print("  fan: contacts %s over %d rows; largest overlap %.5g..%.5g m (Hertz %.5g m); ends at x = %s" %
          (sorted(set(int(c) for c in contacts)), len(contacts), overlap.min(), overlap.max(), delta,
           np.round(final[:, 0], 4)))
    checks.less("fan: monitor rows without exactly two contacts", float(np.sum(contacts != 2)), 0.5)
    checks.less("fan: max |largest overlap / Hertz overlap of the weight - 1|", float(np.abs(overlap / delta - 1).max()),
                0.01)
    checks.at_least("fan: both spheres crossed the centre line (x > 0.1 m at the end)", float(final[:, 0].min()), 0.1)


def write_drum(path, centre, radius, segments, z0, z1):
    """A drum's mantle about the z axis through `centre`, `segments` facets of two triangles
    from z0 to z1, as a binary STL file."""
    ring = [(centre[0] + radius * math.cos(2 * math.pi * k / segments),
             centre[1] + radius * math.sin(2 * math.pi * k / segments)) for k in range(segments)]
    mantle = []
    for k in range(segments):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % segments]
        a, b, c, d = (x0, y0, z0), (x1, y1, z0), (x1, y1, z1), (x0, y0, z1)
        mantle += [(a, b, c), (a, c, d)]
    write_stl(path, mantle, binary=True)


def drum(args, checks):
    r_drum, r_ball, centre, segments = 0.02, 0.001, (0.025, 0.025), 512
    mesh = os.path.join(args.work, "drum.stl")
    write_drum(mesh, centre, r_drum, segments, -0.005, 0.015)
    material = [("-dem_density", "2500"), ("-dem_young", "1e7"), ("-dem_poisson", "0.3"),
                ("-dem_restitution", "0.5"), ("-dem_friction", "0.5"), ("-gravity", "0,-9.81,0")]

    def run_ball(name, x, spin, omega, end, monitor_every):
        path = os.path.join(args.work, name + ".csv")
        write_particles(path, [(x[0], x[1], 0.005, r_ball, 0, 0, 0, 0, 0, spin)])
        return common.run_tsunagi(args.tsunagi, args.work, name, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,0.05,0.05,0.01"), ("-dem_periodic", "z"), ("-dem_wall_mesh1_file", mesh),
            ("-dem_wall_mesh1_omega", repr(omega)), ("-dem_source_overlap", "1e-3"), ("-dem_wall_mesh1_axis_point", "%r,%r,0" % centre),
            ("-end_time", repr(end)), ("-monitor_every", repr(monitor_every)), ("-output_every", repr(end))]
            + material, timeout=300)

    theta0, arm = 0.1, r_drum - r_ball
    period = 4 * elliptic_k(math.sin(theta0 / 2)) / math.sqrt(5 * G / (7 * arm))
    run = run_ball("drum_fixed", (centre[0] + arm * math.sin(theta0), centre[1] - arm * math.cos(theta0)), 0, 0,
                   3.2 * period, period / 400)
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    ke, t = m["kinetic_energy"], m["time"]
    minima = [t[i] for i in range(1, len(ke) - 1) if ke[i] < ke[i - 1] and ke[i] <= ke[i + 1] and
              ke[i] < 0.2 * max(ke) and t[i] > 0.2 * period]
    measured = 2 * (minima[-1] - minima[0]) / (len(minima) - 1)
    print("  STL drum: period %.5f s from %d turning points, pendulum %.5f s" % (measured, len(minima), period))
    checks.at_least("STL drum, fixed: turning points seen", len(minima), 4)
    checks.less("STL drum, fixed: |period / pendulum - 1|", abs(measured / period - 1), 0.01)
    omega = 2.0
    spin = omega * r_drum / r_ball
    run = run_ball("drum_turning", (centre[0], centre[1] - arm), spin, omega, 0.5, 0.01)
    p = common.last_particles(run, ("position", "angular_velocity"))
    x, w = p["position"][0], p["angular_velocity"][0]
    drift = math.hypot(x[0] - centre[0], x[1] - (centre[1] - arm))
    print("  STL drum turning: the ball %.3g m from the bottom, spin %.6g rad/s (omega R / r = %.6g)" %
          (drift, w[2], spin))
    checks.less("STL drum, turning: distance from the bottom / r", drift / r_ball, 1e-3)
    checks.less("STL drum, turning: |spin / (omega R / r) - 1|", abs(w[2] / spin - 1), 1e-3)


def conveyor(args, checks):
    radius, speed = 0.005, 0.1
    mesh = os.path.join(args.work, "belt.stl")
    write_stl(mesh, grid_triangles((-0.5, 0.0, -0.05), (1.0, 0, 0), (0, 0, 0.1), 10, 1), binary=True)
    path = os.path.join(args.work, "belt.csv")
    mass = 2800 * 4 / 3 * math.pi * radius ** 3
    delta = (3 * mass * G / (4 * 4.8e10 / (1 - 0.04) * math.sqrt(radius))) ** (2 / 3)
    write_particles(path, [(0.0, radius - delta, 0.0, radius, 0, 0, 0, 0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "belt", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "-0.5,-0.05,-0.05,0.5,0.05,0.05"), ("-dem_wall_mesh1_file", mesh),
        ("-dem_wall_mesh1_velocity", "%r,0,0" % speed), ("-dem_source_overlap", "1e-4"), ("-dem_friction", "0.3"), ("-dem_restitution", "0.5"),
        ("-end_time", "0.2"), ("-output_every", "0.01")] + GLASS, timeout=300)
    rolling = []
    for f in common.field_files(run, "particles")[5:]:  # from 0.05 s: it sticks at (2/7) V / (mu g) = 10 ms
        with h5py.File(f, "r") as h:
            rolling.append(float(np.array(h["velocity"])[0][0]))
    mean = float(np.mean(rolling))
    print("  conveyor: v = %.6g m/s (mean of %d outputs, %.4g..%.4g), (2/7) V = %.6g m/s" %
          (mean, len(rolling), min(rolling), max(rolling), 2 / 7 * speed))
    checks.less("conveyor: |mean rolling v / ((2/7) V) - 1|", abs(mean / (2 / 7 * speed) - 1), 5e-3)


def ranks(args, checks):
    d, half = 0.002, 0.02
    sides = grid_triangles((-half, 0.0, 0.0), (half, -half, 0), (0, 0, 0.02), 16, 16) + \
        grid_triangles((0.0, -half, 0.0), (half, half, 0), (0, 0, 0.02), 16, 16)
    mesh = os.path.join(args.work, "trough.stl")
    write_stl(mesh, sides, binary=True)
    rng = np.random.default_rng(7)
    rows = []
    for i in range(8):
        for j in range(4):
            for k in range(3):
                x = -0.0084 + i * 0.0024 + rng.uniform(-2e-4, 2e-4)
                rows.append((x, 0.002 + j * 0.0024, 0.004 + k * 0.006, 0.5 * d, *rng.uniform(-0.3, 0.3, 3), 0, 0, 0))
    path = os.path.join(args.work, "trough.csv")
    write_particles(path, rows)
    options = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
               ("-dem_domain", "-0.02,-0.02,0,0.02,0.02,0.02"), ("-dem_periodic", "z"),
               ("-dem_wall_mesh1_file", mesh), ("-dem_young", "5e6"), ("-dem_poisson", "0.45"),
               ("-dem_restitution", "0.7"), ("-dem_friction", "0.3"), ("-dt", "5e-6"), ("-end_time", "0.08"),
               ("-output_every", "0.08")]
    one = common.run_tsunagi(args.tsunagi, args.work, "trough_np1", options)
    two = common.run_tsunagi(args.tsunagi, args.work, "trough_np2", options + [("-dem_processors", "2,1,1")],
                             ranks=2)

    def state(run):
        with h5py.File(common.field_files(run, "particles")[-1], "r") as f:
            order = np.argsort(np.array(f["id"]))
            return {k: np.array(f[k])[order] for k in ("position", "velocity", "rank")}

    a, b = state(one), state(two)
    m1, m2 = (common.read_csv(os.path.join(r, "monitor.csv")) for r in (one, two))
    impulse = np.array([m1["mesh1_impulse_%s" % c][-1] for c in "xyz"])
    other = np.array([m2["mesh1_impulse_%s" % c][-1] for c in "xyz"])
    dx = np.abs(a["position"] - b["position"])
    dx[:, 2] = np.minimum(dx[:, 2], 0.02 - dx[:, 2])
    print("  trough: impulse on the mesh %s N s (weight x t = %.4g); both ranks hold particles: %s" %
          (impulse, len(rows) * 2500 * math.pi / 6 * d ** 3 * G * 0.08, sorted(set(b["rank"].astype(int)))))
    checks.less("trough, 2 ranks: max position difference / d", float(dx.max() / d), 1e-9)
    checks.less("trough, 2 ranks: max velocity difference / max |v|",
                float(np.abs(a["velocity"] - b["velocity"]).max() / np.abs(a["velocity"]).max()), 1e-9)
    checks.less("trough, 2 ranks: |mesh impulse difference| / |impulse|",
                float(np.linalg.norm(impulse - other) / np.linalg.norm(impulse)), 1e-9)
    checks.at_least("trough, 2 ranks: particles on rank 1", float(np.sum(b["rank"] == 1)), 1)
    weight = len(rows) * 2500 * math.pi / 6 * d ** 3 * G
    checks.at_least("trough: the mesh has stopped the fall (impulse_y / (weight x 0.03 s))",
                    float(-impulse[1] / (weight * 0.03)), 1)


def heat(args, checks):
    radius = 0.005
    mesh = os.path.join(args.work, "hot_floor.stl")
    write_stl(mesh, grid_triangles((-0.05, 0.0, -0.05), (0.1, 0, 0), (0, 0, 0.1), 4, 4), binary=True)
    mass = 2800 * 4 / 3 * math.pi * radius ** 3
    delta = (3 * mass * G / (4 * 4.8e10 / (1 - 0.04) * math.sqrt(radius))) ** (2 / 3)
    thermal = [("-particles", None), ("-heat", None), ("-dem_source", "file"), ("-dem_heat_capacity", "10"),
               ("-dem_conductivity", "1"), ("-dem_initial_temperature", "300"), ("-dem_source_overlap", "1e-4"),
               ("-end_time", "0.05"), ("-output_every", "0.05"), ("-monitor_every", "0.01")] + GLASS
    results = {}
    for name, floor, extra in (("mesh", 0.0, [("-dem_domain", "-0.05,-0.05,-0.05,0.05,0.05,0.05"),
                                               ("-dem_wall_mesh1_file", mesh),
                                               ("-dem_wall_temperatures", "mesh1:400")]),
                               ("box floor", -0.05, [("-dem_domain", "-0.05,-0.05,-0.05,0.05,0.05,0.05"),
                                                     ("-dem_wall_temperatures", "ylo:400")])):
        path = os.path.join(args.work, "hot_%s.csv" % name.replace(" ", "_"))
        write_particles(path, [(0.0013, floor + radius - delta, 0.0021, radius, 0, 0, 0, 0, 0, 0)])
        run = common.run_tsunagi(args.tsunagi, args.work, "hot_" + name.replace(" ", "_"),
                                 thermal + extra + [("-dem_source_file", path)])
        m = common.read_csv(os.path.join(run, "monitor.csv"))
        wall = "wall_heat_mesh1" if name == "mesh" else "wall_heat_ylo"
        results[name] = (common.last_particles(run, ("temperature",))["temperature"][0], m[wall][-1],
                         m["particle_enthalpy"][-1] - m["particle_enthalpy"][0])
    (t_mesh, q_mesh, h_mesh), (t_box, q_box, _) = results["mesh"], results["box floor"]
    print("  heat: on the mesh %.9g K, %.6g J; on the box floor %.9g K, %.6g J" % (t_mesh, q_mesh, t_box, q_box))
    checks.at_least("heat: the mesh warmed the sphere (K)", t_mesh - 300, 1e-3)
    checks.less("heat: |T(mesh) - T(box floor)| / (T(box floor) - 300)", abs(t_mesh - t_box) / (t_box - 300), 1e-9)
    checks.less("heat: |wall_heat_mesh1 / wall_heat_ylo - 1|", abs(q_mesh / q_box - 1), 1e-9)
    checks.less("heat: |enthalpy gain / wall_heat_mesh1 - 1|", abs(h_mesh / q_mesh - 1), 1e-8)


def refusals(args, checks):
    mesh = os.path.join(args.work, "incline20.stl")  # written by inclines()
    text = os.path.join(args.work, "not_a_mesh.stl")
    with open(text, "w") as f:
        f.write("a list of parts\n")
    truncated = os.path.join(args.work, "truncated.stl")
    with open(truncated, "w") as f:
        f.write("solid cut\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n")
    overlap = os.path.join(args.work, "on_the_mesh.csv")
    write_particles(overlap, [(0.0, 0.0, 0.0, 0.005, 0, 0, 0, 0, 0, 0)])
    clear = os.path.join(args.work, "clear_of_the_mesh.csv")
    write_particles(clear, [(0.0, 0.3, 0.0, 0.005, 0, 0, 0, 0, 0, 0)])
    base = [("-particles", None), ("-dem_domain", "-0.5,-0.5,-0.05,0.5,0.5,0.05"), ("-end_time", "1e-4"),
            ("-dem_source", "file"), ("-dem_source_file", clear)] + GLASS
    cases = [
        ("missing file", [("-dem_wall_mesh1_file", "/nonexistent/hopper.stl")], "cannot be opened", 2),
        ("not STL", [("-dem_wall_mesh1_file", text)], "neither binary STL", 2),
        ("truncated", [("-dem_wall_mesh1_file", truncated)], "vertex 3 in triangle 1", None),
        ("2D", [("-dem_wall_mesh1_file", mesh), ("-dem_dim", "2")],
         "are 3D surfaces", None),
        ("gap", [("-dem_wall_mesh2_file", mesh)], "-dem_wall_mesh2_* is given but not -dem_wall_mesh1_*", None),
        ("no file", [("-dem_wall_mesh1_scale", "0.001")], "has options but no -dem_wall_mesh1_file", None),
        ("zero axis", [("-dem_wall_mesh1_file", mesh), ("-dem_wall_mesh1_axis", "0,0,0")], "rotation axis", None),
        ("overlap", [("-dem_wall_mesh1_file", mesh), ("-dem_source_file", overlap)],
         "overlaps triangle", None),
        ("patch on a mesh", [("-dem_wall_mesh1_file", mesh), ("-heat", None), ("-heat_patch1_wall", "mesh1"),
                             ("-heat_patch1_temperature", "400")], "heat_patch1_wall", None),
    ]
    for name, extra, words, ranks in cases:
        ok = common.refused_in_one_line(args.tsunagi, args.work, "refused_" + name.replace(" ", "_"), base + extra,
                                        words, ranks)
        checks.at_least("refused in one line: %s" % name, 1.0 if ok else 0.0, 1)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    os.makedirs(args.work, exist_ok=True)
    checks = common.Checks()
    inclines(args, checks)
    shared_edges(args, checks)
    drum(args, checks)
    conveyor(args, checks)
    ranks(args, checks)
    heat(args, checks)
    refusals(args, checks)
    return checks.finish("Mesh walls: STL inclines, edges, drum, conveyor, ranks, heat", started)


if __name__ == "__main__":
    common.main_wrapper(main)
