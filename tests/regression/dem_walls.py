#!/usr/bin/env python3
"""Walls other than the box faces, wall material and the elastic-plastic rolling model.

Glass spheres (E = 48 GPa, nu = 0.2, rho = 2800 kg/m3), Hertz-Mindlin, through the executable.
1. Inclined plane wall (-dem_wall_planes, normal (sin t, cos t, 0)), a sphere released at
   rest on it, mu = 0.3. Rigid-body theory (a solid sphere, I = 2/5 m R^2):
   - t = 20 deg, tan t < 7/2 mu: it rolls without slipping, a = (5/7) g sin t;
   - t = 50 deg, tan t > 7/2 mu: it slides, a = g (sin t - mu cos t), and spins up at
     dw/dt = (5/2) mu g cos t / R.
   The acceleration along the slope (from the velocities at 0.1 s and 0.2 s) within 0.5 %;
   the elastic tangential spring makes small oscillations about these values, no drift.
2. Box obstacle (-dem_wall_boxes), no gravity, e = 0.7:
   - a sphere falling onto the box's top face rebounds straight up at 0.7 of its speed (1 %);
   - a sphere aimed along the diagonal at the box's edge rebounds along the same diagonal
     (the edge's normal): the rebound direction within 1e-6 rad of the reversed approach and
     the speed ratio 0.7 within 1 %.
3. Wall material (-dem_wall_young): a glass sphere (R = 10 mm) at 0.2 m/s, e = 1, onto a
   wall of the same glass: the contact lasts 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Hertz) with
   E* = E / (2 (1 - nu^2)), about 1.15 of the rigid-wall contact time; measured from
   outputs every 1/400 of the contact, within 1 %.
4. Elastic-plastic spring-dashpot rolling (-dem_contact_rolling epsd): a sphere launched
   along a floor slides, rolls, and once its rolling spring is fully mobilised slows at
   (5/7) mu_r g (the torque is then mu_r R F_n, as for the constant model) within 2 %; then
   it stops and stays stopped: speed below 1e-4 m/s at the end (no chatter, no creep).
5. A sphere body (-body1_shape sphere, R = 20 mm) as a wall, no gravity, frictionless, e = 0.7:
   a sphere thrown at 1 m/s along a line 10 mm off its centre rebounds with its normal
   velocity (along the line of centres at the contact) reversed at 0.7 and its tangential
   velocity kept: the velocity after within 0.01 m/s of that.
"""
import math
import os
import time

import h5py
import numpy as np

import common

GLASS = [("-dem_young", "4.8e10"), ("-dem_poisson", "0.2"), ("-dem_density", "2800")]
G = 9.81


