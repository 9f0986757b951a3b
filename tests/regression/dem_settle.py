#!/usr/bin/env python3
"""A settled random bed of about 5000 frictional spheres (issue 3 acceptance).

Spheres of 2 mm (rho 2500 kg/m3, E = 5 MPa, nu = 0.45, e = 0.9, mu = 0.3, Hertz-Mindlin)
are placed at random (solid fraction 0.3) in a 30 x 80 x 30 mm box and settle under gravity
for 0.4 s. Checks:
- the bulk solid fraction, from the spheres whose centres lie in a box 3 diameters away from
  the walls and from the bed surface, is within 0.57-0.64 (random loose to random close
  packing of frictional spheres: Onoda & Liniger 1990; Scott & Kilgour 1969);
- the bed is at rest: kinetic energy below 1e-4 of N m g d (the energy of lifting every
  particle by one diameter), down by more than 1e3 since the end of the pour (0.1 s);
- no particle is lost and no overlap exceeds 5 % of the radius;
- the walls carry the bed: the mean wall force over 0.3-0.4 s (the change of the walls'
  impulse in monitor.csv over that time) is the bed's weight N m g within 0.5 % (the bed at
  rest changes its momentum by far less).
"""
import os
import time

import h5py
import numpy as np

import common

D, LX, LY, LZ = 0.002, 0.03, 0.08, 0.03
RHO, G = 2500.0, 9.81


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    run = common.run_tsunagi(args.tsunagi, args.work, "settle", [
        ("-particles", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
        ("-dem_domain", "0,0,0,%r,%r,%r" % (LX, LY, LZ)), ("-dem_size_parameters", repr(D)),
        ("-dem_density", repr(RHO)), ("-dem_young", "5e6"), ("-dem_poisson", "0.45"),
        ("-dem_restitution", "0.9"), ("-dem_friction", "0.3"), ("-dem_seed", "3"),
        ("-end_time", "0.4"), ("-output_every", "0.1")], timeout=900)
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    with h5py.File(os.path.join(run, "particles_000004.h5"), "r") as f:
        x = np.array(f["position"])
    n = len(x)
    mass = np.pi / 6.0 * D ** 3 * RHO
    top = float(np.percentile(x[:, 1], 99))  # bed surface, robust to a stray particle
    margin = 3 * D
    lo = np.array([margin, margin, margin])
    hi = np.array([LX - margin, top - margin, LZ - margin])
    inside = np.all((x >= lo) & (x <= hi), axis=1)
    fraction = inside.sum() * (np.pi / 6.0 * D ** 3) / float(np.prod(hi - lo))
    energy = monitor["kinetic_energy"]
    scale = n * mass * G * D
    checks = common.Checks()
    checks.figure("kinetic_energy", "Settling bed of %d spheres: kinetic energy" % n, "t (s)", "E_kin / (N m g d)",
                  [("Tsunagi", monitor["time"], energy / scale, "o-"),
                   ("at rest: 1e-4", [monitor["time"][0], monitor["time"][-1]], [1e-4, 1e-4], "k--")], yscale="log")
    print("  %d particles, bed surface at %.1f mm, %d centres in the measuring box" %
          (n, 1e3 * top, int(inside.sum())))
    checks.at_least("bulk solid fraction >= 0.57", fraction, 0.57)
    checks.less("bulk solid fraction <= 0.64", fraction, 0.64)
    checks.less("kinetic energy / (N m g d) at 0.4 s", energy[-1] / scale, 1e-4)
    # At rest the kinetic energy sits on a floor of residual contact vibration (~1e-6 to
    # 1e-5 of N m g d, varying between builds: the pour is chaotic), so the decay is judged
    # from the end of the pour, not over the last 0.1 s.
    checks.less("kinetic energy decay (ratio 0.4 s / 0.1 s)", energy[-1] / energy[1], 1e-3)
    checks.less("particles lost", float(monitor["particles"][0] - n), 0.5)
    checks.less("max overlap / radius", float(monitor["max_overlap"][-1]), 0.05)
    t, impulse = monitor["time"], monitor["wall_impulse_y"]
    wall_force = (impulse[-1] - impulse[-2]) / (t[-1] - t[-2])
    checks.less("|mean wall force (y, 0.3-0.4 s) / (N m g) - 1|", abs(wall_force / (n * mass * G) - 1), 5e-3)
    return checks.finish("Settled random bed of %d spheres" % n, started)


if __name__ == "__main__":
    common.main_wrapper(main)
