#!/usr/bin/env python3
"""Lees-Edwards simple shear and the stress tensor (issue 8).

0. A glancing collision through the sliding face: two discs at rest, one struck by the other's
   Lees-Edwards image (position offset and velocity jump), against the hard-sphere rebound
   within 1 %, elastic and with e = 0.3 (which sees the image's velocity), on 1 and 2 ranks.

1. Bagnold scaling: a 2D layer of 2 mm frictionless discs (area fraction 0.5, e = 0.9, linear
   spring k = 1e5 N/m, --stiffness) sheared through Lees-Edwards boundaries at rates gamma'
   (default 50 and 500 1/s; --rates 5,50,500 for two decades) for 20 strains. In the rigid
   limit the stress of a collisional flow goes as rho d^2 gamma'^2 (Bagnold 1954): tau /
   gamma'^2 and P / gamma'^2 of each rate, time-averaged over strains 5-20, against the
   fastest's, within three standard errors (from 5 block means) plus 5 % for the softness of
   the contacts at the fastest rate (gamma' t_c = 0.012 there: the stress at 500 1/s is
   about 10 % below the rigid limit). At e = 0.7 the layer clusters and the slowest, most
   rigid runs fluctuate twice as much.
2. Peculiar momentum: with the mean flow taken out (c = v - gamma' (y - y_middle) e_x) the
   particles' momentum stays zero to round-off: the pair forces across the sliding images are
   equal and opposite, and a particle that crosses a y face keeps its c.
3. The same shear on 1 and 2 ranks (the 2 blocks cut across y, so the sliding images cross
   ranks), 2D frictionless and 3D with Mindlin friction (whose springs live across the
   sliding faces): the monitor rows (kinetic energy, stress) agree to 1e-9 over 4000 steps.
Writes shear_bagnold.png: tau / gamma'^2 and P / gamma'^2 against gamma'.
"""
import math
import os
import time

import numpy as np

import common

STRAINS = 20.0


def shear_options(rate, dim=2, end_strain=STRAINS, extra=(), stiffness=1e5, restitution=0.9, fraction=0.5):
    if dim == 2:
        base = [("-dem_dim", "2"), ("-dem_domain", "0,0,0,0.06,0.06,0.002"), ("-dem_periodic", "x,y"),
                ("-dem_solid_fraction", repr(fraction)), ("-dem_contact_tangential", "none")]
    else:
        base = [("-dem_domain", "0,0,0,0.024,0.024,0.024"), ("-dem_periodic", "x,y,z"),
                ("-dem_solid_fraction", "0.3"), ("-dem_contact_tangential", "mindlin"), ("-dem_friction", "0.3"),
                ("-dem_young", "5e7")]
    linear = [("-dem_contact_normal", "linear"), ("-dem_stiffness", repr(stiffness))] if dim == 2 else []
    return [("-particles", None), ("-dem_source", "random"), ("-dem_seed", "5"), ("-dem_size_parameters", "0.002"),
            ("-dem_density", "2500"), ("-dem_restitution", repr(restitution)), ("-gravity", "0,0,0"),
            ("-dem_shear_rate", repr(rate)), ("-end_time", repr(end_strain / rate)),
            ("-monitor_every", repr(0.05 / rate)), ("-output_every", repr(end_strain / rate)),
            ("-quiet", None)] + base + linear + list(extra)


def block_mean(values, blocks=5):
    parts = np.array_split(values, blocks)
    means = np.array([p.mean() for p in parts])
    return values.mean(), means.std(ddof=1) / math.sqrt(blocks)


def peculiar_momentum(run, rate, length):
    """|sum m c_x| / (M rate L_y) at the last output, the box [0, length] along y."""
    p = common.last_particles(run, ("position", "velocity", "mass"))
    c = p["velocity"][:, 0] - rate * (p["position"][:, 1] - 0.5 * length)
    m = p["mass"].ravel()
    return abs(float((m * c).sum())) / float(m.sum() * rate * length)


def sliding_face_collision(args, checks, e, ranks):
    """Two 2 mm discs at rest (no initial profile), A just above the bottom face and B just
    below the top one, 1.9 mm apart in y through the face and 1.2 mm apart in x. B's image
    below the box slides at -gamma' L_y (0.6 m/s at 10 1/s) and strikes A a glancing blow.
    Hard, frictionless, equal spheres: A leaves with (1 + e)/2 (u.n) n, u the image's velocity
    and n the unit normal from the image to A at impact, (-sqrt(d^2 - b^2), b)/d for the
    offset b = 1.9 mm; B with the opposite change (momentum). The spring is stiff (overlap
    4e-4 d) and the step 1/200 of the contact, so the soft contact is within 0.5 % of that
    (at 1/20 of the contact the dashpot's half-step velocities put e = 0.3 1.3 % off)."""
    path = os.path.join(args.work, "sliding_pair.csv")
    common.write_particle_file(path, [(0.03, 0.001, 0.001, 0.001, 0, 0, 0), (0.0312, 0.0591, 0.001, 0.001, 0, 0, 0)],
                               "x,y,z,r,vx,vy,vz")
    rate, length, d, b = 10.0, 0.06, 0.002, 0.0019
    run = common.run_tsunagi(args.tsunagi, args.work, "sliding_pair_e%g_%d" % (e, ranks), [
        ("-particles", None), ("-dem_dim", "2"), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,%r,%r,0.002" % (length, length)), ("-dem_periodic", "x,y"),
        ("-dem_density", "2500"), ("-dem_contact_normal", "linear"), ("-dem_stiffness", "1e6"),
        ("-dem_restitution", repr(e)), ("-dem_contact_tangential", "none"), ("-gravity", "0,0,0"),
        ("-dem_shear_rate", repr(rate)), ("-dem_shear_initial_profile", "false"), ("-end_time", "0.0015"),
        ("-dem_dt_fraction", "0.005"), ("-output_every", "0.0015"), ("-quiet", None)], ranks=ranks)
    v = common.last_particles(run, ("velocity", "id"))["velocity"][:, :2]
    u = np.array([-rate * length, 0.0])
    n = np.array([-math.sqrt(d * d - b * b), b]) / d
    expected = 0.5 * (1 + e) * u.dot(n) * n
    error = np.abs(v[0] - expected).max() / np.linalg.norm(expected)
    print("  sliding face, e = %g, %d rank(s): A leaves at (%.5f, %.5f) m/s, hard spheres (%.5f, %.5f)" %
          (e, ranks, v[0][0], v[0][1], expected[0], expected[1]))
    checks.less("sliding face, e = %g, %d rank(s): |v_A - hard-sphere rebound| / |rebound|" % (e, ranks), error,
                0.01)
    checks.less("sliding face, e = %g, %d rank(s): |v_A + v_B| / |v_A| (momentum)" % (e, ranks),
                float(np.abs(v[0] + v[1]).max() / np.linalg.norm(v[0])), 1e-12)


