#!/usr/bin/env python3
"""Chung & Ooi (2011, Granular Matter 13:643) DEM benchmarks 4-8: oblique and spinning impacts.

Parameters: validation/reference/chung_ooi_2011_materials.csv. Hertz normal force,
Tsuji damping, the Mindlin tangential stiffness k_t = 8 G* sqrt(R* delta) with a Coulomb limit
(no tangential damping), no gravity, time step 1/200 of the shortest contact time. Every test
runs with two tangential laws (LAWS): mindlin_total, the total spring F = -k_t xi, and
mindlin, the incremental spring with Thornton's unloading rescale (the default). The
tolerances below were set for the total spring; the incremental one's first force ratio is
2/3 of it, so its first sticking phase lasts up to 3/2 as long and its tolerances for the
sliding regime of tests 6-8 are 3/2 of them (LAWS). The sticking regime against the FEM
curve and theory: dem_chung_ooi_sticking.py. Every
sphere starts 1e-3 R from the plane (or its partner); the impacts of one series share a run,
sphere (pair) k at z = 4 R (k + 1) moving in its own x-y plane, so none touches another, and
the run ends 1.5 Hertz contact times after the slowest first touch.

Planes. The benchmark's public inputs emulate a RIGID plane (see the table's header), i.e. the
two materials of tests 4-6 are two sphere materials, each hitting a rigid plane. Every wall
test below therefore runs both spheres on a rigid plane (-dem_wall_young 0), and in addition
the first sphere on an elastic plane of the second material (-dem_wall_young/-dem_wall_poisson),
the other reading of the table. Sliding results do not depend on the stiffnesses at all.

Notation (sphere on a plane y = 0): v_n > 0 the approach speed, v_t the tangential velocity of
the centre, s = -R w_z the "forward" spin (rolling with v_t > 0), v_c = v_t - s the slip of the
contact point; a prime marks values after the impact. Friction on the sphere acts at the contact
point, so for ANY tangential force history (I = 2/5 m R^2, lever R)
    m (v_t - v_t') = J_t,   s' - s = (5/2) J_t / m,   v_c' = v_c - (7/2) J_t / m,       (1)
and Coulomb bounds |J_t| <= mu J_n = mu m (1 + e) v_n. GROSS SLIDING (the contact slides
throughout, rigid-body impulse theory, e.g. Chung & Ooi eq. for the sliding regime):
    J_t = mu (1 + e) m v_n,   v_t' = v_t - mu (1+e) v_n,   s' = s + (5/2) mu (1+e) v_n,   (2)
valid in rigid-body theory for v_c >= (7/2) mu (1 + e) v_n; below that the contact point would
come to rest (rolling, v_c' = 0). With elastic tangential compliance (Maw, Barber & Fawcett
1976/1981) the contact does not simply stop: it may reverse, and gross slip extends below the
rigid-body limit, so the code's transition is checked only to within one step of the grid.
Tolerances: sliding values to 1e-2 of the impulse term. The code's lever arm is R - delta/2
(mid-overlap), not R, which lowers the spin by up to delta_max / 2R of the friction impulse
(delta_max the Hertz maximum overlap: 0.3 % of R in test 4, up to 2.7 % in test 5), so checks
that involve the spin get 1e-2 + delta_max/2R; identity (1) is checked to the lever-arm bound
alone. With Tsuji damping (e < 1) the normal force starts as delta^(1/4) d(delta)/dt, far above
the spring force k_t xi, so the contact sticks for a while after first touch and J_t falls
short of mu J_n by about 1 % at v_c = 0.6 m/s (x = 0.7 below) and 0.1 % at 2.1 m/s; at e = 1
the shortfall is below 1e-7. Tests 6 and 7 therefore use 1e-2 for x = 3.5 mu (1+e) v_n / v_c
<= 0.55 and 2e-2 for 0.55 < x < 1.

No-slip limit (what "sticking" means for this spring). Without Coulomb slip (mu -> infinity)
the tangential motion of the contact point is linear: (2/7) m xi'' = -8 G* sqrt(R delta(t)) xi,
xi'(0) = v_c. In Tsuji's scaled variables (delta = L x, t = T tau, x'' = -x^1.5 - alpha x^0.25 x')
it is xi'' = -3 chi sqrt(x) xi with chi = (7/2) (2 G*/E*) (the MBF elasticity parameter
chi = (1 + 1/K)(1 - nu)/(2 - nu) for one material and a rigid plane, K = 2/5), so the
contact-point restitution e_c = v_c'/v_c of a sticking impact depends on chi and alpha(e) only.
The script integrates that pair of ODEs itself (RK4, converged to 1e-6) and compares the code,
run at mu = 1000 (tests 4 at 20 deg and e = 1, and 6 at w0 = 1 rad/s and e = 0.5), within 1e-2;
for the incremental law the reference is mindlin_impact.py's (g' = -c sqrt(x) w, rescaled
while x shrinks), which gives e_c = 0.49 (Al alloy) to 0.59 (alumina) at e = 1.
The total spring is not conservative (k_t changes with delta while xi is held): for alumina on
a rigid plane (chi = 1.52) the reference itself gives e_c = 1.0135 > 1. With the table's finite
mu the sticking-regime points are not no-slip: with the total spring F_t / F_n starts at
(3/2)(4 G*/E*) v_c / v_n at e = 1 (the incremental one at (4 G*/E*) v_c / v_n), above mu in
test 4 beyond about 4.3 deg (6.4 deg),
and the limit mu F_n is reached again as F_n -> 0 at the end. They are checked only against
what holds for any force history: J_t < mu J_n (normalised spin below the sliding plateau),
rising with the angle in test 4. Their values are printed: in test 4 the tangential
restitution v_t'/v_t falls from 0.90-0.95 at 5 deg to a minimum of 0.61-0.62 at 20 deg and the
contact point reverses (e_c < 0) from 10 to 30 deg, the shape of the DEM curves of Chung & Ooi.

4. Alumina (E 380 GPa, nu 0.23, 4000 kg/m3) and Al alloy spheres, R = 2.5 mm, |v| = 3.9 m/s at
   theta = 5 ... 85 deg from the normal, e = 0.98, mu = 0.092. Gross sliding for
   tan theta >= (7/2) mu (1 + e) = 0.6376 (theta >= 32.5 deg): tangential restitution
   v_t'/v_t = 1 - mu (1+e) / tan theta, spin R w' = (5/2) mu (1+e) v_n and contact-point rebound
   angle tan theta_c' = v_c' / v_n' = (tan theta - 3.5 mu (1+e)) / e. Checked: those at every
   angle above 32.5 deg; the first grid angle from which all larger ones slide (J_t = mu J_n to
   1e-3) within one step (5 deg) of 32.5 (it is 30 deg: the spring's compliance extends gross
   slip below the rigid-body limit, as Maw, Barber & Fawcett found); the sticking-side bounds;
   e_n = 0.98 within 1 %.
5. Steel (208 GPa, 0.30, 7850) and polyethylene (1 GPa, 0.40, 1400) spheres, R = 10 um,
   v_n = 5 m/s, v_t from the list, e = 1, mu = 0.3. Normalised incident angle
   v_t / (mu v_n); gross sliding above 3.5 (1+e) = 7, where the normalised spin
   R w' / (mu v_n) = (5/2)(1+e) = 5 and the normalised rebound angle v_c'/(mu v_n) =
   v_t/(mu v_n) - 7. Checked at the list values above 7 (12, 15, 18, 21 m/s); the sticking ones
   (below 7) are printed and held to the Coulomb bound only (R w'/(mu v_n) <= 5).
6. Al alloy (70 GPa, 0.33, 2700) and nylon (2.5 GPa, 0.40, 1000) spheres, R = 0.1 m, v_n = 0.2 m/s,
   no v_t, initial spin w0 (so v_c = R w0), e = 0.5, mu = 0.4. Tangential restitution at the
   contact point beta = -v_c'/v_c; gross sliding (R w0 >= 3.5 mu (1+e) v_n = 0.42 m/s):
   beta = 3.5 mu (1+e) v_n / v_c - 1, recoil angle tan = v_t'/v_n' = -mu (1+e) / e = -1.2,
   w' = w0 - 2.5 mu (1+e) v_n / R (-3 rad/s). Checked at w0 = 6, 8, 10, 14, 21 rad/s (see the
   tolerances above); w0 = 0.175 ... 3 are printed; the damped no-slip limit at mu = 1000.
7. Two identical spheres (Al alloy; copper 120 GPa, 0.35, 8900), R = 0.1 m, head-on at +-0.2 m/s,
   with spins w0 from the list whose surfaces slide past each other at the contact (the same
   spin vector w0 z on both: relative slip 2 R w0; the opposite spin vectors, -w0 and +w0, make
   the surfaces move together and give no friction at all, checked once). Each sphere takes the
   tangential impulse mu J_n, J_n = m* (1+e) 0.4 m/s = m (1+e) 0.2 m/s, so in gross sliding
   (R w0 >= 3.5 mu (1+e) 0.2 m/s = 0.42 m/s, as test 6):
   w' = w0 - 2.5 mu (1+e) (0.2 m/s) / R = w0 - 3 rad/s, tangential c.o.m. velocity
   |v_t'| = mu (1+e) 0.2 m/s = 0.12 m/s (rigid-body sticking would give w' = 2 w0 / 7 and
   |v_t'| = 2 R w0 / 7). Checked at the sliding spins 6 ... 21 rad/s (tolerances above); total
   linear and angular momentum (orbital + 2/5 m R^2 w, about the origin) kept to 1e-12 of
   m (0.2 m/s) R at every spin.
Test 8 (two spheres of different size and material, as LIGGGHTS-PFM sets it up: sphere 1 of
Al alloy, R1 = 0.1 m, v = 0.2 m/s, spin w0 about z; sphere 2 of nylon's E and nu, R2 = 5 R1,
density 1000 rho1, at rest; e = 0.5, mu = 0.4; two species, -dem_young/-dem_poisson/
-dem_density lists and a species column): impulse theory for any two solid spheres in gross
sliding gives the tangential impulse mu J_n, J_n = (1+e) m* v_n, and beta = 3.5 mu (1+e) v_n /
(R1 w0) - 1 whatever the masses (the slip changes by 3.5 J_t / m*); each sphere's v_t and spin
change by J_t / m_i and 2.5 J_t / (m_i R_i). Checked in gross sliding as test 6 (1e-2, plus the
lever-arm bound), momentum of the pair to 1e-12. And the two species' moduli and densities
themselves: an elastic head-on impact of an Al-alloy and a nylon sphere (R = 0.1 m, +-0.1 m/s,
frictionless) lasts 2.868 (m*^2/(R* E*^2 v))^(1/5) with the mixed E* within 1 % (outputs every
1/200 of it), and rebounds with the velocities of an elastic collision of the two masses
within 1e-3.
"""
import math
import os
import time

