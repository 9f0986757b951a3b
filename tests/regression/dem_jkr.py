#!/usr/bin/env python3
"""Adhesive elastic contacts (-dem_contact_normal jkr, dmt): pull-off forces and the JKR sticking velocity.

Spheres of R = 50 um, rho = 2500 kg/m3, E = 1e8 Pa, nu = 0.3, no friction.
1. JKR sticking velocity. Two equal spheres meet head-on at relative speed v with no damping
   (e = 1). Along the JKR curve (contact/jkr.h) the pair snaps in at delta = 0 and, once
   touched, separates only at delta_c = -3 a_c^2/R*: the work
   W = -integral_{delta_c}^{0} F d(delta) is lost in every impact, which is the energy balance of
   Thornton & Ning (1998, Powder Technol. 99:154) for elastic adhesive spheres. So the pair
   sticks below v_s = sqrt(2 W / m*) and otherwise rebounds with e(v) = sqrt(1 - (v_s/v)^2).
   W is integrated here from the JKR equations (Johnson 1985), independently of the code:
   v_s = 1.0348 (F_c^5 / (E*^2 R* m*^3))^(1/6) with F_c = (3/2) pi w R*. (Thornton & Ning's
   closed form was not available here to compare its prefactor.) Checks: v_s of the runs
   (bisection over runs) within 1.5 % and e(v) at 1.2-4 v_s within 1 % (time-step error at
   -dem_dt_fraction 0.002: 0.2-0.4 %, measured against 0.0002, which converges to 7e-5),
   the same e(v) with the default Mindlin friction on (head-on: no tangential load).
2. Pull-off. A sphere hangs under the top face of the box (rigid wall: E* = E/(1 - nu^2),
   R* = R), pulled off by gravity g with Tsuji damping e = 0.05 so that it settles without
   overshoot: with JKR it holds at m g = 0.99 F_c and comes off at 1.01 F_c,
   F_c = (3/2) pi w R*; with DMT the same at 0.97 and 1.03 of F_c = 2 pi w R* (its pull
   drops to zero at delta = 0, so it is tested with a wider margin for the damping's overshoot).
Writes jkr_restitution.png: e(v) of the runs against the energy balance.
"""
import math
import os
import time

import common

R, RHO, YOUNG, POISSON = 5e-5, 2500.0, 1e8, 0.3
MASS = 4.0 / 3.0 * math.pi * R ** 3 * RHO
BOX = 40 * R
WORK = 0.1  # J/m^2, the impacts


def pair_constants():
    """(E*, R*, m*) of two equal spheres."""
    return YOUNG / (2 * (1 - POISSON ** 2)), R / 2, MASS / 2


def jkr_separation_work(e_star, r_star, w):
    """-integral_{delta_c}^{0} F d(delta) along the JKR curve, in the contact radius a."""
    def force(a):
        return 4 * e_star * a ** 3 / (3 * r_star) - math.sqrt(8 * math.pi * w * e_star * a ** 3)

    def d_delta(a):
        return 2 * a / r_star - 0.5 * math.sqrt(2 * math.pi * w / (e_star * a))
    a_c = (math.pi * w * r_star ** 2 / (8 * e_star)) ** (1 / 3)
    a_0 = (2 * math.pi * w * r_star ** 2 / e_star) ** (1 / 3)  # delta = 0
    n = 100000
    h = (a_0 - a_c) / n
    return -sum(force(a_c + (i + 0.5) * h) * d_delta(a_c + (i + 0.5) * h) for i in range(n)) * h


def hertz_time(v):
    e_star, r_star, m_star = pair_constants()
    return 2.87 * (m_star ** 2 / (r_star * e_star ** 2 * v)) ** 0.2


def base_options(law, w):
    return [("-particles", None), ("-dem_source", "file"), ("-dem_domain", "0,0,0,%r,%r,%r" % (BOX, BOX, BOX)),
            ("-dem_density", repr(RHO)), ("-dem_young", repr(YOUNG)), ("-dem_poisson", repr(POISSON)),
            ("-dem_contact_normal", law), ("-dem_adhesion_work", repr(w)), ("-quiet", None)]


def impact(args, label, v, extra=()):
    """(e_out, stuck) of a head-on impact at relative speed v, undamped JKR."""
    path = os.path.join(args.work, "pair_%s.csv" % label)
    gap = 1e-8  # inside delta_c: the pair must not feel it before it touches
    common.write_head_on_pair(path, R, BOX, gap, v)
    end = gap / v + 40 * hertz_time(v)
    run = common.run_tsunagi(args.tsunagi, args.work, "impact_" + label, base_options("jkr", WORK) + [
        ("-dem_source_file", path), ("-gravity", "0,0,0"), ("-dem_restitution", "1"),
        ("-dem_dt_fraction", "0.002"), ("-dem_impact_speed", repr(v)), ("-end_time", repr(end)),
        ("-output_every", repr(end)), ("-monitor_every", repr(end / 40))] + list(extra))
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    assert max(monitor["contacts"]) > 0, "%s: the spheres never touched at %g m/s" % (label, v)
    if monitor["contacts"][-1] > 0:
        return 0.0, True
    return math.sqrt(monitor["kinetic_energy"][-1] / monitor["kinetic_energy"][0]), False


