#!/usr/bin/env python3
"""Cylinder walls (issue 9): a ball in a drum, fixed and turning, and a rotating drum's bed.

A 2 mm sphere (rho 2500 kg/m3, Hertz-Mindlin E = 1e7 Pa, nu 0.3, e 0.5, mu 0.5) inside a
horizontal drum of R = 20 mm (axis z, 10 mm long in a box periodic along z), gravity -y.
1. Fixed drum, the ball released at rest 0.1 rad from the bottom: it rolls without slipping
   to and fro, theta'' = -(5 g / (7 (R - r))) sin theta, a pendulum whose period is
   4 K(sin(theta0/2)) / sqrt(5 g / (7 (R - r))) (K the complete elliptic integral of the
   first kind; 0.327 s here). The period from the kinetic energy's minima (the turning
   points, two per period) within 1 %.
2. The drum turning at omega = 2 rad/s, the ball at its bottom spinning at omega R / r (its
   surface moving with the wall's): nothing pulls it away, so after 0.5 s it is still at the
   bottom (within 1e-3 r) and spins at omega R / r within 0.1 %. A wall that did not move at
   its contact points would brake the spin and throw the ball up the wall.
3. A solid rod (the outside of a cylinder, axis z, R = 5 mm, closed ends) under a falling
   sphere released 3 mm off its top line: it rolls off round the rod; its distance from the
   rod's axis never falls below R + r by more than the Hertz overlap of the impact (5 %
   margin; about 1.3 % of r), and it ends below the rod's axis on the side it was released.
4. examples/rotating_drum.opts for 0.8 s, 2 ranks, turning and (-dem_wall_cylinders with
   omega 0) at rest: the bed's principal axis (its free surface) tilts by more than 15
   degrees, rising towards +x (where the drum's bottom carries it, omega > 0), in the turning
   drum, and by less than 5 degrees at rest.
"""
import math
import os
import time

import h5py
import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")
R_DRUM, R_BALL, G = 0.02, 0.001, 9.81
CENTRE = (0.025, 0.025)
MATERIAL = [("-dem_density", "2500"), ("-dem_young", "1e7"), ("-dem_poisson", "0.3"), ("-dem_restitution", "0.5"),
            ("-dem_friction", "0.5"), ("-gravity", "0,-9.81,0")]


def elliptic_k(k):
    """K(k) by the arithmetic-geometric mean: pi / (2 agm(1, sqrt(1 - k^2)))."""
    a, b = 1.0, math.sqrt(1 - k * k)
    for _ in range(40):
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return math.pi / (2 * a)


def ball_run(args, name, x, w, omega, end, monitor_every, outputs=1):
    path = os.path.join(args.work, name + ".csv")
    common.write_particle_file(path, [(x[0], x[1], 0.005, R_BALL, 0, 0, 0, w[0], w[1], w[2])],
                               "x,y,z,r,vx,vy,vz,wx,wy,wz")
    return common.run_tsunagi(args.tsunagi, args.work, name, [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.05,0.05,0.01"), ("-dem_periodic", "z"),
        ("-dem_wall_cylinders", common.csv_list([CENTRE[0], CENTRE[1], 0, 0, 0, 1, R_DRUM, 0.01, 1, omega])),
        ("-end_time", repr(end)), ("-monitor_every", repr(monitor_every)), ("-output_every", repr(end / outputs)),
        ("-quiet", None)] + MATERIAL)