import h5py
import numpy as np

import common
import mindlin_impact

# The bodies of validation/reference/chung_ooi_2011_materials.csv, as (E [Pa], nu, rho [kg/m3])
# by (test, material), with each test's radius, e and mu; load_references() fills them.
MATERIALS, TESTS = {}, {}
# Tsuji's alpha(e), validation/reference/tsuji_damping_alpha.csv, for the no-slip reference
# only; the code computes its own. e = 1: no damping.
TSUJI_ALPHA = {1.0: 0.0}


def load_references():
    table = common.reference_table("chung_ooi_2011_materials.csv")
    for i, test in enumerate(table["test"].astype(int)):
        MATERIALS[(test, str(table["material"][i]))] = (
            float(table["young_Pa"][i]), float(table["poisson"][i]), float(table["density_kg_m3"][i]))
        TESTS[test] = (float(table["radius_m"][i]), float(table["restitution"][i]), float(table["friction"][i]))
    alpha = common.reference_table("tsuji_damping_alpha.csv")
    TSUJI_ALPHA.update({round(float(e), 2): float(a) for e, a in zip(alpha["e"], alpha["alpha"])})


def material(test, name):
    """(E, nu, rho) of a body of Chung & Ooi's test `test`."""
    if (test, name) not in MATERIALS:
        raise common.TsunagiFailed("chung_ooi_2011_materials.csv has no %s in test %d" % (name, test))
    return MATERIALS[(test, name)]