def main():
    def arguments(parser):
        parser.add_argument("--rates", default="50,500", help="shear rates (1/s), comma-separated")
        parser.add_argument("--stiffness", type=float, default=1e5, help="spring constant of the Bagnold runs (N/m)")
        parser.add_argument("--fraction", type=float, default=0.5, help="area fraction of the Bagnold runs")
    args = common.parse_arguments(__doc__.splitlines()[0], arguments)
    started = time.monotonic()
    checks = common.Checks()
    rates = sorted(float(r) for r in args.rates.split(","))
    for e in (1.0, 0.3):
        for ranks in (1, 2):
            sliding_face_collision(args, checks, e, ranks)
    results = []
    for rate in rates:
        run = common.run_tsunagi(args.tsunagi, args.work, "bagnold_%g" % rate,
                                 shear_options(rate, stiffness=args.stiffness, fraction=args.fraction), timeout=7200)
        m = common.read_csv(os.path.join(run, "monitor.csv"))
        steady = m["time"] * rate >= 5
        tau, tau_error = block_mean(m["shear_stress"][steady] / rate ** 2)
        pressure, pressure_error = block_mean(0.5 * (m["stress_xx"] + m["stress_yy"])[steady] / rate ** 2)
        results.append((rate, tau, tau_error, pressure, pressure_error, int(m["step"][-1])))
        print("  rate %g 1/s: %d steps, tau/rate^2 = %.4g +- %.2g, P/rate^2 = %.4g +- %.2g (N s^2/m), mu = %.3f" %
              (rate, m["step"][-1], tau, tau_error, pressure, pressure_error, tau / pressure))
        # Round-off gathers over the steps (3.5e6 at 5 1/s).
        checks.less("rate %g: |peculiar x momentum| / (M rate L_y)" % rate, peculiar_momentum(run, rate, 0.06), 1e-11)
    reference = results[-1]
    for rate, tau, tau_error, pressure, pressure_error, _ in results[:-1]:
        for name, value, error, ref, ref_error in (("tau", tau, tau_error, reference[1], reference[2]),
                                                   ("P", pressure, pressure_error, reference[3], reference[4])):
            ratio = value / ref
            sigma = ratio * math.hypot(error / value, ref_error / ref)
            print("  %s/rate^2 at %g against %g 1/s: ratio %.4f, standard error %.3f" % (name, rate, reference[0],
                                                                                      ratio, sigma))
            checks.less("Bagnold: |%s/rate^2 at %g / at %g - 1| (3 standard errors + 0.05 allowed)" %
                        (name, rate, reference[0]), abs(ratio - 1), 3 * sigma + 0.05)
    checks.figure("shear_bagnold", "Lees-Edwards shear of a 2D layer: stress over rate squared",
                  "shear rate (1/s)", "stress / rate^2 (N s^2/m)",
                  [("tau / rate^2", [r[0] for r in results], [r[1] for r in results], "o-"),
                   ("P / rate^2", [r[0] for r in results], [r[3] for r in results], "s-")],
                  xscale="log", png=os.path.join(args.work, "shear_bagnold.png"))

    for dim, rate in ((2, 500.0), (3, 200.0)):
        monitors = []
        for ranks in (1, 2):
            run = common.run_tsunagi(args.tsunagi, args.work, "ranks_%dd_%d" % (dim, ranks),
                                     shear_options(rate, dim, 2.0, [("-max_steps", "4000"),
                                                                    ("-dem_processors", "1,%d,1" % ranks)]),
                                     ranks=ranks)
            monitors.append(common.read_csv(os.path.join(run, "monitor.csv")))
            checks.less("%dD on %d rank(s): |peculiar x momentum| / (M rate L_y)" % (dim, ranks),
                        peculiar_momentum(run, rate, 0.06 if dim == 2 else 0.024), 1e-12)
        a, b = monitors
        rows = min(len(a["time"]), len(b["time"]))
        for column in ("kinetic_energy", "shear_stress", "stress_yy"):
            scale = np.abs(a[column][:rows]).max()
            checks.less("%dD, 1 against 2 ranks: max |%s difference| / max |%s|" % (dim, column, column),
                        float(np.abs(a[column][:rows] - b[column][:rows]).max() / scale), 1e-9)
    return checks.finish("Lees-Edwards shear and stress", started)


if __name__ == "__main__":
    common.main_wrapper(main)
