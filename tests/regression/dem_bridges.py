#!/usr/bin/env python3
"""Liquid bridges (issue 8): capillary force, rupture, lubrication, liquid conservation.

Two equal spheres (R = 1 mm, rho = 2500 kg/m3) meet head-on at relative speed v, no gravity,
a linear spring k = 1e4 N/m without damping (e = 1), no friction. A bridge of volume V forms
when they touch and breaks at the Lian distance s_c = (1 + theta/2) V^(1/3).

1. Capillary force and rupture, no lubrication. The bridge's force is conservative and the
   contact elastic, so the pair leaves with v_out^2 = v^2 - (2/m*) W, W = integral of F(s)
   from 0 to s_c (the bridge's work; in contact F is constant and gives back what it took).
   F is written here on its own: Rabinovich et al. 2005 through the wetted-edge gap
   H = s sqrt(1 + 2V/(pi R s^2)) (d_sp = (H - s)/2, alpha = sqrt((H - s)/R)), Lambert et al.
   2008 its first term; W by Simpson's rule. Checks: |v^2 - v_out^2| against (2/m*) W within
   0.2 % at 1.3 and 2 v_c (theta = 0 and 30 degrees, Rabinovich and Lambert); the pair stays
   bound at 0.97 v_c and escapes at 1.03 v_c. A rupture at another distance, or R* in place
   of 2R*, changes W by far more.
2. Lubrication: the same impact with the bridge's viscous force F_N = 6 pi mu R*^2 v_n / s
   (s floored at 0.01 R*, its value in contact too), Newtonian and power-law (n = 0.6, the
   prefactor C(n) = pi 2^(3(n+1)/2) ((2n+1)/(2n))^n B((n+3)/2, (3n-1)/2) written here on its
   own): v_out of the runs against an RK4 solution of the pair's relative motion (that of 3,
   without sliding or spin: m* s'' = f(s, s')) through approach, contact and separation,
   within 0.5 %.
3. Shear lubrication: the same impact with a tangential relative speed u = 0.3 v (each sphere
   +-u/2 across the line of centres), frictionless contact, -dem_lubrication_shear: the
   sliding of the surfaces w is resisted by F_T = C_T w (Goldman-Cox-Brenner for the
   Newtonian liquid; for power-law liquids, n = 0.6 and 1.5, the film-integral form of
   contact/liquid_bridge.h, 6 pi (8/15) K R* w^n I_n(s), written here on its own), which
   also spins both spheres; they start spinning at +-0.3 v/R about z, which the rolling
   torque M_R = C_R (w0 - w1) resists (Goldman-Cox-Brenner; M_R = 8 pi (2/5) K R*^2
   (R* w_r)^n I_n(s) for the power-law liquids). The relative motion in the plane (gap, tilt
   of the line of centres, relative velocity, the sum and the difference of the spins) by
   RK4; the runs' change of the relative velocity across the line, the sum of the
   spins and the change of their difference after the rupture within 0.5 % of it.
   (The across-line speed changes by the tilt of the line of centres too: its error is taken
   against the part the shear lubrication adds.) For the power-law liquids the same RK4 with
   another plausible form, Goldman et al.'s at the gap's viscosity K (w/s)^(n-1), differs by
   over 10 tolerances: the checks tell the forms apart.
4. Liquid: 216 wet particles (-dem_liquid_content) in a periodic box with random velocities
   form and break bridges; liquid on the particles + in the bridges stays at its initial
   total within 1e-12 relative at every monitor row, on 1 and 2 ranks, and the two runs'
   bridge counts and kinetic energies agree to 1e-9 over the first 6 ms (later the gas's
   chaos has grown their round-off difference past that).
"""
import math
import os
import time

import numpy as np

import common

R, RHO = 1e-3, 2500.0
MASS = 4.0 / 3.0 * math.pi * R ** 3 * RHO
M_STAR = MASS / 2
R_STAR = R / 2
K_SPRING = 1e4
GAMMA = 0.072
VOLUME = 1e-12  # m3: 1e-3 R^3
GAP = 1e-7  # initial surface gap (m)
BOX = 0.04