DT_FRACTION = 0.005  # of the shortest Hertz contact time


def moduli(sphere, wall=None):
    """E*, G* of a sphere on a plane (wall None: rigid) or on an identical sphere (wall = sphere).
    A sphere (E, nu, rho, G) has its own shear modulus G (-dem_shear_modulus), else E/(2(1+nu))."""
    e1, nu1 = sphere[0], sphere[1]
    compliance_e = (1 - nu1 ** 2) / e1
    compliance_g = (2 - nu1) / sphere[3] if len(sphere) > 3 else 2 * (2 - nu1) * (1 + nu1) / e1
    if wall is not None:
        e2, nu2 = wall[0], wall[1]
        compliance_e += (1 - nu2 ** 2) / e2
        compliance_g += 2 * (2 - nu2) * (1 + nu2) / e2
    return 1 / compliance_e, 1 / compliance_g


def hertz(mass, radius, young, speed):
    """Contact time and maximum overlap of an elastic Hertz impact."""
    duration = 2.868 * (mass * mass / (radius * young * young * speed)) ** 0.2
    overlap = (15 * mass * speed ** 2 / (16 * young * math.sqrt(radius))) ** 0.4
    return duration, overlap


def no_slip_restitution(chi, alpha, steps=40000):
    """Contact-point restitution e_c of a sticking Hertz-Mindlin impact (see the docstring):
    x'' = -x^1.5 - alpha x^0.25 x' (total force clipped at 0), xi'' = -3 chi sqrt(x) xi,
    x(0) = 0, x'(0) = 1, xi(0) = 0, xi'(0) = 1; returns (xi'(end), -x'(end))."""
    h = 4.0 / steps

    def rhs(x, u, xi, w):
        x = max(x, 0.0)
        f = max(x ** 1.5 + alpha * x ** 0.25 * u, 0.0)
        return u, -f, w, -3 * chi * math.sqrt(x) * xi

    def force(y):  # total normal force, negative once x < 0
        x = y[0]
        return x if x <= 0 else x ** 1.5 + alpha * x ** 0.25 * y[1]

    y = (0.0, 1.0, 0.0, 1.0)
    for _ in range(10 * steps):
        k1 = rhs(*y)
        k2 = rhs(*(a + 0.5 * h * b for a, b in zip(y, k1)))
        k3 = rhs(*(a + 0.5 * h * b for a, b in zip(y, k2)))
        k4 = rhs(*(a + h * b for a, b in zip(y, k3)))
        y_new = tuple(a + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4))
        if y_new[1] < 0 and force(y_new) <= 0:  # end of contact: interpolate to force = 0
            g0, g1 = force(y), force(y_new)
            s = g0 / (g0 - g1) if g0 > g1 else 1.0
            return y[3] + s * (y_new[3] - y[3]), -(y[1] + s * (y_new[1] - y[1]))
        y = y_new
    raise RuntimeError("no-slip reference: the contact did not end")


def write_particles(path, rows):
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz,wx,wy,wz\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def read_output(run_dir, index=None):
    files = sorted(f for f in os.listdir(run_dir) if f.startswith("particles_") and f.endswith(".h5"))
    with h5py.File(os.path.join(run_dir, files[-1 if index is None else index]), "r") as f:
        order = np.argsort(np.array(f["id"]))
        return {k: np.array(f[k])[order] for k in ("position", "velocity", "angular_velocity")}


def material_options(sphere, wall):
    options = [("-dem_young", repr(sphere[0])), ("-dem_poisson", repr(sphere[1])),
               ("-dem_density", repr(sphere[2]))]
    if len(sphere) > 3:
        options.append(("-dem_shear_modulus", repr(sphere[3])))
    if wall is not None:
        options += [("-dem_wall_young", repr(wall[0])), ("-dem_wall_poisson", repr(wall[1]))]
    return options


class LawChecks:
    """The checks of one tangential law: every name (and figure) tagged with the law."""

    def __init__(self, checks, law):
        self.checks, self.law = checks, law

    def less(self, name, measured, tolerance, unit=""):
        self.checks.less("[%s] %s" % (self.law, name), measured, tolerance, unit)

    def at_least(self, name, measured, threshold, unit=""):
        self.checks.at_least("[%s] %s" % (self.law, name), measured, threshold, unit)

    def figure(self, name, title, *rest, **options):
        self.checks.figure("%s_%s" % (name, self.law), "%s [%s]" % (title, self.law), *rest, **options)


# The tangential law tests 4-8 run with (main() runs them for each of LAWS), and the factor on
# the sliding-regime tolerances that follow from the first sticking phase: the incremental
# law's first force ratio F_t/F_n is 2/3 of the total spring's (tangential.h,
# mindlin_incremental.h), so under Tsuji damping its contact sticks up to 3/2 as long at first
# touch and J_t falls short of mu J_n by up to 3/2 as much.
LAWS = (("mindlin_total", 1.0), ("mindlin", 1.5))
LAW = {"name": "mindlin_total", "stick": 1.0}


