#!/usr/bin/env python3
"""Particle scenes through the tsunagi executable (serial DEM, normal contacts only).

1. Head-on collision of two glass spheres (Chung & Ooi 2011 test 1: R = 10 mm,
   E = 48 GPa, nu = 0.2, rho = 2800 kg/m3, +-10 m/s) with Tsuji damping: the rebound
   restitution equals the input e = 1, 0.5 within 1 % (time step 1 % of the contact time),
   and the total momentum stays zero to round-off.
2. A sphere thrown at a wall (no gravity) with e = 0.7 rebounds at 0.7 of its speed (1 %);
   Chung & Ooi test 3 (alumina on a plane at 3.9 m/s, e = 0.2 ... 1) likewise.
3. 1000 frictionless (-dem_contact_tangential none) elastic spheres with random velocities
   in a fully periodic box, 1e5 steps: the total energy (kinetic + elastic energy of the
   contacts) drifts < 1e-4 relative from the start at every output, and the momentum stays
   at its initial value to round-off (the pairs are found through periodic images).
4. Gravity: a sphere falls freely for 0.1 s: y(t) = y0 - g t^2/2 to 1e-9 m.
3b. The adaptive neighbour-list skin: soft spheres in the same box rebuild the list at least
   1.5 times less often than with the smallest skin fixed, with a skin of at most half a
   diameter, and end where the fixed-skin run ends (1e-7 m after 3000 steps).
5. Oblique impact on a wall in gross sliding (v_t/v_n = 5 > 3.5 mu (1+e)): rigid-body
   theory gives v_t' = v_t - mu (1+e) v_n and spin R w' = (5/2) mu (1+e) v_n (Chung & Ooi
   2011, eq. for the sliding regime), within 1 %; the spin turns the way that rolls forward.
"""
import json
import os
import random
import time

import h5py
import numpy as np

import common

GLASS = [("-dem_young", "4.8e10"), ("-dem_poisson", "0.2"), ("-dem_density", "2800")]