def principal_tilt(run):
    """The angle (degrees) of the bed's principal axis in x-y, from the last output."""
    x = common.last_particles(run, ("position",))["position"][:, :2]
    x = x - x.mean(axis=0)
    values, vectors = np.linalg.eigh(x.T @ x)
    axis = vectors[:, np.argmax(values)]
    if axis[0] < 0:
        axis = -axis
    return math.degrees(math.atan2(axis[1], axis[0]))


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    # 1. Rolling to and fro in a fixed drum.
    theta0, arm = 0.1, R_DRUM - R_BALL
    rate = math.sqrt(5 * G / (7 * arm))
    period = 4 * elliptic_k(math.sin(theta0 / 2)) / rate
    start = (CENTRE[0] + arm * math.sin(theta0), CENTRE[1] - arm * math.cos(theta0))
    run = ball_run(args, "drum_fixed", start, (0, 0, 0), 0.0, 3.2 * period, period / 400)
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    ke, t = m["kinetic_energy"], m["time"]
    minima = [t[i] for i in range(1, len(ke) - 1) if ke[i] < ke[i - 1] and ke[i] <= ke[i + 1] and
              ke[i] < 0.2 * ke.max() and t[i] > 0.2 * period]
    measured = 2 * (minima[-1] - minima[0]) / (len(minima) - 1)
    print("  fixed drum: period %.5f s from %d turning points, pendulum %.5f s" % (measured, len(minima), period))
    checks.at_least("fixed drum: turning points seen", len(minima), 4)
    checks.less("fixed drum: |period / 4 K(sin(theta0/2)) sqrt(7 (R - r) / (5 g)) - 1|", abs(measured / period - 1),
                0.01)
    # 2. Turning drum, the ball spinning with the wall at the bottom.
    omega = 2.0
    spin = omega * R_DRUM / R_BALL
    run = ball_run(args, "drum_turning", (CENTRE[0], CENTRE[1] - arm), (0, 0, spin), omega, 0.5, 0.01)
    p = common.last_particles(run, ("position", "angular_velocity"))
    x, w = p["position"][0], p["angular_velocity"][0]
    drift = math.hypot(x[0] - CENTRE[0], x[1] - (CENTRE[1] - arm))
    print("  turning drum: the ball %.3g m from the bottom, spin %.6g rad/s (omega R / r = %.6g)" % (drift, w[2], spin))
    checks.less("turning drum: distance from the bottom / r", drift / R_BALL, 1e-3)
    checks.less("turning drum: |spin / (omega R / r) - 1|", abs(w[2] / spin - 1), 1e-3)
    # 3. A sphere rolling off a rod.
    path = os.path.join(args.work, "rod.csv")
    rod_r = 0.005
    common.write_particle_file(path, [(0.028, 0.025 + rod_r + R_BALL + 0.002, 0.005, R_BALL)])
    run = common.run_tsunagi(args.tsunagi, args.work, "rod", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.05,0.05,0.01"), ("-dem_periodic", "z"),
        ("-dem_wall_cylinders", common.csv_list([0.025, 0.025, -0.01, 0, 0, 1, rod_r, 0.03, 0, 0])),
        ("-end_time", "0.12"), ("-output_every", "0.002"), ("-quiet", None)] + MATERIAL)
    closest, final = np.inf, None
    for f in common.field_files(run, "particles"):
        with h5py.File(f, "r") as h:
            x = np.array(h["position"])[0]
        closest = min(closest, math.hypot(x[0] - 0.025, x[1] - 0.025))
        final = x
    print("  rod: closest approach to the axis %.6g m (R + r = %.6g m), ends at (%.4g, %.4g)" %
          (closest, rod_r + R_BALL, final[0], final[1]))
    # Hertz at the impact (plane contact law, R* = r): the sphere falls from 8 mm above the
    # axis to where it touches, at 30 degrees off the top, and meets the rod at v cos 30.
    fall = 0.008 - math.sqrt((rod_r + R_BALL) ** 2 - 0.003 ** 2)
    v_n = math.sqrt(2 * G * fall) * math.cos(math.radians(30))
    mass, e_star = 2500 * 4 / 3 * math.pi * R_BALL ** 3, 1e7 / (1 - 0.3 ** 2)
    hertz = (15 * mass * v_n ** 2 / (16 * e_star * math.sqrt(R_BALL))) ** 0.4
    print("  rod: Hertz overlap at the impact %.4g m" % hertz)
    checks.less("rod: deepest penetration / the Hertz overlap of the impact", (rod_r + R_BALL - closest) / hertz, 1.05)
    checks.less("rod: the sphere ends below the axis (y - y_axis, m)", final[1] - 0.025, 0)
    checks.less("rod: ... on the side it was released (x_axis - x, m)", 0.025 - final[0], 0)
    # 4. The rotating drum example, turning and at rest.
    drum = [("-options_file", os.path.join(EXAMPLES, "rotating_drum.opts")), ("-end_time", "0.8"),
            ("-output_every", "0.8"), ("-quiet", None)]
    tilt = {}
    for label, extra in (("turning", []),
                         ("at rest", [("-dem_wall_cylinders", "0.05,0.05,0,0,0,1,0.048,0.02,1,0")])):
        run = common.run_tsunagi(args.tsunagi, args.work, "example_" + label.replace(" ", "_"), drum + extra, ranks=2)
        tilt[label] = principal_tilt(run)
        print("  rotating drum example, %s: the bed's principal axis at %.1f degrees" % (label, tilt[label]))
    checks.at_least("rotating drum (omega > 0): tilt of the bed, rising towards +x (degrees)", tilt["turning"], 15)
    checks.less("rotating drum at rest: |tilt| (degrees)", abs(tilt["at rest"]), 5)
    return checks.finish("Cylinder walls: drums and rods", started)


if __name__ == "__main__":
    common.main_wrapper(main)