def wall_impacts(args, name, sphere, wall, radius, e, mu, impacts, tangential=None, options=()):
    """Spheres on the plane y = 0, one per (velocity, spin_z) of `impacts`, in ONE run: sphere k
    sits at z = 4 R (k + 1) and moves in its x-y plane, so no two ever touch; `tangential` the
    -dem_contact_tangential law, `options` more (name, value) pairs. Returns a list of
    (v', w', delta_max / R)."""
    mass = 4.0 / 3.0 * math.pi * radius ** 3 * sphere[2]
    gap = 1e-3 * radius
    length, depth = 40 * radius, 4 * radius * (len(impacts) + 1)
    rows, end, overlaps = [], 0.0, []
    for k, (velocity, spin_z) in enumerate(impacts):
        vn = -velocity[1]
        duration, overlap = hertz(mass, radius, moduli(sphere, wall)[0], vn)
        end = max(end, gap / vn + 1.5 * duration)
        overlaps.append(overlap / radius)
        rows.append((length / 2, radius + gap, 4 * radius * (k + 1), radius) + tuple(velocity) + (0, 0, spin_z))
    tangential = tangential or LAW["name"]
    name = "%s_%s" % (name, tangential)
    path = os.path.join(args.work, name + ".csv")
    write_particles(path, rows)
    run = common.run_tsunagi(args.tsunagi, args.work, name, [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,%r,%r,%r" % (length, length, depth)), ("-gravity", "0,0,0"),
        ("-dem_contact_normal", "hertz"), ("-dem_contact_damping", "tsuji"),
        ("-dem_contact_tangential", tangential), ("-dem_restitution", repr(e)), ("-dem_friction", repr(mu)),
        ("-dem_dt_fraction", repr(DT_FRACTION)), ("-dem_impact_speed", repr(max(-i[0][1] for i in impacts))),
        ("-end_time", repr(end))] + material_options(sphere, wall) + list(options))
    p = read_output(run)
    if not (np.all(p["position"][:, 1] > radius) and np.all(p["velocity"][:, 1] > 0)):
        raise common.TsunagiFailed("%s: a sphere is still in contact at the end" % name)
    return [(p["velocity"][k], p["angular_velocity"][k], overlaps[k]) for k in range(len(impacts))]


def wall_cases(first, second):
    """(label, sphere, wall) of a sphere-plane test: both spheres on a rigid plane, and the
    first on a plane of the second material."""
    return [("%s/rigid" % first[0], first[1], None), ("%s/rigid" % second[0], second[1], None),
            ("%s/%s plane" % (first[0], second[0]), first[1], second[1])]


def slug(label):
    return label.replace("/", "_").replace(" ", "_")


def no_slip_check(args, checks, test, label, sphere, wall, radius, e, velocity, spin_z):
    """The code at mu = 1000 against the no-slip reference e_c(chi, alpha(e))."""
    young, shear = moduli(sphere, wall)
    chi = 3.5 * 2 * shear / young
    if LAW["name"] == "mindlin_total":
        reference, _ = no_slip_restitution(chi, TSUJI_ALPHA[e])
    else:  # the incremental law's no-slip limit, mindlin_impact.py
        reference = float(mindlin_impact.impacts([1.0], chi, 1e9, TSUJI_ALPHA[e], LAW["name"])[0][0])
    [(v, w, _)] = wall_impacts(args, "t%d_noslip_%s" % (test, slug(label)), sphere, wall, radius, e, 1000.0,
                               [(velocity, spin_z)])
    incident = velocity[0] + radius * spin_z
    measured = (v[0] + radius * w[2]) / incident
    print("  test %d %s: no-slip limit (mu = 1000, e = %g), chi = %.4f: e_c = v_c'/v_c = %.4f (reference %.4f)"
          % (test, label, e, chi, measured, reference))
    checks.less("test %d %s: no-slip (mu=1000, e=%g) |e_c - e_c(chi=%.3f)|" % (test, label, e, chi),
                abs(measured - reference), 1e-2)