def sticking_velocity(args, lo, hi, tolerance=2e-3):
    assert impact(args, "vs", lo)[1] and not impact(args, "vs", hi)[1], "v_s not in [%g, %g] m/s" % (lo, hi)
    while hi / lo > 1 + tolerance:
        mid = math.sqrt(lo * hi)
        if impact(args, "vs", mid)[1]:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def hangs(args, law, w, fraction):
    """Whether a sphere under the top face stays there with m g = fraction x the pull-off force."""
    e_star = YOUNG / (1 - POISSON ** 2)
    pull_off = (1.5 if law == "jkr" else 2.0) * math.pi * w * R
    kappa = 4.0 / 3.0 * e_star * math.sqrt(R)
    # DMT starts below its equilibrium overlap (the Hertz part carrying 0.5 % of F_c), so the
    # damped motion goes into the wall first; JKR's curve holds on either side of δ = 0.
    overlap = 1e-9 if law == "jkr" else (0.005 * pull_off / kappa) ** (2 / 3)
    path = os.path.join(args.work, "hang.csv")
    common.write_particle_file(path, [(BOX / 2, BOX / 2, BOX - R + overlap, R)])
    end = 2e-3
    run = common.run_tsunagi(args.tsunagi, args.work, "hang_%s_%g" % (law, fraction), base_options(law, w) + [
        ("-dem_source_file", path), ("-dem_source_overlap", "1e-4"),
        ("-gravity", "0,0,%r" % (-fraction * pull_off / MASS)), ("-dem_restitution", "0.05"),
        ("-dem_contact_tangential", "none"), ("-dem_dt_fraction", "0.01"), ("-end_time", repr(end)),
        ("-output_every", repr(end)), ("-monitor_every", repr(end / 20))])
    z = common.last_particles(run, ("position",))["position"][0, 2]
    return z > BOX - 1.01 * R


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()

    e_star, r_star, m_star = pair_constants()
    f_c = 1.5 * math.pi * WORK * r_star
    work = jkr_separation_work(e_star, r_star, WORK)
    v_s = math.sqrt(2 * work / m_star)
    prefactor = v_s / (f_c ** 5 / (e_star ** 2 * r_star * m_star ** 3)) ** (1 / 6)
    print("  JKR pair: F_c = %.4g N, W = %.4g J, v_s = %.5g m/s = %.4f (F_c^5/(E*^2 R* m*^3))^(1/6)"
          % (f_c, work, v_s, prefactor))
    measured = sticking_velocity(args, 0.9 * v_s, 1.1 * v_s)
    print("  v_s of the runs %.5g m/s (%.4f of the energy balance)" % (measured, measured / v_s))
    checks.less("jkr: |v_s runs / energy balance - 1|", abs(measured / v_s - 1), 0.015)

    speeds = [f * v_s for f in (1.2, 1.5, 2, 4)]
    runs = [impact(args, "e%d" % k, v)[0] for k, v in enumerate(speeds)]
    theory = [math.sqrt(1 - (v_s / v) ** 2) for v in speeds]
    for v, e, t in zip(speeds, runs, theory):
        print("  v = %.4g v_s: e %.5f, energy balance %.5f" % (v / v_s, e, t))
    checks.less("jkr: |e(v) runs - sqrt(1 - (v_s/v)^2)|, worst over 1.2-4 v_s",
                max(abs(e - t) for e, t in zip(runs, theory)), 0.01)
    friction = impact(args, "mindlin", speeds[1], [("-dem_contact_tangential", "mindlin"), ("-dem_friction", "0.3")])[0]
    checks.less("jkr with Mindlin friction, head-on: |e - frictionless e| at 1.5 v_s", abs(friction - runs[1]), 1e-6)

    w_hang = 1e-4  # pull-off at g of about 18 (jkr) and 24 (dmt) m/s^2
    for law, margin in (("jkr", 0.01), ("dmt", 0.03)):
        holds, falls = hangs(args, law, w_hang, 1 - margin), not hangs(args, law, w_hang, 1 + margin)
        print("  %s: holds at %.2f F_c: %s; comes off at %.2f F_c: %s" % (law, 1 - margin, holds, 1 + margin, falls))
        checks.less("%s: held at m g = %.2f of the pull-off force (0: yes)" % (law, 1 - margin), 0 if holds else 1, 0.5)
        checks.less("%s: off at m g = %.2f of the pull-off force (0: yes)" % (law, 1 + margin), 0 if falls else 1, 0.5)

    ratio = [v / v_s for v in speeds]
    fine = [1.02 + 0.02 * k for k in range(150)]
    checks.figure("jkr_restitution", "Two JKR spheres, undamped: rebound against impact speed",
                  "impact speed / v_s of the energy balance", "e",
                  [("runs", ratio, runs, "o"), ("sqrt(1 - (v_s/v)^2)", fine, [math.sqrt(1 - 1 / x ** 2) for x in fine],
                                               "k--"),
                   ("v_s of the runs", [measured / v_s] * 2, [0, 1], "-")],
                  png=os.path.join(args.work, "jkr_restitution.png"))
    return checks.finish("Adhesive elastic contacts: JKR sticking velocity, JKR and DMT pull-off", started)


if __name__ == "__main__":
    common.main_wrapper(main)