def write_particles(path, rows):
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def particle(run_dir, index):
    with h5py.File(os.path.join(run_dir, "particles_%06d.h5" % index), "r") as f:
        return {k: np.array(f[k])[0] for k in ("position", "velocity", "angular_velocity")}


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    os.makedirs(args.work, exist_ok=True)
    checks = common.Checks()
    radius, mu = 0.005, 0.3

    # 1. Inclined plane.
    for degrees in (20, 50):
        t = math.radians(degrees)
        n = (math.sin(t), math.cos(t), 0.0)
        path = os.path.join(args.work, "incline%d.csv" % degrees)
        write_particles(path, [(radius * n[0], radius * n[1], 0.0, radius, 0, 0, 0)])
        run = common.run_tsunagi(args.tsunagi, args.work, "incline%d" % degrees, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "-0.5,-0.5,-0.05,0.5,0.5,0.05"),
            ("-dem_wall_planes", "0,0,0,%r,%r,0" % n[:2]), ("-dem_friction", repr(mu)),
            ("-dem_restitution", "0.5"), ("-end_time", "0.2"), ("-output_every", "0.1")] + GLASS, timeout=300)
        down = np.array([math.cos(t), -math.sin(t), 0.0])
        p1, p2 = particle(run, 1), particle(run, 2)
        a = (p2["velocity"] @ down - p1["velocity"] @ down) / 0.1
        if degrees == 20:
            expected = 5.0 / 7.0 * G * math.sin(t)
            regime = "rolls"
        else:
            expected = G * (math.sin(t) - mu * math.cos(t))
            regime = "slides"
            spin_rate = (abs(p2["angular_velocity"][2]) - abs(p1["angular_velocity"][2])) / 0.1
            checks.less("incline 50 deg (slides): |dw/dt / (5/2 mu g cos t / R) - 1|",
                        abs(spin_rate / (2.5 * mu * G * math.cos(t) / radius) - 1), 0.005)
        print("  incline %d deg: a = %.5f m/s^2, theory %.5f" % (degrees, a, expected))
        checks.less("incline %d deg (%s): |a / theory - 1|" % (degrees, regime), abs(a / expected - 1), 0.005)

    # 2. Box obstacle: top face, then the edge at (0.06, 0.02) along z.
    box = "0.04,0,-0.05,0.06,0.02,0.05"
    common_box = [("-particles", None), ("-dem_source", "file"), ("-dem_domain", "0,0,-0.05,0.1,0.1,0.05"),
                  ("-dem_wall_boxes", box), ("-gravity", "0,0,0"), ("-dem_restitution", "0.7"),
                  ("-dem_contact_tangential", "none"), ("-dem_dt_fraction", "0.01"), ("-end_time", "0.02"),
                  ("-output_every", "0.02")] + GLASS
    path = os.path.join(args.work, "box_top.csv")
    write_particles(path, [(0.05, 0.02 + 2 * radius, 0, radius, 0, -1.0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "box_top", common_box + [("-dem_source_file", path)])
    v = particle(run, 1)["velocity"]
    checks.less("box top face: |v_y' / (0.7 v) - 1|", abs(v[1] / 0.7 - 1), 0.01)
    checks.less("box top face: |v_x'| + |v_z'| (m/s)", abs(v[0]) + abs(v[2]), 1e-9)
    d = (radius + 0.002) / math.sqrt(2)
    path = os.path.join(args.work, "box_edge.csv")
    write_particles(path, [(0.06 + d, 0.02 + d, 0, radius, -1 / math.sqrt(2), -1 / math.sqrt(2), 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "box_edge", common_box + [("-dem_source_file", path)])
    v = particle(run, 1)["velocity"]
    speed = float(np.linalg.norm(v))
    angle = math.acos(min(1.0, (v[0] + v[1]) / math.sqrt(2) / speed))
    checks.less("box edge: rebound direction off the diagonal (rad)", angle, 1e-6)
    checks.less("box edge: |speed ratio / 0.7 - 1|", abs(speed / 0.7 - 1), 0.01)
    # The edge's contact is Hertz's sphere-on-plane one: the deepest overlap (outputs every
    # 1/100 of the contact) stays below the elastic one, (15 m v^2 / (16 E* sqrt R))^(2/5).
    mass = 4.0 / 3.0 * math.pi * radius ** 3 * 2800.0
    e_rigid = 4.8e10 / (1 - 0.2 ** 2)
    elastic_overlap = (15 * mass / (16 * e_rigid * math.sqrt(radius))) ** 0.4
    t_c = 2.87 * (mass ** 2 / (radius * e_rigid ** 2)) ** 0.2
    gap = 1e-6
    d = (radius + gap) / math.sqrt(2)
    path = os.path.join(args.work, "box_edge_fine.csv")
    write_particles(path, [(0.06 + d, 0.02 + d, 0, radius, -1 / math.sqrt(2), -1 / math.sqrt(2), 0)])
    fine = [o for o in common_box if o[0] not in ("-end_time", "-output_every")]
    run = common.run_tsunagi(args.tsunagi, args.work, "box_edge_fine", fine + [
        ("-dem_source_file", path), ("-end_time", repr(gap + 1.5 * t_c)), ("-output_every", repr(t_c / 100))])
    deepest = float(common.read_csv(os.path.join(run, "monitor.csv"))["max_overlap"].max())
    print("  box edge: deepest overlap %.4g R, elastic Hertz %.4g R" % (deepest, elastic_overlap / radius))
    checks.less("box edge: deepest overlap / elastic Hertz overlap", deepest * radius / elastic_overlap, 1.0)
    checks.at_least("box edge: deepest overlap / elastic Hertz overlap (a contact took place)",
                    deepest * radius / elastic_overlap, 0.5)

    # 3. Wall of the particles' material: the contact lasts longer than on a rigid wall.
    r, v0, e_glass, nu = 0.01, 0.2, 4.8e10, 0.2
    mass = 4.0 / 3.0 * math.pi * r ** 3 * 2800.0
    e_star = e_glass / (2 * (1 - nu * nu))
    t_c = 2.87 * (mass ** 2 / (r * e_star ** 2 * v0)) ** 0.2
    step = t_c / 400
    path = os.path.join(args.work, "soft_wall.csv")
    write_particles(path, [(0.05, r * (1 + 1e-4), 0, r, 0, -v0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "soft_wall", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,-0.05,0.1,0.1,0.05"), ("-gravity", "0,0,0"), ("-dem_restitution", "1"),
        ("-dem_contact_tangential", "none"), ("-dem_wall_young", repr(e_glass)), ("-dem_wall_poisson", repr(nu)),
        ("-dem_dt_fraction", "0.0025"), ("-dem_impact_speed", repr(v0)), ("-end_time", repr(1.5 * t_c)),
        ("-output_every", repr(step))] + GLASS, timeout=300)
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    duration = float(np.sum(monitor["contacts"] > 0)) * step
    print("  soft wall: contact %.4g s, Hertz %.4g s (%d outputs in contact)" %
          (duration, t_c, int(np.sum(monitor["contacts"] > 0))))
    checks.less("wall of glass: |contact time / Hertz - 1|", abs(duration / t_c - 1), 0.01)

    # 4. EPSD rolling.
    mu_r = 0.05
    path = os.path.join(args.work, "roll.csv")
    write_particles(path, [(0.02, radius, 0.0, radius, 1.0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "epsd", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,-0.1,1,0.2,0.1"), ("-dem_contact_rolling", "epsd"),
        ("-dem_rolling_friction", repr(mu_r)), ("-dem_friction", "0.3"), ("-dem_restitution", "0.5"),
        ("-end_time", "2.5"), ("-output_every", "0.1")] + GLASS, timeout=600)
    v3, v7 = particle(run, 3)["velocity"][0], particle(run, 7)["velocity"][0]
    deceleration = (v3 - v7) / 0.4
    expected = 5.0 / 7.0 * mu_r * G
    print("  epsd rolling: v(0.3 s) = %.4f m/s, v(0.7 s) = %.4f m/s" % (v3, v7))
    checks.less("epsd rolling: |deceleration / (5/7 mu_r g) - 1|", abs(deceleration / expected - 1), 0.02)
    final = particle(run, 25)
    print("  epsd rolling: at 2.5 s v = %s m/s, w = %s rad/s" % (final["velocity"], final["angular_velocity"]))
    checks.less("epsd rolling: speed at 2.5 s, stopped (m/s)", float(np.linalg.norm(final["velocity"])), 1e-4)
    # 5. A sphere body (-body1_shape sphere) as a wall: a sphere thrown at it off its centre line
    # rebounds along the reflection about the normal through the contact, at e of its normal speed.
    big, offset = 0.02, 0.01  # the ball's radius; the thrown sphere's line passes 10 mm off its centre
    path = os.path.join(args.work, "at_a_ball.csv")
    write_particles(path, [(-0.05, offset, 0.0, radius, 1.0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "sphere_body", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "-0.1,-0.1,-0.1,0.1,0.1,0.1"), ("-gravity", "0,0,0"), ("-dem_restitution", "0.7"),
        ("-dem_contact_tangential", "none"), ("-dem_dt_fraction", "0.01"), ("-body1_shape", "sphere"),
        ("-body1_centre", "0,0,0"), ("-body1_radius", repr(big)), ("-end_time", "0.06"),
        ("-output_every", "0.06")] + GLASS)
    v = particle(run, 1)["velocity"]
    sin_a = offset / (big + radius)  # the normal at the contact, from the ball's centre
    normal = np.array([-math.sqrt(1 - sin_a ** 2), sin_a, 0.0])
    expected = np.array([1.0, 0, 0]) - (1 + 0.7) * (np.array([1.0, 0, 0]) @ normal) * normal
    print("  sphere body: rebound %s m/s, expected %s m/s" % (v, expected))
    checks.less("sphere body: |v - v_expected| / |v_in| (normal rebound at e, tangential kept)",
                float(np.linalg.norm(v - expected)), 0.01)
    return checks.finish("Walls, wall material, epsd rolling, sphere body", started)


if __name__ == "__main__":
    common.main_wrapper(main)