def test4(args, checks):
    (radius, e, mu), speed = TESTS[4], 3.9
    angles = [5, 10, 15, 20, 25, 30, 35, 40, 45, 55, 70, 85]
    threshold = math.degrees(math.atan(3.5 * mu * (1 + e)))
    curves = []
    for label, sphere, wall in wall_cases(("alumina", material(4, "al_oxide")), ("Al-alloy", material(4, "al_alloy"))):
        impacts = [((speed * math.sin(math.radians(a)), -speed * math.cos(math.radians(a)), 0.0), 0.0) for a in angles]
        outcome = wall_impacts(args, "t4_" + slug(label), sphere, wall, radius, e, mu, impacts)
        rows, results = [], []
        for theta_deg, ((vt, minus_vn, _), _), (v, w, overlap) in zip(angles, impacts, outcome):
            vn = -minus_vn
            impulse = mu * (1 + e) * vn  # mu J_n / m
            spin = -radius * w[2]
            ratio = (vt - v[0]) / impulse  # J_t / (mu J_n)
            contact_slip = v[0] - spin
            results.append(dict(theta=theta_deg, vt=vt, vn=vn, impulse=impulse, v=v, spin=spin,
                                ratio=ratio, overlap=overlap, tan_out=contact_slip / v[1]))
            rows.append(("%d" % theta_deg, "%.4f" % (v[0] / vt), "%.4f" % (1 - impulse / vt),
                         "%.4f" % (spin / (2.5 * impulse)), "%.4f" % ratio, "%.4f" % (contact_slip / vt),
                         "%.4f" % (contact_slip / v[1]), "%.5f" % (v[1] / vn)))
        print("\nTest 4, %s: theta (deg), v_t'/v_t, sliding theory, R w'/(2.5 mu(1+e) v_n), J_t/(mu J_n), "
              "e_c = v_c'/v_c, tan theta_c', v_n'/v_n" % label)
        common.print_table(("theta", "v_t'/v_t", "theory", "spin/sl.", "Jt/muJn", "e_c", "tan_c'", "e_n"), rows)
        sliding = [r for r in results if r["theta"] > threshold]
        curves.append((label, angles, [r["v"][0] / r["vt"] for r in results], "o-"))
        lever = max(0.5 * r["overlap"] for r in results)  # delta_max / 2R
        checks.less("test 4 %s: max |v_t' - (v_t - mu(1+e)v_n)| / mu(1+e)v_n, theta > %.1f" % (label, threshold),
                    max(abs(r["v"][0] - (r["vt"] - r["impulse"])) / r["impulse"] for r in sliding), 1e-2)
        checks.less("test 4 %s: max |R w' - 2.5 mu(1+e)v_n| / (2.5 mu(1+e)v_n)" % label,
                    max(abs(r["spin"] / (2.5 * r["impulse"]) - 1) for r in sliding), 1e-2 + lever)
        checks.less("test 4 %s: max |tan theta_c' - (tan theta - 3.5mu(1+e))/e| / (3.5mu(1+e)/e)" % label,
                    max(abs(r["tan_out"] - (r["vt"] / r["vn"] - 3.5 * mu * (1 + e)) / e) / (3.5 * mu * (1 + e) / e)
                        for r in sliding), 1e-2 + lever)
        checks.less("test 4 %s: max |v_n'/v_n - e| / e" % label,
                    max(abs(r["v"][1] / r["vn"] - e) / e for r in results), 1e-2)
        # Identity (1), to the lever-arm bound delta_max/2R of the Coulomb impulse.
        checks.less("test 4 %s: max |R w' - 2.5(v_t - v_t')| / (2.5 mu(1+e)v_n delta_max/2R)" % label,
                    max(abs(r["spin"] - 2.5 * (r["vt"] - r["v"][0])) / (2.5 * r["impulse"] * 0.5 * r["overlap"])
                        for r in results), 1.0)
        # Transition: the first grid angle from which every larger one slides grossly.
        slides = [abs(r["ratio"] - 1) < 1e-3 for r in results]
        first = next(i for i in range(len(angles)) if all(slides[i:])) if slides[-1] else len(angles) - 1
        print("  test 4 %s: gross sliding from %d deg on (rigid-body theory: %.2f deg)"
              % (label, angles[first], threshold))
        checks.less("test 4 %s: |first sliding angle - %.2f deg| (deg)" % (label, threshold),
                    abs(angles[first] - threshold), 5.0)
        if first > 0:
            checks.less("test 4 %s: sticking side, max J_t/(mu J_n)" % label,
                        max(r["ratio"] for r in results[:first]), 0.999)
            checks.at_least("test 4 %s: sticking side, min increase of J_t/(mu J_n) per step" % label,
                            min(b["ratio"] - a["ratio"] for a, b in zip(results[:first], results[1:first + 1])), 0.0)
        theta = math.radians(20)
        no_slip_check(args, checks, 4, label, sphere, wall, radius, 1.0,
                      (speed * math.sin(theta), -speed * math.cos(theta), 0.0), 0.0)
    # A material given by E, nu and its own shear modulus (-dem_shear_modulus): alumina with half
    # its isotropic G halves chi, which turns the contact point's rebound from +1.01 to -0.46.
    alumina = material(4, "al_oxide")
    soft_shear = alumina + (0.5 * alumina[0] / (2 * (1 + alumina[1])),)
    no_slip_check(args, checks, 4, "alumina, G/2/rigid", soft_shear, None, radius, 1.0,
                  (speed * math.sin(math.radians(20)), -speed * math.cos(math.radians(20)), 0.0), 0.0)
    sliding_angles = np.linspace(threshold, 85.0, 50)
    checks.figure("test4", "Test 4: tangential restitution of oblique impacts (e = %g, mu = %g)" % (e, mu),
                  "impact angle from the normal (deg)", "v_t' / v_t",
                  curves + [("gross sliding: 1 - mu(1+e)/tan(theta)", sliding_angles,
                             1 - mu * (1 + e) / np.tan(np.radians(sliding_angles)), "k--")])


def test5(args, checks):
    (radius, e, mu), vn = TESTS[5], 5.0
    speeds = [0.3, 0.9, 2.25, 4.5, 7.5, 9.0, 12.0, 15.0, 18.0, 21.0]
    for label, sphere, wall in wall_cases(("steel", material(5, "steel")), ("polyethylene", material(5, "polyethylene"))):
        outcome = wall_impacts(args, "t5_" + slug(label), sphere, wall, radius, e, mu,
                               [((vt, -vn, 0.0), 0.0) for vt in speeds])
        rows, sliding, sticking = [], [], []
        for vt, (v, w, overlap) in zip(speeds, outcome):
            incident = vt / (mu * vn)
            spin = -radius * w[2] / (mu * vn)
            rebound = (v[0] + radius * w[2]) / (mu * vn)
            rows.append(("%.3g" % incident, "%.4f" % spin, "%.4f" % rebound, "%.4f" % (incident - 7),
                         "%.5f" % (v[1] / vn), "%.4f" % overlap))
            (sliding if incident > 3.5 * (1 + e) else sticking).append((incident, spin, rebound))
        lever = 0.5 * outcome[0][2]
        print("\nTest 5, %s: v_t/(mu v_n), R w'/(mu v_n) (sliding: 5), v_c'/(mu v_n), sliding theory, "
              "v_n'/v_n, delta_max/R" % label)
        common.print_table(("v_t/mu v_n", "Rw'/mu v_n", "v_c'/mu v_n", "theory", "e_n", "d/R"), rows)
        checks.less("test 5 %s: max |R w'/(mu v_n) - 5| / 5 at v_t/(mu v_n) > 7" % label,
                    max(abs(s / 5 - 1) for _, s, _ in sliding), 1e-2 + lever)
        checks.less("test 5 %s: max |v_c'/(mu v_n) - (v_t/(mu v_n) - 7)| / 7" % label,
                    max(abs(r - (i - 7)) / 7 for i, _, r in sliding), 1e-2 + lever)
        checks.less("test 5 %s: sticking side (< 7), max R w'/(mu v_n) (Coulomb: <= 5)" % label,
                    max(s for _, s, _ in sticking), 5.0)


