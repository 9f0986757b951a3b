#!/usr/bin/python3
"""Regression: solid bodies in the gas by volume penalization (fluid/body_penalization.h).

(a) Penalized channel walls: a periodic channel of height 1 between two box bodies whose
    surfaces, at y = 0.26 and 0.74, lie between the grid's faces, driven by a body force f.
    Steady state: plane Poiseuille flow u = f/(2 nu) (y - a)(1 - a - y) between the
    surfaces and u = 0 inside. Checked: the profile within 1 % of U_c on 32 cells; second
    order with the default no_slip mask (the error falls by at least 3 per halving of h,
    16 -> 32 -> 64 cells); the staircase mask, which puts the wall anywhere within a cell of
    the surface, misses by more than 5 %; no flow inside the bodies; the bodies' forces sum
    to the driving force f rho V (the gas inside them is driven too); 2 ranks cut across the
    surfaces give the 1-rank velocities to round-off.
(b) A moving body in a closed box of gas at rest: a square translating at 0.1 m/s for 2 s.
    The gas in its interior (centres more than 1.5 cells inside) moves with it within 1e-3
    of its speed: no flow through it. A body over part of an inlet is refused in one line, on 1
    and 2 ranks (the covered part in the second rank's half).
(c) With particles: a box body is a wall for them as for the gas. 253 spheres of 4 mm poured
    onto a shelf (a box body) in a closed column of gas: after 0.5 s no particle overlaps the
    shelf by more than 5 % of its radius and some rest on it; a sphere body in this 2D scene,
    whose section would be a circle, is refused with particles (the particles see 3D sphere
    bodies: dem_walls.py). Without gas: a shelf across the whole
    box carries 90 settled spheres, the impulse they give it (shelf_particle_impulse_y) growing
    at -N m g within 1e-4 (measured 2e-6) over 0.6-1 s, on 1 and 2 ranks; the same shelf rising
    at 1 cm/s (a moving body's wall) carries them at its speed (mean v_y within 1e-4 of it) and
    their weight, on 1 and 2 ranks. A sphere on a belt (a box body translating at V = 0.5 m/s,
    friction 0.5) slides with mu g, then rolls at 2V/7 (rigid-body theory): its speed over
    0.04-0.15 s within 0.5 % of it on average (the tangential spring rings by +-0.8 %; checks
    labelled (g)).
(d) A held body: a periodic slab of gas at rest between a box body at 350 K (its surface at
    y = 0.26, off the grid) and a wall at 300 K at y = 1. Steady conduction: a linear profile
    from the surface, and the body's heat into the gas k dT / (1 - 0.26) per unit area, both to
    1e-4 on 16 and 32 cells with the no_slip mask (the thermal layer reproduces a linear
    profile exactly); the staircase mask misses by more than 1 %.
(e) The shelf of (c) at 350 K with -heat: the particles touching it and the gas in it are
    heated (wall_heat_shelf > 0, shelf_heat_gas > 0), and the enthalpy of gas and particles
    changes by the boundaries' heat plus the shelf's, to 1e-9.
(h) A cylinder (R = 0.05 m) spinning at 1 rad/s in the middle of a closed 1 m box of gas, Stokes
    flow (nu = 1 m^2/s): the gas inside turns with it (to 1e-3 of omega R; measured 2.6e-4), and
    the torque on it is -4 pi mu omega R^2 per metre (a potential vortex) up to the box's
    confinement (about 1 %: 1/(1 - (R/R_2)^2) for an outer circle of radius R_2 = 0.5 to 0.56
    m), within 2 % on 100 cells across.
(f) Schaefer & Turek (1996), benchmark 2D-1: a cylinder (D = 0.1 m) at (0.2, 0.2) in a
    2.2 x 0.41 m channel with a parabolic inflow of mean 0.2 m/s, nu = 1e-3 m^2/s: Re = 20,
    steady. Their reference intervals from the participating groups' finest results:
    drag coefficient C_D = 2 F_x / (rho U^2 D) in [5.57, 5.59], lift coefficient C_L in
    [0.0104, 0.0110]. Here on 20 cells per diameter (440 x 82) at t = 6 s of a 7 s run (steady
    to 1e-5 of C_D): C_D within 1 % of the interval's middle (measured 2026-12-25: 5.5946, 0.26 % above
    5.58). The lift, 1/500 of the drag, is printed but not judged: it is not resolved (0.0089,
    0.0102, -0.0042 on 10, 20, 40 cells per D). --validation adds 10 and 40 cells per diameter.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

NU = 0.1           # (a), (b): kinematic = dynamic viscosity (density 1)
SURFACE = 0.26     # (a) the lower body's top; the upper body's bottom at 1 - SURFACE
U_C = 1.0          # (a) centre-line speed
WIDTH = 1.0 - 2 * SURFACE
FORCE = 8.0 * NU * U_C / WIDTH ** 2
# The slowest mode exp(-pi^2 nu t / W^2) down to 1e-5 of its start.
END_A = 11.5 * WIDTH ** 2 / (np.pi ** 2 * NU)

ST_DRAG = (5.57, 5.59)  # Schaefer & Turek (1996), benchmark 2D-1: C_D (C_L 0.0104-0.0110 is not judged)


def channel(args, checks, cells, mask="no_slip", ranks=None, name=None, processors=None):
    """Case (a) on `cells` cells across: (max |u - exact| / U_c in the gas, max |u| / U_c in the
    bodies, sum of the body forces / f rho V, the velocity field)."""
    options = [
        ("-fluid_grid", "4,%d" % cells), ("-fluid_extent", "1,1"),
        ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
        ("-fluid_body_force", common.csv_list([FORCE, 0.0])),
        ("-fluid_density", 1), ("-fluid_viscosity", repr(NU)), ("-fluid_viscous", "implicit"),
        ("-body1_shape", "box"), ("-body1_box", common.csv_list([-1, -1, 2, SURFACE])),
        ("-body2_shape", "box"), ("-body2_box", common.csv_list([-1, 1 - SURFACE, 2, 2])),
        ("-body_mask", mask),
        ("-end_time", repr(END_A)), ("-output_every", repr(END_A)),
    ]
    if processors:
        options.append(("-fluid_processors", processors))
    run_dir = common.run_tsunagi(args.tsunagi, args.work, name or "channel_%s_%d" % (mask, cells), options,
                                 ranks=ranks)
    u = common.load_last_fields(run_dir, expected_time=END_A)["velocity"][:, 0, 0]
    y = (np.arange(cells) + 0.5) / cells
    gas = (y > SURFACE) & (y < 1 - SURFACE)
    exact = np.where(gas, FORCE / (2 * NU) * (y - SURFACE) * (1 - SURFACE - y), 0.0)
    monitor = common.read_csv(os.path.join(run_dir, "monitor.csv"))
    total = monitor["body1_force_x"][-1] + monitor["body2_force_x"][-1]
    return (float(np.max(np.abs(u - exact)[gas])) / U_C, float(np.max(np.abs(u[~gas]))) / U_C,
            total / FORCE, u, y, exact)


def penalized_channel(args, checks):
    errors = {}
    for cells in (16, 32, 64):
        errors[cells], inside, balance, u, y, exact = channel(args, checks, cells)
        print("  (a) %d cells: max|u - exact| / U_c = %.3e, inside %.2e, forces / f rho V = %.8f"
              % (cells, errors[cells], inside, balance))
        if cells == 32:
            checks.less("(a) 32 cells: max|u - exact| / U_c between the surfaces", errors[cells], 0.01)
            checks.less("(a) 32 cells: max|u| / U_c inside the bodies", inside, 1e-4)
            checks.less("(a) 32 cells: |sum of the body forces / (f rho V) - 1|", abs(balance - 1), 1e-4)
            reference, profile = u, (y, exact)
    checks.at_least("(a) error 16 -> 32 cells, ratio (second order: 4)", errors[16] / errors[32], 3.0)
    checks.at_least("(a) error 32 -> 64 cells, ratio", errors[32] / errors[64], 3.0)
    staircase, _, _, u_stair, _, _ = channel(args, checks, 32, mask="staircase")
    checks.at_least("(a) staircase mask, 32 cells: max|u - exact| / U_c (must miss)", staircase, 0.05)
    checks.figure("channel", "(a) channel between two penalized boxes (surfaces at y = %g, %g), 32 cells"
                  % (SURFACE, 1 - SURFACE), "y", "u / U_c",
                  [("no_slip mask", profile[0], reference / U_C, "o"), ("staircase mask", profile[0], u_stair / U_C, "x"),
                   ("Poiseuille", profile[0], profile[1] / U_C, "k--")])
    _, _, _, u_two, _, _ = channel(args, checks, 32, ranks=2, name="channel_2ranks", processors="1,2")
    checks.less("(a) 2 ranks against 1: max |u_2 - u_1| / U_c", float(np.max(np.abs(u_two - reference))) / U_C,
                1e-10)


def moving_body(args, checks):
    cells, speed, end = 40, 0.1, 2.0
    lo, side = 0.2, 0.2
    options = [
        ("-fluid_grid", "%d,%d" % (cells, cells)), ("-fluid_extent", "1,1"),
        ("-fluid_density", 1), ("-fluid_viscosity", repr(1e-3)),
        ("-body1_shape", "box"), ("-body1_box", common.csv_list([lo, 0.4, lo + side, 0.4 + side])),
        ("-body1_velocity", common.csv_list([speed, 0.0])),
        ("-end_time", repr(end)), ("-output_every", repr(end)),
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "moving", options)
    fields = common.load_last_fields(run_dir, expected_time=end)
    h = 1.0 / cells
    centres = (np.arange(cells) + 0.5) * h
    x0 = lo + speed * end
    deep_x = (centres > x0 + 1.5 * h) & (centres < x0 + side - 1.5 * h)
    deep_y = (centres > 0.4 + 1.5 * h) & (centres < 0.4 + side - 1.5 * h)
    u = fields["velocity"][np.ix_(deep_y, deep_x)]
    slip = float(max(np.max(np.abs(u[..., 0] - speed)), np.max(np.abs(u[..., 1])))) / speed
    print("  (b) %d cells deep inside the body at x = %.2f..%.2f: max |u - u_s| / |u_s| = %.2e"
          % (u[..., 0].size, x0, x0 + side, slip))
    checks.at_least("(b) cells deep inside the moved body", float(u[..., 0].size), 4)
    checks.less("(b) max |u - u_s| / |u_s| deep inside the moving body", slip, 1e-3)


SHELF = (0.04, 0.08, 0.11, 0.12)  # (c) x0, y0, x1, y1 (m)


def particle_options(extra):
    return [
        ("-particles", None), ("-fluid", None),
        ("-fluid_grid", "15,30"), ("-fluid_extent", "0.15,0.3"),
        ("-fluid_bc_yhi", "outlet"), ("-coupling_depth", "0.004"),
        ("-dem_source", "lattice"), ("-dem_size_parameters", "0.004"), ("-dem_lattice_gap", "0.05"),
        ("-dem_source_region", "0.05,0.15,0,0.10,0.25,0.004"),
        ("-dem_density", 2700), ("-dem_young", "5e6"), ("-dem_poisson", "0.3"), ("-dem_restitution", "0.5"),
        ("-dem_friction", "0.3"), ("-gravity", "0,-9.81,0"),
        ("-body1_shape", "box"), ("-body1_box", common.csv_list(SHELF)), ("-body1_name", "shelf"),
        ("-end_time", "0.5"), ("-output_every", "0.5"),
    ] + extra


def particles_on_a_shelf(args, checks):
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "shelf", particle_options([]))
    p = common.last_particles(run_dir, keys=("position", "radius"))
    x, r = p["position"], p["radius"]
    lo, hi = np.array(SHELF[:2]), np.array(SHELF[2:])
    q = np.abs(x[:, :2] - (lo + hi) / 2) - (hi - lo) / 2
    phi = np.sqrt((np.maximum(q, 0) ** 2).sum(axis=1)) + np.minimum(q.max(axis=1), 0)
    on_top = int(np.sum((x[:, 1] > hi[1]) & (x[:, 0] > lo[0]) & (x[:, 0] < hi[0])))
    print("  (c) %d particles, deepest overlap with the shelf %.2e of a radius, %d on it"
          % (len(r), -np.min((phi - r) / r), on_top))
    checks.less("(c) deepest overlap of a particle with the shelf / its radius", float(-np.min((phi - r) / r)), 0.05)
    checks.at_least("(c) particles resting on the shelf", on_top, 10)
    for name, extra, words in (("sphere", [("-body2_shape", "sphere"), ("-body2_centre", "0.12,0.05"),
                                           ("-body2_radius", "0.01")], "is a sphere in a 2D scene"),):
        ok = common.refused_in_one_line(args.tsunagi, args.work, "refused_" + name, particle_options(extra), words)
        checks.at_least("(c) a %s body in a scene with particles refused in one line" % name, 1.0 if ok else 0.0, 1)


def shelf_carries_weight(args, checks):
    radius, density = 0.002, 2500.0
    options = [
        ("-particles", None), ("-dem_domain", "0,0,0,0.05,0.1,0.01"), ("-dem_source", "lattice"),
        ("-dem_source_region", "0.002,0.05,0.002,0.048,0.09,0.008"), ("-dem_size_parameters", repr(2 * radius)),
        ("-dem_density", repr(density)), ("-dem_young", "5e6"), ("-dem_poisson", "0.3"), ("-dem_restitution", "0.5"),
        ("-dem_friction", "0.5"), ("-gravity", "0,-9.81,0"),
        ("-body1_shape", "box"), ("-body1_box", "-0.01,0.03,-0.01,0.06,0.04,0.02"), ("-body1_name", "shelf"),
        ("-end_time", "1"), ("-output_every", "1"), ("-monitor_every", "0.05"),
    ]
    for lift in (0.0, 0.01):
        for ranks in (1, 2):
            extra = [("-body1_velocity", "0,%r,0" % lift)] if lift else []
            what = "rising shelf" if lift else "shelf"
            run_dir = common.run_tsunagi(args.tsunagi, args.work, "shelf_weight_%g_%d" % (lift, ranks),
                                         options + extra, ranks=ranks if ranks > 1 else None)
            m = common.read_csv(os.path.join(run_dir, "monitor.csv"))
            late = m["time"] >= 0.6
            rate = np.polyfit(m["time"][late], m["shelf_particle_impulse_y"][late], 1)[0]
            weight = m["particles"][-1] * density * 4.0 / 3.0 * np.pi * radius ** 3 * 9.81
            print("  (c) %s, %d rank(s): %d particles, d(impulse)/dt = %.9g N against -N m g = %.9g N"
                  % (what, ranks, m["particles"][-1], rate, -weight))
            checks.less("(c) %s, %d rank(s): |impulse rate / (-N m g) - 1|" % (what, ranks),
                        abs(rate / -weight - 1), 1e-4)
            if lift:
                v = common.last_particles(run_dir, keys=("velocity",))["velocity"][:, 1]
                checks.less("(c) rising shelf, %d rank(s): |mean v_y / its speed - 1|" % ranks,
                            abs(np.mean(v) / lift - 1), 1e-4)


def sphere_on_a_belt(args, checks):
    speed, friction = 0.5, 0.5
    path = os.path.join(args.work, "belt.csv")
    with open(path, "w") as f:
        f.write("x,y,z,r\n0.05,0.01201,0.01,0.002\n")
    options = [
        ("-particles", None), ("-dem_domain", "0,0,0,0.2,0.05,0.02"), ("-dem_source", "file"),
        ("-dem_source_file", path), ("-dem_density", 2500), ("-dem_young", "5e6"), ("-dem_poisson", "0.3"),
        ("-dem_restitution", "0.5"), ("-dem_friction", repr(friction)), ("-gravity", "0,-9.81,0"),
        ("-body1_shape", "box"), ("-body1_box", "-1,-1,-1,1,0.01,1"), ("-body1_velocity", "%r,0,0" % speed),
        ("-body1_name", "belt"), ("-end_time", "0.15"), ("-output_every", "0.01"),
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "belt", options)
    times, speeds = [], []
    for path in common.field_files(run_dir, "particles"):
        with h5py.File(path, "r") as f:
            times.append(float(np.ravel(f.attrs["time"])[0]))
            speeds.append(float(np.array(f["velocity"])[0, 0]))
    times, speeds = np.array(times), np.array(speeds)
    sliding = (times > 0.005) & (times < 0.025)
    acceleration = np.polyfit(times[sliding], speeds[sliding], 1)[0]
    rolling = float(np.mean(speeds[times >= 0.04])) / (2 * speed / 7)
    print("  (g) belt: sliding acceleration %.5f m/s^2 (mu g = %.5f), rolling speed / (2V/7) = %.5f"
          % (acceleration, friction * 9.81, rolling))
    checks.less("(g) belt: |sliding acceleration / (mu g) - 1|", abs(acceleration / (friction * 9.81) - 1), 1e-3)
    checks.less("(g) belt: |mean rolling speed / (2V/7) - 1|", abs(rolling - 1), 5e-3)


def spinning_cylinder(args, checks):
    cells, radius, spin, mu = 100, 0.05, 1.0, 1.0
    options = [
        ("-fluid_grid", "%d,%d" % (cells, cells)), ("-fluid_extent", "1,1"), ("-fluid_density", 1),
        ("-fluid_viscosity", repr(mu)), ("-fluid_viscous", "implicit"),
        ("-body1_shape", "cylinder"), ("-body1_centre", "0.5,0.5"), ("-body1_radius", repr(radius)),
        ("-body1_spin", repr(spin)), ("-body1_name", "rotor"), ("-end_time", "4"), ("-output_every", "4"),
        ("-dt_max", "0.02"),  # from rest the implicit step has no limit: steps of the diffusion time's 1 %
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "spinning", options)
    torque = common.read_csv(os.path.join(run_dir, "monitor.csv"))["rotor_torque_z"][-1]
    velocity = common.load_last_fields(run_dir, expected_time=4.0)["velocity"]
    x = (np.arange(cells) + 0.5) / cells
    X, Y = np.meshgrid(x, x)
    inside = np.hypot(X - 0.5, Y - 0.5) < radius - 1.5 / cells
    turning = max(np.max(np.abs(velocity[..., 0] + spin * (Y - 0.5))[inside]),
                  np.max(np.abs(velocity[..., 1] - spin * (X - 0.5))[inside])) / (spin * radius)
    vortex = -4 * np.pi * mu * spin * radius ** 2
    print("  (h) torque %.6g N m per metre, potential vortex %.6g: ratio %.5f; inside, |u - omega x r| / omega R "
          "= %.2e" % (torque, vortex, torque / vortex, turning))
    checks.less("(h) spinning cylinder: |torque / (-4 pi mu omega R^2) - 1|", abs(torque / vortex - 1), 0.02)
    checks.less("(h) spinning cylinder: max |u - omega x r| / (omega R) inside it", turning, 1e-3)


def held_plate(args, cells, mask):
    """Case (d): (max |T - exact| / 50 K, heat rate / exact - 1)."""
    end = 8.0  # the slowest mode exp(-pi^2 alpha t / L^2), alpha = 0.1, L = 0.74: down to 6e-7
    options = [
        ("-heat", None), ("-fluid_grid", "4,%d" % cells), ("-fluid_extent", "1,1"),
        ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
        ("-fluid_density", 1), ("-fluid_viscosity", "0.1"), ("-fluid_heat_capacity", "10"),
        ("-fluid_conductivity", "1"), ("-fluid_bc_yhi_thermal", "temperature"), ("-fluid_bc_yhi_temperature", "300"),
        ("-fluid_initial_temperature", "300"),
        ("-body1_shape", "box"), ("-body1_box", common.csv_list([-1, -1, 2, SURFACE])), ("-body1_temperature", "350"),
        ("-body1_name", "plate"), ("-body_mask", mask),
        ("-end_time", repr(end)), ("-output_every", repr(end)),
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "plate_%s_%d" % (mask, cells), options)
    path = common.load_last_fields(run_dir, expected_time=end)["path"]
    with h5py.File(path, "r") as f:
        t = np.array(f["temperature"], dtype=float)[:, 0]
    y = (np.arange(cells) + 0.5) / cells
    exact = np.where(y > SURFACE, 350 - 50 * (y - SURFACE) / (1 - SURFACE), 350)
    rate = common.read_csv(os.path.join(run_dir, "monitor.csv"))["plate_heat_rate_gas"][-1]
    return float(np.max(np.abs(t - exact))) / 50, rate / (1.0 * 50 / (1 - SURFACE)) - 1


def held_bodies(args, checks):
    for cells in (16, 32):
        error, heat = held_plate(args, cells, "no_slip")
        print("  (d) %d cells: max |T - exact| / 50 K = %.2e, heat / exact - 1 = %+.2e" % (cells, error, heat))
        checks.less("(d) %d cells: max |T - exact| / 50 K" % cells, error, 1e-4)
        checks.less("(d) %d cells: |body's heat rate / k dT/L - 1|" % cells, abs(heat), 1e-4)
    error, heat = held_plate(args, 32, "staircase")
    checks.at_least("(d) staircase mask, 32 cells: |heat rate / k dT/L - 1| (must miss)", abs(heat), 0.01)
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "shelf_heated",
                                 particle_options([("-heat", None), ("-body1_temperature", "350")]))
    m = common.read_csv(os.path.join(run_dir, "monitor.csv"))
    change = m["gas_enthalpy"][-1] + m["particle_enthalpy"][-1] - m["gas_enthalpy"][0] - m["particle_enthalpy"][0]
    sources = m["gas_boundary_heat_in"][-1] + m["wall_heat_to_particles"][-1] + m["shelf_heat_gas"][-1]
    print("  (e) heat from the shelf: %.4g J to the particles, %.4g J to the gas; enthalpy change %.10g J, "
          "sources %.10g J" % (m["wall_heat_shelf"][-1], m["shelf_heat_gas"][-1], change, sources))
    checks.at_least("(e) heat from the shelf into the particles (J)", float(m["wall_heat_shelf"][-1]), 1e-3)
    checks.at_least("(e) heat from the shelf into the gas (J)", float(m["shelf_heat_gas"][-1]), 1e-3)
    checks.less("(e) |enthalpy change / (boundary + shelf heat) - 1|", abs(change / sources - 1), 1e-9)


def body_on_an_inlet(args, checks):
    options = [
        ("-fluid_grid", "32,16"), ("-fluid_extent", "2,1"), ("-fluid_density", 1), ("-fluid_viscosity", "0.01"),
        ("-fluid_bc_xlo", "inlet"), ("-fluid_bc_xlo_velocity", "1,0,0"), ("-fluid_bc_xhi", "outlet"),
        ("-body1_shape", "box"), ("-body1_box", "-0.5,0.8,0.3,1.5"), ("-end_time", "1"), ("-output_every", "1"),
    ]
    for ranks in (None, 2):
        split = [("-fluid_processors", "1,2")] if ranks else []
        ok = common.refused_in_one_line(args.tsunagi, args.work, "inlet_%s" % ranks, options + split,
                                        "covers part of the inlet", ranks)
        checks.at_least("(b) a body over an inlet refused in one line, %d rank(s)" % (ranks or 1), 1.0 if ok else 0.0, 1)


def cylinder(args, cells_per_diameter, end):
    """Benchmark 2D-1 on `cells_per_diameter` cells per D: (C_D, C_L, C_D one second earlier)."""
    ny = int(round(4.1 * cells_per_diameter))
    nx = int(round(22 * cells_per_diameter))
    options = [
        ("-fluid_grid", "%d,%d" % (nx, ny)), ("-fluid_extent", "2.2,0.41"),
        ("-fluid_density", 1), ("-fluid_viscosity", repr(1e-3)),
        ("-fluid_bc_xlo", "inlet"), ("-fluid_bc_xlo_velocity", "0.3,0,0"),
        ("-fluid_bc_xlo_profile", "4*y*(0.41-y)/0.41^2"),
        ("-fluid_bc_xhi", "outlet"),
        ("-body1_shape", "cylinder"), ("-body1_centre", "0.2,0.2"), ("-body1_radius", "0.05"),
        ("-body1_name", "cylinder"),
        ("-end_time", repr(end)), ("-output_every", repr(end)), ("-monitor_every", "1"),
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "cylinder_%d" % cells_per_diameter, options, timeout=3600)
    monitor = common.read_csv(os.path.join(run_dir, "monitor.csv"))
    scale = 2.0 / (1.0 * 0.2 ** 2 * 0.1)  # 2 / (rho U_mean^2 D)
    drag, lift = scale * monitor["cylinder_force_x"], scale * monitor["cylinder_force_y"]
    # The samples one and two seconds before the end: the final step, shortened to land on the
    # end time, moves C_D on 40 cells per D by 6e-4 (benchmarks/README.md), so it is not used.
    print("  (f) %d cells per D: C_D = %.5f, C_L = %.5f at t = %.3f s (C_D %.5f one second earlier, %.5f at "
          "the end)" % (cells_per_diameter, drag[-2], lift[-2], monitor["time"][-2], drag[-3], drag[-1]))
    return drag[-2], lift[-2], drag[-3]


def schaefer_turek(args, checks):
    middle_drag = np.mean(ST_DRAG)
    sizes = (10, 20, 40) if args.validation else (20,)
    results = {n: cylinder(args, n, 7.0) for n in sizes}
    drag, _, before = results[20]
    checks.less("(f) 20 cells per D: steady, |C_D(t) - C_D(t - 1 s)| / C_D", abs(drag - before) / drag, 1e-4)
    checks.less("(f) 20 cells per D: |C_D / 5.58 - 1| (Schaefer & Turek: 5.57-5.59)", abs(drag / middle_drag - 1),
                0.01)
    # The lift (1/500 of the drag) is not resolved: 0.0089, 0.0102 and -0.0042 on 10, 20 and 40
    # cells per D (docs/physics.md 7), so it is printed, not judged.
    if args.validation:
        e = {n: abs(results[n][0] / middle_drag - 1) for n in sizes}
        print("  (f) C_D error 10 -> 20 -> 40 cells per D: %.4f %.4f %.4f" % (e[10], e[20], e[40]))
        checks.less("(f) 10 cells per D: |C_D / 5.58 - 1|", e[10], 0.03)
        checks.less("(f) 40 cells per D: |C_D / 5.58 - 1|", e[40], 0.005)
        checks.figure("cylinder", "(f) Schaefer-Turek 2D-1 (Re 20): drag coefficient against resolution",
                      "cells per diameter", "C_D",
                      [("Tsunagi", list(sizes), [results[n][0] for n in sizes], "o-"),
                       ("reference 5.57", list(sizes), [ST_DRAG[0]] * len(sizes), "k--"),
                       ("reference 5.59", list(sizes), [ST_DRAG[1]] * len(sizes), "k--")])


def main():
    args = common.parse_arguments(__doc__.splitlines()[0], lambda p: p.add_argument(
        "--validation", action="store_true", help="also the cylinder on 10 and 40 cells per diameter"))
    started = time.monotonic()
    checks = common.Checks()
    penalized_channel(args, checks)
    moving_body(args, checks)
    body_on_an_inlet(args, checks)
    particles_on_a_shelf(args, checks)
    shelf_carries_weight(args, checks)
    sphere_on_a_belt(args, checks)
    spinning_cylinder(args, checks)
    held_bodies(args, checks)
    schaefer_turek(args, checks)
    return checks.finish("Solid bodies in the gas (volume penalization)", started)


if __name__ == "__main__":
    common.main_wrapper(main)