def capillary(s, theta, law):
    """The capillary force (N) at gap s >= 0 between equal spheres of radius R (= 2 R*)."""
    if s <= 0:
        # The limit s -> 0: H -> sqrt(2V/(pi R)), d_sp = H/2, alpha = sqrt(H/R).
        h, s = math.sqrt(2 * VOLUME / (math.pi * R)), 0.0
    else:
        h = s * math.sqrt(1 + 2 * VOLUME / (math.pi * R * s * s))
    d_sp = 0.5 * (h - s)
    first = 2 * math.pi * R * GAMMA * math.cos(theta) / (1 + s / (2 * d_sp))
    if law == "lambert":
        return first
    alpha = math.sqrt((h - s) / R)
    return first + 2 * math.pi * R * GAMMA * math.sin(alpha) * math.sin(theta + alpha)


def rupture(theta):
    return (1 + theta / 2) * VOLUME ** (1.0 / 3.0)


def bridge_work(theta, law, n=20000):
    """Simpson's rule for the integral of F over [0, s_c]."""
    s_c = rupture(theta)
    s = np.linspace(0, s_c, 2 * n + 1)
    f = np.array([capillary(x, theta, law) for x in s])
    return s_c / (6 * n) * (f[0] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum() + f[-1])


def impact(args, label, v, bridge_options, end):
    """(v_out = u1 - u0 at the end, bridges at the end) of one impact at relative speed v."""
    path = os.path.join(args.work, "pair_%s.csv" % label)
    common.write_head_on_pair(path, R, BOX, GAP, v)
    run = common.run_tsunagi(args.tsunagi, args.work, "bridge_" + label, [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,%r,%r,%r" % (BOX, BOX, BOX)), ("-gravity", "0,0,0"), ("-dem_density", repr(RHO)),
        ("-dem_contact_normal", "linear"), ("-dem_stiffness", repr(K_SPRING)), ("-dem_restitution", "1"),
        ("-dem_cohesion", "liquid_bridge"), ("-dem_bridge_volume", repr(VOLUME)), ("-dem_dt_fraction", "0.002"),
        ("-end_time", repr(end)), ("-output_every", repr(end)), ("-monitor_every", repr(end / 50)),
        ("-quiet", None)] + bridge_options)
    u = common.last_particles(run, ("velocity",))["velocity"][:, 0]
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    return u[1] - u[0], int(monitor["liquid_bridges"][-1])


def power_law_prefactor(n):
    beta = math.gamma((n + 3) / 2) * math.gamma((3 * n - 1) / 2) / math.gamma(2 * n + 1)
    return math.pi * 2 ** (1.5 * (n + 1)) * ((2 * n + 1) / (2 * n)) ** n * beta


def lubrication_case(args, checks, label, v, options, lubrication):
    """lubrication(s_eff, s') the viscous force, repulsive positive. The RK4 is the planar one
    of the sliding case with neither sliding nor spin: the pair moves along the line only."""
    no_shear = lambda s, w: 0.0  # noqa: E731
    expected = sliding_motion(v, 0.0, 0.0, lubrication, no_shear, no_shear, 2e-8)[0][0]
    measured, bridges = impact(args, label, v, options, 0.006)
    print("  %s: v = %.4g m/s, v_out %.6g m/s, RK4 %.6g m/s" % (label, v, measured, expected))
    checks.less("%s: |v_out / RK4 - 1|" % label, abs(measured / expected - 1), 5e-3)
    checks.less("%s: bridges left after the pair separated" % label, bridges, 0.5)


def film_integral(s, edge, n):
    """The integral of h^-n from s to edge (0 beyond it)."""
    if s >= edge:
        return 0.0
    if n == 1:
        return math.log(edge / s)
    return (s ** (1 - n) - edge ** (1 - n)) / (n - 1)