def test6(args, checks):
    (radius, e, mu), vn = TESTS[6], 0.2
    spins = [0.175, 0.3, 1.0, 2.0, 3.0, 6.0, 8.0, 10.0, 14.0, 21.0]
    limit = 3.5 * mu * (1 + e) * vn
    curves = []
    for label, sphere, wall in wall_cases(("Al-alloy", material(6, "al_alloy")), ("nylon", material(6, "nylon"))):
        outcome = wall_impacts(args, "t6_" + slug(label), sphere, wall, radius, e, mu,
                               [((0.0, -vn, 0.0), w0) for w0 in spins])
        rows, sliding = [], []
        for w0, (v, w, overlap) in zip(spins, outcome):
            vc = radius * w0
            beta = -(v[0] + radius * w[2]) / vc
            x = limit / vc
            rows.append(("%.3g" % w0, "%.3f" % x, "%.4f" % beta, "%.4f" % (x - 1), "%.4f" % (v[0] / v[1]),
                         "%.4f" % (w[2] - w0), "%.4f" % (v[1] / vn)))
            if x < 1:
                sliding.append((x, beta, v[0] / v[1], w[2] - w0))
        curves.append((label, [limit / (radius * w0) for w0 in spins],
                       [-(v[0] + radius * w[2]) / (radius * w0) for w0, (v, w, _) in zip(spins, outcome)], "o"))
        lever = 0.5 * outcome[0][2]
        print("\nTest 6, %s: w0, x = 3.5 mu(1+e) v_n / v_c, beta = -v_c'/v_c, sliding theory x - 1, "
              "tan recoil v_t'/v_n' (sliding -1.2), w' - w0 (sliding -3), v_n'/v_n" % label)
        common.print_table(("w0", "x", "beta", "x - 1", "tan rec.", "dw", "e_n"), rows)
        spin_change = 2.5 * mu * (1 + e) * vn / radius
        for name, low, high, tolerance in (("x <= 0.55", 0.0, 0.55, 1e-2 * LAW["stick"]), ("0.55 < x < 1", 0.55, 1.0, 2e-2 * LAW["stick"])):
            points = [p for p in sliding if low < p[0] <= high]
            checks.less("test 6 %s, %s: max |beta - (x - 1)| / x" % (label, name),
                        max(abs(b - (x - 1)) / x for x, b, _, _ in points), tolerance)
            checks.less("test 6 %s, %s: max |tan recoil + mu(1+e)/e| / (mu(1+e)/e)" % (label, name),
                        max(abs(t + mu * (1 + e) / e) / (mu * (1 + e) / e) for _, _, t, _ in points), tolerance)
            checks.less("test 6 %s, %s: max |w' - w0 + 2.5 mu(1+e)v_n/R| / (2.5 mu(1+e)v_n/R)" % (label, name),
                        max(abs(d + spin_change) / spin_change for _, _, _, d in points), tolerance + lever)
        no_slip_check(args, checks, 6, label, sphere, wall, radius, e, (0.0, -vn, 0.0), 1.0)
    checks.figure("test6", "Test 6: spinning sphere dropped on a plane (e = %g, mu = %g)" % (e, mu),
                  "x = 3.5 mu (1+e) v_n / (R w0)", "beta = -v_c' / v_c",
                  curves + [("gross sliding: x - 1", [0.02, 1.0], [-0.98, 0.0], "k--")], xscale="log")


def test7(args, checks):
    (radius, e, mu), v0 = TESTS[7], 0.2
    spins = [0.6, 2.0, 4.0, 6.0, 8.0, 10.0, 14.0, 21.0]
    impulse = mu * (1 + e) * v0  # per unit mass of one sphere
    spin_change = 2.5 * impulse / radius
    cases = [(w0, 1.0) for w0 in spins] + [(10.0, -1.0)]  # the last: opposite spin vectors
    for label, sphere in (("copper", material(7, "copper")), ("Al-alloy", material(7, "al_alloy"))):
        mass = 4.0 / 3.0 * math.pi * radius ** 3 * sphere[2]
        duration, overlap = hertz(0.5 * mass, 0.5 * radius, 0.5 * moduli(sphere)[0], 2 * v0)
        gap = 1e-3 * radius
        # One run: pair k at z = 4 R (k + 1), moving in its x-y plane.
        rows = []
        for k, (w0, sign) in enumerate(cases):
            z = 4 * radius * (k + 1)
            rows.append((0.5 - radius - gap / 2, 0.5, z, radius, v0, 0, 0, 0, 0, w0))
            rows.append((0.5 + radius + gap / 2, 0.5, z, radius, -v0, 0, 0, 0, 0, sign * w0))
        name = "t7_%s_%s" % (label, LAW["name"])
        path = os.path.join(args.work, name + ".csv")
        write_particles(path, rows)
        run = common.run_tsunagi(args.tsunagi, args.work, name, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_domain", "0,0,0,1,1,%r" % (4 * radius * (len(cases) + 1))), ("-gravity", "0,0,0"),
            ("-dem_contact_normal", "hertz"), ("-dem_contact_damping", "tsuji"),
            ("-dem_contact_tangential", LAW["name"]), ("-dem_restitution", repr(e)),
            ("-dem_friction", repr(mu)), ("-dem_dt_fraction", repr(DT_FRACTION)),
            ("-dem_impact_speed", repr(2 * v0)), ("-end_time", repr(gap / (2 * v0) + 1.5 * duration))]
            + material_options(sphere, None))
        before, after = read_output(run, 0), read_output(run)
        table, sliding, momentum = [], [], []
        for k, (w0, sign) in enumerate(cases):
            pair = slice(2 * k, 2 * k + 2)
            x0, v0s, w0s = (before[f][pair] for f in ("position", "velocity", "angular_velocity"))
            x1, v, w = (after[f][pair] for f in ("position", "velocity", "angular_velocity"))
            if not np.linalg.norm(x1[1] - x1[0]) > 2 * radius:
                raise common.TsunagiFailed("%s: pair %d is still in contact at the end" % (name, k))

            def totals(x, v, w):
                return mass * v.sum(axis=0), (mass * np.cross(x, v) + 0.4 * mass * radius ** 2 * w).sum(axis=0)
            p0, l0 = totals(x0, v0s, w0s)
            p1, l1 = totals(x1, v, w)
            momentum.append((float(np.abs(p1 - p0).max()) / (mass * v0),
                             float(np.abs(l1 - l0).max()) / (mass * v0 * radius)))
            if sign < 0:
                checks.less("test 7 %s: opposite spin vectors (no slip): max |w' - w|, |v_t'| (rad/s, m/s)" % label,
                            max(float(np.abs(w[:, 2] - np.array([w0, -w0])).max()), float(np.abs(v[:, 1]).max())),
                            1e-12)
                continue
            table.append(("%.3g" % w0, "%.4f" % w[0, 2], "%.4f" % w[1, 2], "%.4f" % (w0 - spin_change),
                          "%.4f" % v[0, 1], "%.4f" % v[1, 1], "%.4f" % (2 * radius * w0 / 7)))
            x = 3.5 * impulse / (radius * w0)
            if x < 1:
                sliding.append((x, w0, w, v))
        print("\nTest 7, %s: w0, w1', w2', sliding theory w0 - 3, v1_t', v2_t' (sliding -+0.12), "
              "rigid-body sticking |v_t'| = 2 R w0 / 7" % label)
        common.print_table(("w0", "w1'", "w2'", "theory", "v1_t'", "v2_t'", "stick |v_t'|"), table)
        lever = 0.5 * overlap / radius
        for part, low, high, tolerance in (("x <= 0.55", 0.0, 0.55, 1e-2 * LAW["stick"]), ("0.55 < x < 1", 0.55, 1.0, 2e-2 * LAW["stick"])):
            points = [p for p in sliding if low < p[0] <= high]
            checks.less("test 7 %s, %s: max |w' - (w0 - 2.5 mu(1+e)v/R)| / (2.5 mu(1+e)v/R)" % (label, part),
                        max(float(np.abs(w[:, 2] - (w0 - spin_change)).max()) / spin_change
                            for _, w0, w, _ in points), tolerance + lever)
            checks.less("test 7 %s, %s: max | |v_t'| - mu(1+e)v | / mu(1+e)v" % (label, part),
                        max(float(np.abs(np.abs(v[:, 1]) - impulse).max()) / impulse for _, _, _, v in points),
                        tolerance)
        checks.less("test 7 %s: max linear momentum change / m v" % label, max(m[0] for m in momentum), 1e-12)
        checks.less("test 7 %s: max angular momentum change / m v R" % label, max(m[1] for m in momentum), 1e-12)