def write_particles(path, rows):
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()

    for e in (1.0, 0.5):
        path = os.path.join(args.work, "pair.csv")
        write_particles(path, [(0.05, 0.1, 0.1, 0.01, 10, 0, 0), (0.0705, 0.1, 0.1, 0.01, -10, 0, 0)])
        run = common.run_tsunagi(args.tsunagi, args.work, "pair_e%g" % e, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-gravity", "0,0,0"),
            ("-dem_restitution", repr(e)), ("-dem_dt_fraction", "0.01"), ("-dem_impact_speed", "20"),
            ("-end_time", "1e-3")] + GLASS)
        p = common.last_particles(run)
        v = p["velocity"][:, 0]
        checks.less("pair e=%g: |measured e - e| / e" % e, abs((v[1] - v[0]) / 20.0 - e) / e, 0.01)
        checks.less("pair e=%g: total momentum / initial |p| of one" % e, abs(v[0] + v[1]) / 10.0, 1e-12)

    path = os.path.join(args.work, "wall.csv")
    write_particles(path, [(0.02, 0.1, 0.1, 0.005, -2, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "wall", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-gravity", "0,0,0"), ("-dem_restitution", "0.7"),
        ("-dem_dt_fraction", "0.01"), ("-dem_impact_speed", "2"), ("-end_time", "0.02")] + GLASS)
    v = common.last_particles(run)["velocity"][0]
    checks.less("wall e=0.7: |v_out/v_in - e| / e", abs(v[0] / 2.0 - 0.7) / 0.7, 0.01)

    # Chung & Ooi (2011) test 3: an alumina sphere (E = 380 GPa, nu = 0.23, rho = 4000,
    # R = 2.5 mm) hits a plane at 3.9 m/s; the rebound restitution equals the input e.
    # (Their plane is cast iron; ours is rigid: with Tsuji damping e does not depend on the
    # stiffness, so the expected result is the same.)
    restitution = []
    for e in (0.2, 0.4, 0.6, 0.8, 1.0):
        path = os.path.join(args.work, "test3.csv")
        write_particles(path, [(0.1, 0.01, 0.1, 0.0025, 0, -3.9, 0)])
        run = common.run_tsunagi(args.tsunagi, args.work, "chung_ooi_3_e%g" % e, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-gravity", "0,0,0"), ("-dem_restitution", repr(e)),
            ("-dem_young", "3.8e11"), ("-dem_poisson", "0.23"), ("-dem_density", "4000"),
            # Tsuji's δ^(1/4) damping is not smooth at first touch: at e = 0.2 the rebound is
            # 1.4 % high with a step of 1/100 of the contact time, so use 1/200.
            ("-dem_dt_fraction", "0.005"), ("-dem_impact_speed", "3.9"), ("-end_time", "0.004")])
        v = common.last_particles(run)["velocity"][0]
        checks.less("Chung-Ooi test 3, e=%g: |e_out - e| / e" % e, abs(v[1] / 3.9 - e) / e, 0.01)
        restitution.append((e, v[1] / 3.9))
    checks.figure("restitution", "Chung & Ooi test 3: alumina sphere on a plane at 3.9 m/s, Hertz + Tsuji damping",
                  "restitution coefficient given", "rebound speed / impact speed",
                  [("Tsunagi", [r[0] for r in restitution], [r[1] for r in restitution], "o"),
                   ("the coefficient given", [0, 1], [0, 1], "k--")])

    rng = random.Random(7)
    rows = []
    length, radius, count = 0.1, 0.003, 1000
    while len(rows) < count:
        x = [rng.uniform(0, length) for _ in range(3)]
        ok = True
        for r in rows:
            d = [min(abs(x[c] - r[c]), length - abs(x[c] - r[c])) for c in range(3)]
            if sum(dc * dc for dc in d) < (2.2 * radius) ** 2:
                ok = False
                break
        if ok:
            rows.append((x[0], x[1], x[2], radius, rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)))
    path = os.path.join(args.work, "gas.csv")
    write_particles(path, rows)
    mass = 4.0 / 3.0 * np.pi * radius ** 3 * 2800.0
    energy0 = mass * sum(0.5 * (r[4] ** 2 + r[5] ** 2 + r[6] ** 2) for r in rows)
    momentum0 = mass * np.array([sum(r[4 + c] for r in rows) for c in range(3)])
    run = common.run_tsunagi(args.tsunagi, args.work, "periodic_gas", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,%r,%r,%r" % (length, length, length)), ("-dem_periodic", "x,y,z"),
        ("-gravity", "0,0,0"), ("-dem_restitution", "1"), ("-dem_dt_fraction", "0.02"),
        ("-dem_contact_tangential", "none"), ("-dem_impact_speed", "3.5"), ("-max_steps", "100000"),
        ("-end_time", "1"), ("-output_every", "0.001")] + GLASS, timeout=900)
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    total = monitor["kinetic_energy"] + monitor["elastic_energy"]
    drift = np.abs(total / energy0 - 1)
    print("  periodic gas: %d steps, %d outputs, contacts in force at the outputs: %d to %d"
          % (monitor["step"][-1], len(total), monitor["contacts"].min(), monitor["contacts"].max()))
    checks.at_least("periodic gas: steps", int(monitor["step"][-1]), 100000)
    checks.less("periodic gas: max |total energy / E0 - 1| over the outputs", float(drift.max()), 1e-4)
    momentum = mass * common.last_particles(run)["velocity"].sum(axis=0)
    checks.less("periodic gas: |momentum change| / (N m v)", float(np.abs(momentum - momentum0).max()) /
                (count * mass), 1e-12)
    p = common.last_particles(run)
    inside = bool(np.all((p["position"] >= 0) & (p["position"] < length)))
    checks.less("periodic gas: particles outside the periodic box (0 = none)", 0 if inside else 1, 0.5)
    checks.less("periodic gas: particle count lost", count - len(p["id"]), 0.5)

    # 3b. The adaptive skin: the same gas of soft spheres (E = 1 MPa: a 75 times longer step),
    # where the step times the speed is a large share of the smallest skin (a tenth of the
    # diameter). The default skin, chosen at each build for about 20 steps of the fastest
    # particle, rebuilds the list less often than that smallest skin fixed (-dem_skin), and
    # the two runs agree: every contact was found in both. (Round-off from the lists' other
    # summation order grows to about 1e-9 m over these collisions; a missed contact shows
    # as an overlap's worth, about 1e-5 m: the tolerance 1e-7 m lies between.)
    soft = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,%r,%r,%r" % (length, length, length)), ("-dem_periodic", "x,y,z"),
            ("-gravity", "0,0,0"), ("-dem_restitution", "1"), ("-dem_dt_fraction", "0.02"),
            ("-dem_contact_tangential", "none"), ("-dem_impact_speed", "3.5"), ("-max_steps", "3000"),
            ("-end_time", "10"), ("-output_every", "10"), ("-dem_young", "1e6"), ("-dem_poisson", "0.2"),
            ("-dem_density", "2800")]
    smallest = 0.2 * radius
    runs = {}
    for label, extra in (("adaptive", []), ("fixed", [("-dem_skin", repr(smallest))])):
        run = common.run_tsunagi(args.tsunagi, args.work, "soft_gas_" + label, soft + extra)
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)["particles"]
        runs[label] = (common.last_particles(run), 3000.0 / summary["neighbor_list_builds"], summary["mean_skin_m"])
        print("  soft gas, %s skin: %.1f steps per list build, mean skin %.3g m (%.2f d)"
              % (label, runs[label][1], runs[label][2], runs[label][2] / (2 * radius)))
    checks.at_least("soft gas: steps per build, adaptive / fixed smallest skin", runs["adaptive"][1] / runs["fixed"][1], 1.5)
    checks.less("soft gas: adaptive mean skin / d (at most 0.5)", runs["adaptive"][2] / (2 * radius), 0.5 + 1e-12)
    checks.less("soft gas: fixed skin / smallest skin - 1", abs(runs["fixed"][2] / smallest - 1), 1e-12)
    checks.less("soft gas: max |x_adaptive - x_fixed| after 3000 steps (m)",
                float(np.abs(runs["adaptive"][0]["position"] - runs["fixed"][0]["position"]).max()), 1e-7)

    path = os.path.join(args.work, "fall.csv")
    write_particles(path, [(0.1, 0.15, 0.1, 0.005, 0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "fall", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-end_time", "0.1")] + GLASS)
    y = common.last_particles(run)["position"][0][1]
    problems = common.xdmf_problems(run, "particles.xmf")
    for p in problems:
        print("  " + p)
    checks.less("particles.xmf: datasets missing or misshapen", len(problems), 0.5)
    checks.less("free fall: |y - (y0 - g t^2/2)| (m)", abs(y - (0.15 - 0.5 * 9.81 * 0.01)), 1e-9)
    mu, e, vn, vt, radius = 0.3, 0.9, 1.0, 5.0, 0.005
    path = os.path.join(args.work, "oblique.csv")
    write_particles(path, [(0.05, 0.0052, 0.1, radius, vt, -vn, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "oblique", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-gravity", "0,0,0"), ("-dem_restitution", repr(e)),
        ("-dem_friction", repr(mu)), ("-dem_dt_fraction", "0.01"), ("-dem_impact_speed", "1"),
        ("-end_time", "0.002")] + GLASS)
    p = common.last_particles(run, ("velocity", "angular_velocity"))
    spin = p["angular_velocity"][0]
    v = p["velocity"][0]
    impulse = mu * (1 + e) * vn
    checks.less("oblique: rebound v_n / (e v_n) - 1", abs(v[1] / (e * vn) - 1), 0.01)
    checks.less("oblique: |v_t' - (v_t - mu(1+e)v_n)| / mu(1+e)v_n", abs(v[0] - (vt - impulse)) / impulse, 0.01)
    checks.less("oblique: |R w_z + 2.5 mu(1+e)v_n| / 2.5 mu(1+e)v_n", abs(radius * spin[2] + 2.5 * impulse) / (2.5 * impulse), 0.01)
    # 6. An oblique frictional collision of two spheres: linear and angular momentum (about
    # the origin, with spin I w, I = 2/5 m R^2) are conserved to round-off, and spin appears.
    path = os.path.join(args.work, "oblique_pair.csv")
    write_particles(path, [(0.05, 0.1, 0.1, 0.01, 10, 0, 0), (0.0705, 0.108, 0.1, 0.01, -10, 1, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "oblique_pair", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,0.2,0.2,0.2"), ("-gravity", "0,0,0"), ("-dem_restitution", "0.8"),
        ("-dem_friction", "0.3"), ("-dem_dt_fraction", "0.01"), ("-dem_impact_speed", "20"),
        ("-end_time", "1e-3")] + GLASS)
    mass = 4.0 / 3.0 * np.pi * 0.01 ** 3 * 2800.0
    with h5py.File(os.path.join(run, "particles_000000.h5"), "r") as f0, \
            h5py.File(os.path.join(run, "particles_000001.h5"), "r") as f1:
        def momenta(f):
            x, v, w = (np.array(f[k]) for k in ("position", "velocity", "angular_velocity"))
            return mass * v.sum(axis=0), (mass * np.cross(x, v) + 0.4 * mass * 0.01 ** 2 * w).sum(axis=0), w
        p0, l0, _ = momenta(f0)
        p1, l1, w1 = momenta(f1)
    scale_p, scale_l = mass * 10.0, mass * 10.0 * 0.1
    checks.less("oblique pair: linear momentum change / m v", float(np.abs(p1 - p0).max()) / scale_p, 1e-12)
    checks.less("oblique pair: angular momentum change / m v L", float(np.abs(l1 - l0).max()) / scale_l, 1e-12)
    checks.at_least("oblique pair: spin R|w| / |v| produced", float(np.abs(w1[:, 2]).max()) * 0.01 / 10.0, 1e-3)
    # 7. Rolling resistance: a sphere launched along a floor first slides, then rolls at 5/7
    # of its speed and slows at a = (5/7) mu_r g (constant torque mu_r R F_n, I = 2/5 m R^2).
    mu_r, radius = 0.05, 0.005
    path = os.path.join(args.work, "roll.csv")
    write_particles(path, [(0.02, radius, 0.1, radius, 1.0, 0, 0)])
    run = common.run_tsunagi(args.tsunagi, args.work, "rolling", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,1,0.2,0.2"), ("-dem_contact_rolling", "constant"),
        ("-dem_rolling_friction", repr(mu_r)), ("-dem_friction", "0.3"), ("-dem_restitution", "0.5"),
        ("-end_time", "0.8"), ("-output_every", "0.1")] + GLASS, timeout=600)
    speeds = []
    for index in (3, 7):
        with h5py.File(os.path.join(run, "particles_%06d.h5" % index), "r") as f:
            speeds.append(float(np.array(f["velocity"])[0][0]))
    deceleration = (speeds[0] - speeds[1]) / 0.4
    expected = 5.0 / 7.0 * mu_r * 9.81
    print("  rolling: v(0.3 s) = %.4f m/s, v(0.7 s) = %.4f m/s" % tuple(speeds))
    checks.less("rolling: |deceleration / (5/7 mu_r g) - 1|", abs(deceleration / expected - 1), 0.02)
    return checks.finish("Particle scenes (serial DEM)", started)


if __name__ == "__main__":
    common.main_wrapper(main)