def sliding_coefficient(s, w, n, k):
    """C_T = F_T / w (N s/m): Goldman et al.'s at n = 1, the film-integral form otherwise."""
    if n == 1:
        return 6 * math.pi * k * R_STAR * max(8.0 / 15.0 * math.log(R_STAR / s) + 0.9588, 0.0)
    if w <= 0:
        return 0.0
    edge = R_STAR * math.exp(0.9588 * 15 / 8)
    return 6 * math.pi * 8.0 / 15.0 * k * R_STAR * w ** (n - 1) * film_integral(s, edge, n)


def rolling_coefficient(s, rate, n, k):
    """C_R = M_R / omega_r (N m s): Goldman et al.'s at n = 1, the film-integral form otherwise."""
    if n == 1:
        return 8 * math.pi * k * R_STAR ** 3 * max(0.4 * math.log(R_STAR / s) + 0.3817, 0.0)
    if rate <= 0:
        return 0.0
    edge = R_STAR * math.exp(0.3817 * 2.5)
    return 8 * math.pi * 0.4 * k * R_STAR ** 3 * (R_STAR * rate) ** (n - 1) * film_integral(s, edge, n)


def sliding_motion(v, u, spin0, lubrication, coefficient, rolling, dt):
    """RK4 of the pair's relative motion in the x-y plane from a gap GAP along x, closing at v
    and sliding at -u across, spinning (about z) at +-spin0/2: relative position r and velocity
    g of sphere 1 from sphere 0, the sum O of their spins and their difference D = w0 - w1.
    coefficient(s, w) is C_T, rolling(s, |D|) C_R. The sliding force's torque is the same on
    both spheres (the pair is symmetric about the middle of the contact), so it turns O only;
    the rolling torque turns D only. Returns (g, O, D) once the bridge has broken."""
    inertia = 0.4 * MASS * R * R
    s_min, s_c, f_cap0 = 0.01 * R_STAR, rupture(0.0), capillary(0.0, 0.0, "rabinovich")
    state = np.array([2 * R + GAP, 0.0, -v, -u, 0.0, spin0])
    bridged = False

    def rate(y):
        rx, ry, gx, gy, spin, twist = y
        d = math.hypot(rx, ry)
        nx, ny, s = rx / d, ry / d, d - 2 * R
        if s >= 0 and not bridged:
            return np.array([gx, gy, 0.0, 0.0, 0.0, 0.0])
        approach = -(gx * nx + gy * ny)
        if s < 0:
            f_n = K_SPRING * (-s) - f_cap0 + lubrication(s_min, -approach)
        else:
            f_n = -capillary(s, 0.0, "rabinovich") + lubrication(max(s, s_min), -approach)
        lever = R + 0.5 * s  # to the middle of the gap (or of the overlap)
        # Sliding of 1's surface over 0's: g - lever O (z x n), its part across n.
        slip_x, slip_y = gx + lever * spin * ny, gy - lever * spin * nx
        along = slip_x * nx + slip_y * ny
        slide_x, slide_y = slip_x - along * nx, slip_y - along * ny
        c_t = coefficient(max(s, s_min), math.hypot(slide_x, slide_y))
        f_x, f_y = f_n * nx - c_t * slide_x, f_n * ny - c_t * slide_y
        torque = -lever * (nx * (-c_t * slide_y) - ny * (-c_t * slide_x))  # on each sphere
        c_r = rolling(max(s, s_min), abs(twist))
        return np.array([gx, gy, f_x / M_STAR, f_y / M_STAR, 2 * torque / inertia, -2 * c_r * twist / inertia])

    for _ in range(10 ** 7):
        s = math.hypot(state[0], state[1]) - 2 * R
        if s < 0:
            bridged = True
        if bridged and s > s_c:
            return state[2:4], state[4], state[5]
        k1 = rate(state)
        k2 = rate(state + 0.5 * dt * k1)
        k3 = rate(state + 0.5 * dt * k2)
        k4 = rate(state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    raise RuntimeError("the pair did not separate")


def sliding_case(args, checks, label, v, options, lubrication, n, k):
    u, spin0 = 0.3 * v, 0.3 * v / R
    path = os.path.join(args.work, "sliding_%s.csv" % label)
    x0, x1 = 0.5 * BOX - R - GAP / 2, 0.5 * BOX + R + GAP / 2
    common.write_particle_file(path, [(x0, 0.5 * BOX, 0.5 * BOX, R, 0.5 * v, 0.5 * u, 0, 0, 0, 0.5 * spin0),
                                      (x1, 0.5 * BOX, 0.5 * BOX, R, -0.5 * v, -0.5 * u, 0, 0, 0, -0.5 * spin0)],
                               "x,y,z,r,vx,vy,vz,wx,wy,wz")
    end = 0.006
    run = common.run_tsunagi(args.tsunagi, args.work, "sliding_" + label, [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,%r,%r,%r" % (BOX, BOX, BOX)), ("-gravity", "0,0,0"), ("-dem_density", repr(RHO)),
        ("-dem_contact_normal", "linear"), ("-dem_stiffness", repr(K_SPRING)), ("-dem_restitution", "1"),
        ("-dem_cohesion", "liquid_bridge"), ("-dem_bridge_volume", repr(VOLUME)), ("-dem_dt_fraction", "0.002"),
        ("-dem_lubrication_shear", "true"), ("-end_time", repr(end)), ("-output_every", repr(end)),
        ("-monitor_every", repr(end / 50)), ("-quiet", None)] + options)
    last = common.last_particles(run, ("velocity", "angular_velocity"))
    g = last["velocity"][1, :2] - last["velocity"][0, :2]
    spin = last["angular_velocity"][0, 2] + last["angular_velocity"][1, 2]
    twist = last["angular_velocity"][0, 2] - last["angular_velocity"][1, 2]
    bridges = int(common.read_csv(os.path.join(run, "monitor.csv"))["liquid_bridges"][-1])

    def motion(c_t, c_r):
        return sliding_motion(v, u, spin0, lubrication, c_t, c_r, 2e-8)

    g_rk4, spin_rk4, twist_rk4 = motion(lambda s, w: sliding_coefficient(s, w, n, k),
                                        lambda s, w: rolling_coefficient(s, w, n, k))
    g_dry, _, _ = motion(lambda s, w: 0.0, lambda s, w: 0.0)
    # Another plausible form: Goldman et al.'s with the viscosity K (rate)^(n-1) of the gap,
    # the rate w/s sliding and R* |D|/s rolling.
    g_other, spin_other, twist_other = motion(
        lambda s, w: sliding_coefficient(s, w, 1, k) * (w / s) ** (n - 1) if w > 0 else 0.0,
        lambda s, w: rolling_coefficient(s, w, 1, k) * (R_STAR * w / s) ** (n - 1) if w > 0 else 0.0)
    # The across-line speed changes by the tilt of the line of centres too: errors are taken
    # against what the shear lubrication adds (the RK4's change less the one without it).
    change, change_rk4, change_dry, change_other = g[1] + u, g_rk4[1] + u, g_dry[1] + u, g_other[1] + u
    lubricated = change_rk4 - change_dry
    rolled, rolled_rk4, rolled_other = twist - spin0, twist_rk4 - spin0, twist_other - spin0
    print("  %s sliding: across-line speed change %.6g m/s (RK4 %.6g, without shear lubrication %.6g, with the gap's "
          "viscosity %.6g); spins' sum %.6g 1/s (RK4 %.6g, with the gap's viscosity %.6g), change of their "
          "difference %.6g 1/s (RK4 %.6g, %.6g); v_out along x %.6g (RK4 %.6g)" %
          (label, change, change_rk4, change_dry, change_other, spin, spin_rk4, spin_other, rolled, rolled_rk4,
           rolled_other, g[0], g_rk4[0]))
    tolerance = 5e-3
    checks.less("%s sliding: |change of the across-line speed - RK4| / the shear lubrication's part" % label,
                abs(change - change_rk4) / abs(lubricated), tolerance)
    checks.less("%s sliding: |sum of the spins / RK4 - 1|" % label, abs(spin / spin_rk4 - 1), tolerance)
    checks.less("%s sliding: |change of the spins' difference (rolling) / RK4 - 1|" % label,
                abs(rolled / rolled_rk4 - 1), tolerance)
    checks.less("%s sliding: |v_out along x / RK4 - 1|" % label, abs(g[0] / g_rk4[0] - 1), tolerance)
    checks.less("%s sliding: bridges left after the pair separated" % label, bridges, 0.5)
    # The checks' power: without shear lubrication the spins' sum stays 0, their difference
    # keeps spin0 and the speed misses all of its part; for a power-law liquid, Goldman et
    # al.'s forms at the gap's viscosity miss by more than 10 tolerances too.
    if n != 1:
        sliding_miss = min(abs(change_other - change_rk4) / abs(lubricated), abs(spin_other / spin_rk4 - 1))
        checks.at_least("%s sliding: Goldman et al. at the gap's viscosity against RK4, in tolerances" % label,
                        sliding_miss / tolerance, 10)
        checks.at_least("%s rolling: Goldman et al. at the gap's viscosity against RK4, in tolerances" % label,
                        abs(rolled_other / rolled_rk4 - 1) / tolerance, 10)


def write_gas(path, count_per_side, length, speed, seed):
    rng = np.random.default_rng(seed)
    spacing = length / count_per_side
    rows = []
    for i in range(count_per_side):
        for j in range(count_per_side):
            for k in range(count_per_side):
                v = rng.normal(0, speed, 3)
                rows.append(((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing, R, v[0], v[1], v[2]))
    common.write_particle_file(path, rows, "x,y,z,r,vx,vy,vz")


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    theta30 = math.radians(30)
    # 1. Energy of the bridge.
    for label, theta, law in [("rabinovich", 0.0, "rabinovich"), ("rabinovich30", theta30, "rabinovich"),
                              ("lambert", 0.0, "lambert")]:
        work = bridge_work(theta, law)
        v_c = math.sqrt(2 * work / M_STAR)
        options = [("-dem_lubrication", "none"), ("-dem_capillary", law),
                   ("-dem_contact_angle", repr(math.degrees(theta)))]
        print("  %s: W = %.6g J, s_c = %.6g m, v_c = %.5g m/s" % (label, work, rupture(theta), v_c))
        for factor in (1.3, 2.0):
            v = factor * v_c
            v_out, bridges = impact(args, "%s_%g" % (label, factor), v, options, 0.006)
            deficit = (v * v - v_out * v_out) * M_STAR / 2
            print("    v = %.4g v_c: v_out %.6g m/s, bridge work %.6g J (closed form %.6g J)" %
                  (factor, v_out, deficit, work))
            checks.less("%s at %g v_c: |work of the bridge / closed form - 1|" % (label, factor),
                        abs(deficit / work - 1), 2e-3)
            checks.less("%s at %g v_c: bridges left" % (label, factor), bridges, 0.5)
        if label == "rabinovich":
            _, bound = impact(args, label + "_below", 0.97 * v_c, options, 0.006)
            _, left = impact(args, label + "_above", 1.03 * v_c, options, 0.006)
            checks.at_least("rabinovich at 0.97 v_c: the pair stays bound (bridges)", bound, 1)
            checks.less("rabinovich at 1.03 v_c: the pair escapes (bridges)", left, 0.5)
    # 2. Lubrication.
    mu = 0.01
    v = 2 * math.sqrt(2 * bridge_work(0.0, "rabinovich") / M_STAR)
    lubrication_case(args, checks, "newtonian", v, [("-dem_liquid_viscosity", repr(mu))],
                     lambda s, u: 6 * math.pi * mu * R_STAR ** 2 * (-u) / s)
    n, consistency = 0.6, 0.003
    c_n = power_law_prefactor(n)
    print("  power law: C(%g) = %.6g (6 pi = %.6g at n = 1: %.6g)" % (n, c_n, 6 * math.pi, power_law_prefactor(1.0)))
    lubrication_case(args, checks, "power_law", v,
                     [("-dem_lubrication", "power_law"), ("-dem_liquid_consistency", repr(consistency)),
                      ("-dem_liquid_flow_index", repr(n))],
                     lambda s, u: math.copysign(c_n * consistency * abs(u) ** n * R_STAR ** ((n + 3) / 2) *
                                                s ** ((1 - 3 * n) / 2), -u))
    # 3. Shear lubrication of a sliding pair.
    sliding_case(args, checks, "newtonian", v, [("-dem_liquid_viscosity", repr(mu))],
                 lambda s, u: 6 * math.pi * mu * R_STAR ** 2 * (-u) / s, 1, mu)
    for n, consistency in ((0.6, 0.003), (1.5, 2e-5)):
        c_n = power_law_prefactor(n)
        sliding_case(args, checks, "power_law_%g" % n, v,
                     [("-dem_lubrication", "power_law"), ("-dem_liquid_consistency", repr(consistency)),
                      ("-dem_liquid_flow_index", repr(n))],
                     lambda s, u, c_n=c_n, n=n, k=consistency: math.copysign(
                         c_n * k * abs(u) ** n * R_STAR ** ((n + 3) / 2) * s ** ((1 - 3 * n) / 2), -u), n, consistency)
    # 4. Liquid conservation in a wet periodic gas.
    path = os.path.join(args.work, "wet_gas.csv")
    length = 0.012
    write_gas(path, 6, length, 0.3, 7)
    gas = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
           ("-dem_domain", "0,0,0,%r,%r,%r" % (length, length, length)), ("-dem_periodic", "x,y,z"),
           ("-gravity", "0,0,0"), ("-dem_density", repr(RHO)), ("-dem_contact_normal", "linear"),
           ("-dem_stiffness", repr(K_SPRING)), ("-dem_restitution", "0.8"), ("-dem_cohesion", "liquid_bridge"),
           ("-dem_liquid_content", "0.02"), ("-end_time", "0.03"), ("-monitor_every", "0.001"),
           ("-output_every", "0.03"), ("-quiet", None)]
    monitors = []
    for ranks in (1, 2):
        run = common.run_tsunagi(args.tsunagi, args.work, "wet_gas_%d" % ranks, gas, ranks=ranks)
        m = common.read_csv(os.path.join(run, "monitor.csv"))
        total = m["particle_liquid"] + m["bridge_liquid"]
        drift = np.abs(total / total[0] - 1).max()
        print("  wet gas, %d rank(s): bridges %d to %d, liquid on the particles %.4g to %.4g of the total, "
              "drift %.2e" % (ranks, m["liquid_bridges"].min(), m["liquid_bridges"].max(),
                              (m["particle_liquid"] / total).min(), (m["particle_liquid"] / total).max(), drift))
        checks.less("wet gas, %d rank(s): max |liquid (particles + bridges) / initial - 1|" % ranks, drift, 1e-12)
        checks.at_least("wet gas, %d rank(s): most bridges at once" % ranks, float(m["liquid_bridges"].max()), 5)
        # Bridges broke too: the count fell from its peak somewhere.
        falls = np.diff(m["liquid_bridges"]).min()
        checks.less("wet gas, %d rank(s): largest drop of the bridge count between rows (< 0: ruptures)" % ranks,
                    float(falls), 0)
        monitors.append(m)
    # The sums differ in their last bits between decompositions and the clustering gas is
    # chaotic: the difference grows about tenfold per ms (5e-15 at 1 ms, 4e-11 at 6 ms, 1e-4
    # by 12 ms), so the runs are compared over the first 6 ms.
    early = monitors[0]["time"] <= 0.0061
    checks.less("wet gas, t <= 6 ms: bridge counts, 1 against 2 ranks (max difference)",
                float(np.abs(monitors[0]["liquid_bridges"] - monitors[1]["liquid_bridges"])[early].max()), 0.5)
    checks.less("wet gas, t <= 6 ms: kinetic energy, 1 against 2 ranks (max relative difference)",
                float(np.abs(monitors[1]["kinetic_energy"] / monitors[0]["kinetic_energy"] - 1)[early].max()), 1e-9)
    return checks.finish("Liquid bridges: capillary force, rupture, lubrication, liquid", started)


if __name__ == "__main__":
    common.main_wrapper(main)