def two_sphere_run(args, name, rows, law, bodies, e, mu, v0, depth, end):
    """Pairs of spheres of two species (`bodies`: (E, nu, rho) of species 0 and 1), rows of
    (x, y, z, r, v, w, species), in a 3 m x 3 m x `depth` box until `end`, with the tangential
    law `law`. Returns the first and the last particle outputs."""
    name = "%s_%s" % (name, law)
    path = os.path.join(args.work, name + ".csv")
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz,wx,wy,wz,species\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r[:10]) + ",%d\n" % r[10])
    species = [("-dem_young", "%r,%r" % (bodies[0][0], bodies[1][0])),
               ("-dem_poisson", "%r,%r" % (bodies[0][1], bodies[1][1])),
               ("-dem_density", "%r,%r" % (bodies[0][2], bodies[1][2]))]
    run = common.run_tsunagi(args.tsunagi, args.work, name, [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
        ("-dem_domain", "0,0,0,3,3,%r" % depth), ("-gravity", "0,0,0"),
        ("-dem_contact_normal", "hertz"), ("-dem_contact_damping", "tsuji"), ("-dem_contact_tangential", law),
        ("-dem_restitution", repr(e)), ("-dem_friction", repr(mu)), ("-dem_dt_fraction", repr(DT_FRACTION)),
        ("-dem_impact_speed", repr(v0)), ("-end_time", repr(end))] + species)
    return read_output(run, 0), read_output(run)


def test8_impacts(args, name, law, sphere, other, spins):
    """Test 8's set-up: pair k is sphere 1 (`sphere`, R1) at spin w0 = spins[k] moving at 0.2 m/s
    onto sphere 2 (5 R1, 1000 times sphere 1's density, the `other` E and nu) at rest, 1e-3 R1
    apart, at z = 4 R2 (k + 1); run until 1.5 Hertz contact times after the touch. Returns
    the first and last outputs, the masses m1, m2, the pair's E* and delta_max."""
    (r1, e, mu), v0 = TESTS[8], 0.2
    r2 = 5 * r1
    heavy = (other[0], other[1], 1000 * sphere[2])
    m1 = 4.0 / 3.0 * math.pi * r1 ** 3 * sphere[2]
    m2 = 4.0 / 3.0 * math.pi * r2 ** 3 * heavy[2]
    e_star = 1 / ((1 - sphere[1] ** 2) / sphere[0] + (1 - heavy[1] ** 2) / heavy[0])
    duration, overlap = hertz(m1 * m2 / (m1 + m2), r1 * r2 / (r1 + r2), e_star, v0)
    gap = 1e-3 * r1
    rows = []
    for k, w0 in enumerate(spins):
        z = 4 * r2 * (k + 1)
        rows.append((1.0 - r1 - gap, 1.5, z, r1, v0, 0, 0, 0, 0, w0, 0))
        rows.append((1.0 + r2, 1.5, z, r2, 0, 0, 0, 0, 0, 0, 1))
    before, after = two_sphere_run(args, name, rows, law, [sphere, heavy], e, mu, v0,
                                   4 * r2 * (len(spins) + 1), gap / v0 + 1.5 * duration)
    return before, after, m1, m2, e_star, overlap


def test8(args, checks):
    (r1, e, mu), v0 = TESTS[8], 0.2
    r2 = 5 * r1
    al_alloy, nylon = material(8, "al_alloy"), material(8, "nylon")
    spins = [2.0, 6.0, 10.0, 14.0, 21.0]
    before, after, m1, m2, _, overlap = test8_impacts(args, "t8", LAW["name"], al_alloy, nylon, spins)
    m_star = m1 * m2 / (m1 + m2)
    j_t = mu * (1 + e) * m_star * v0
    table, worst, momentum = [], [0.0, 0.0, 0.0], []
    for k, w0 in enumerate(spins):
        pair = slice(2 * k, 2 * k + 2)
        x0, u0, s0 = (before[f][pair] for f in ("position", "velocity", "angular_velocity"))
        x1, u1, s1 = (after[f][pair] for f in ("position", "velocity", "angular_velocity"))
        mass, radius = np.array([m1, m2]), np.array([r1, r2])

        def totals(x, v, w):
            return ((mass[:, None] * v).sum(axis=0),
                    (mass[:, None] * np.cross(x, v) + (0.4 * mass * radius ** 2)[:, None] * w).sum(axis=0))
        p0, l0 = totals(x0, u0, s0)
        p1, l1 = totals(x1, u1, s1)
        momentum.append((float(np.abs(p1 - p0).max()) / (m1 * v0), float(np.abs(l1 - l0).max()) / (m1 * v0 * r1)))
        slip0 = r1 * w0
        slip1 = (u1[0, 1] + r1 * s1[0, 2]) - (u1[1, 1] - r2 * s1[1, 2])
        beta = -slip1 / slip0
        x = 3.5 * mu * (1 + e) * v0 / slip0
        table.append(("%.3g" % w0, "%.3f" % x, "%.5f" % beta, "%.5f" % (x - 1), "%.5f" % s1[0, 2],
                      "%.5f" % (w0 - 2.5 * j_t / (m1 * r1))))
        if x < 0.55:
            worst[0] = max(worst[0], abs(beta - (x - 1)) / abs(x - 1))
            worst[1] = max(worst[1], abs(s1[0, 2] - (w0 - 2.5 * j_t / (m1 * r1))) / (2.5 * j_t / (m1 * r1)))
            worst[2] = max(worst[2], abs(u1[0, 1] + j_t / m1) / (j_t / m1), abs(u1[1, 1] - j_t / m2) / (j_t / m2))
    print("\nTest 8 (Al sphere on a 5x larger, 1000x denser nylon-like sphere): w0, x = 3.5 mu(1+e)v/(R w0), "
          "beta, sliding theory x - 1, w1', theory")
    common.print_table(("w0", "x", "beta", "x - 1", "w1'", "theory"), table)
    lever = 0.5 * overlap / r1
    checks.less("test 8, x < 0.55: max |beta - (x - 1)| / |x - 1|", worst[0], 1e-2 * LAW["stick"])
    checks.less("test 8, x < 0.55: max |w1' - theory| / (2.5 J_t / m1 R1)", worst[1], 1e-2 * LAW["stick"] + lever)
    checks.less("test 8, x < 0.55: max |v_t' - (-+J_t / m_i)| / (J_t / m_i), both spheres", worst[2], 1e-2 * LAW["stick"])
    checks.less("test 8: max linear momentum change / m1 v", max(m[0] for m in momentum), 1e-12)
    checks.less("test 8: max angular momentum change / m1 v R1", max(m[1] for m in momentum), 1e-12)


def two_species(args, checks):
    """The moduli and densities of two species: an elastic head-on Al-nylon impact."""
    al_alloy, nylon = material(8, "al_alloy"), material(8, "nylon")
    r, v = 0.1, 0.1
    ma = 4.0 / 3.0 * math.pi * r ** 3 * al_alloy[2]
    mb = 4.0 / 3.0 * math.pi * r ** 3 * nylon[2]
    e_ab = 1 / ((1 - al_alloy[1] ** 2) / al_alloy[0] + (1 - nylon[1] ** 2) / nylon[0])
    t_c, _ = hertz(ma * mb / (ma + mb), 0.5 * r, e_ab, 2 * v)
    step = t_c / 200
    gap = 1e-4 * r
    path = os.path.join(args.work, "t8_pair.csv")
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz,species\n")
        f.write("%r,0.5,0.5,%r,%r,0,0,0\n" % (0.5 - r - gap / 2, r, v))
        f.write("%r,0.5,0.5,%r,%r,0,0,1\n" % (0.5 + r + gap / 2, r, -v))
    run = common.run_tsunagi(args.tsunagi, args.work, "t8_pair", [
        ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path), ("-dem_domain", "0,0,0,1,1,1"),
        ("-gravity", "0,0,0"), ("-dem_restitution", "1"), ("-dem_contact_tangential", "none"),
        ("-dem_young", "%r,%r" % (al_alloy[0], nylon[0])), ("-dem_poisson", "%r,%r" % (al_alloy[1], nylon[1])),
        ("-dem_density", "%r,%r" % (al_alloy[2], nylon[2])), ("-dem_dt_fraction", "0.005"),
        ("-dem_impact_speed", repr(2 * v)), ("-end_time", repr(gap / (2 * v) + 1.3 * t_c)),
        ("-output_every", repr(step))])
    monitor = common.read_csv(os.path.join(run, "monitor.csv"))
    measured = float(np.sum(monitor["contacts"] > 0)) * step
    final = read_output(run)["velocity"][:, 0]
    expected = np.array([((ma - mb) * v - 2 * mb * v) / (ma + mb), ((ma - mb) * v + 2 * ma * v) / (ma + mb)])
    print("  two species: contact %.5g s, Hertz %.5g s; rebound %s, elastic theory %s m/s"
          % (measured, t_c, final, expected))
    checks.less("two species: |contact time / Hertz(mixed E*) - 1|", abs(measured / t_c - 1), 0.01)
    checks.less("two species: max |v' - elastic theory| / v", float(np.abs(final - expected).max()) / v, 1e-3)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    load_references()
    reference, e_n = no_slip_restitution(1.5, TSUJI_ALPHA[0.5])
    finer, _ = no_slip_restitution(1.5, TSUJI_ALPHA[0.5], steps=80000)
    print("no-slip reference: e_n(alpha = %.5f) = %.5f, e_c(chi = 1.5) = %.6f, at half the step %.6f"
          % (TSUJI_ALPHA[0.5], e_n, reference, finer))
    checks.less("no-slip reference: |e_n(alpha(0.5)) - 0.5| (Tsuji table, 1e-4)", abs(e_n - 0.5), 2e-4)
    checks.less("no-slip reference: step convergence of e_c", abs(reference - finer), 1e-5)
    for law, stick in LAWS:
        print("\n=== -dem_contact_tangential %s ===" % law)
        LAW.update(name=law, stick=stick)
        tagged = LawChecks(checks, law)
        for test in (test4, test5, test6, test7, test8):
            test(args, tagged)
    two_species(args, checks)
    return checks.finish("Chung & Ooi (2011) tests 4-8", started)


if __name__ == "__main__":
    common.main_wrapper(main)
