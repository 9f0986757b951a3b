#!/usr/bin/env python3
"""Chung & Ooi (2011) tests 5, 6 and 8 where the contact sticks or micro-slips, for each Mindlin law.

What is the truth here. In gross sliding every tangential law gives the impulse mu J_n
(dem_chung_ooi.py checks it). Below that, the rebound depends on how the law loads and
unloads. The published figures hold two kinds of curve (validation/reference/
chung_ooi_2011_test5_digitised.csv, chung_ooi_2011_tests6_8_digitised.csv):
- test 5's FEM curve, an elastic sphere with Coulomb friction at each point of the contact:
  the problem Maw, Barber & Fawcett (1976, Wear 38:101; 1981) solved with Mindlin &
  Deresiewicz's tractions. The method of dimensionality reduction maps that contact exactly
  onto a row of springs (mindlin_impact.py, model "mdr", 150 springs), and that reference
  lies within 0.09 of the FEM curve everywhere (the digitising error is about 0.03): the FEM
  and Mindlin-Deresiewicz theory agree, so they are the reference;
- the published DEM curves (test 5's per material, tests 6 and 8's only curves): lumped
  springs of codes the paper does not name. In test 5 they rise with a slope near 1.25 where
  the FEM's is about 0.7 and reach the plateau at x = 5 where the FEM does at 5.6; no Mindlin
  law with the paper's stiffness k_t = 8 G* sqrt(R* delta) gives them (the reference
  integrator needs about 0.45 of it). They are printed for comparison, not checked.
Checks:
1. -dem_contact_tangential mindlin_deresiewicz (8 slots) against the digitised FEM curve of
   test 5, steel (the FEM's nu is about 0.3): spin R w'/(mu v_n) within 0.15 at every x and
   0.08 RMS; the contact point's rebound v_c'/(mu v_n') within 0.3 and 0.15 RMS (the steep
   part of that curve near x = 5 moves 0.1 per 1 % in x). Tolerances: digitising +-0.03,
   the FEM's own difference from the theory (0.09 at most), the 8 slots (0.02).
2. Each law (mindlin, mindlin_total, mindlin_deresiewicz) against its own reference,
   integrated here from the law's equations (mindlin_impact.py: mdr with 150 springs as
   the law's limit, so the 8 slots' error is part of the tolerance; converged to 2e-3, which
   is checked once at twice the steps and springs), over the whole range
   of tests 5 (steel, polyethylene), 6 (Al alloy, nylon, rigid plane) and 8 (an Al sphere
   on a five times larger, 1000 times denser sphere of nylon's E and nu): spin within 0.03
   and beta within 0.02 for the lumped laws (the code's step and the spin's lever arm
   R - delta/2, which lowers the plateau by 5 delta_max/2R: added to the spin's tolerance);
   0.05 and 0.05 for mindlin_deresiewicz (its 8 slots: the error falls as 1/slots, 0.03 at
   the tail of test 6 with 8).
3. Passivity: a sphere with 7 G*/E* = 1.6 (alumina's E and nu, its own G) sticking on a
   rigid plane (mu = 1000, e = 1). The total spring returns more tangential speed than it
   took (its reference: e_c = 1.044); mindlin and mindlin_deresiewicz must not (e_c <= 1).
   The check on mindlin_total is that it does exceed 1: what the passivity check is for.
"""
import math
import time

import numpy as np

import common
import dem_chung_ooi as co
import mindlin_impact

LAWS = ("mindlin", "mindlin_total", "mindlin_deresiewicz")
REFERENCE_MODEL = {"mindlin": "mindlin", "mindlin_total": "total", "mindlin_deresiewicz": "mdr"}
TOLERANCE = {"mindlin": (0.03, 0.02), "mindlin_total": (0.03, 0.02), "mindlin_deresiewicz": (0.05, 0.05)}
X5 = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 9.0]
X6 = [0.5, 0.75, 1.0, 1.2, 1.45, 1.75, 2.1, 2.5, 3.0, 3.6, 4.5, 5.75, 7.8, 12.0, 24.0]


def digitised(table, **where):
    keep = np.ones(len(table["x"]), bool)
    for column, value in where.items():
        keep &= np.array([str(v) == str(value) or (not isinstance(value, str) and float(v) == value)
                          for v in table[column]])
    x = table["x"][keep].astype(float)
    y = table["y" if "y" in table else "beta"][keep].astype(float)
    order = np.argsort(x)
    return x[order], y[order]


def chi(sphere, wall=None):
    young, shear = co.moduli(sphere, wall)
    return mindlin_impact.chi_of(young, shear)


def test5(args, checks, curves5):
    (radius, e, mu), vn = co.TESTS[5], 5.0
    fem_x, fem_spin = digitised(curves5, quantity="spin", curve="fem")
    fem_rx, fem_rebound = digitised(curves5, quantity="rebound", curve="fem")
    x = np.array(X5)
    for name in ("steel", "polyethylene"):
        sphere = co.material(5, name)
        dem_x, dem_spin = digitised(curves5, quantity="spin", curve="dem_" + name)
        rows = [("x",) + tuple("%g" % v for v in x),
                ("FEM",) + tuple("%.2f" % v for v in np.interp(x, fem_x, fem_spin)),
                ("published DEM",) + tuple("%.2f" % v for v in np.interp(x, dem_x, dem_spin))]
        series = [("FEM (Chung & Ooi 2011)", fem_x, fem_spin, "k-"), ("published DEM", dem_x, dem_spin, "k:")]
        for law, marker in zip(LAWS, ("s", "^", "o")):
            outcome = co.wall_impacts(args, "t5s_" + name, sphere, None, radius, e, mu,
                                      [((mu * vn * v, -vn, 0.0), 0.0) for v in x], tangential=law)
            spin = np.array([-radius * w[2] / (mu * vn) for _, w, _ in outcome])
            rebound = np.array([(v[0] + radius * w[2]) / (mu * v[1]) for v, w, _ in outcome])
            _, impulse, e_n = mindlin_impact.impacts(mu * x, chi(sphere), mu, 0.0, REFERENCE_MODEL[law])
            reference = -2.5 * impulse / mu
            lever = 5 * 0.5 * max(overlap for _, _, overlap in outcome)  # the plateau 5 times delta_max/2R
            rows.append((law,) + tuple("%.2f" % v for v in spin))
            series.append((law, x, spin, marker))
            rows.append(("  reference",) + tuple("%.2f" % v for v in reference))
            checks.less("test 5 %s [%s]: max |spin - its law's reference|" % (name, law),
                        float(np.abs(spin - reference).max()), TOLERANCE[law][0] + lever)
            fem_error = spin - np.interp(x, fem_x, fem_spin)
            print("  test 5 %s [%s]: spin against FEM: RMS %.3f, max %.3f; against the published DEM: RMS %.3f"
                  % (name, law, math.sqrt(np.mean(fem_error ** 2)), np.abs(fem_error).max(),
                     math.sqrt(np.mean((spin - np.interp(x, dem_x, dem_spin)) ** 2))))
            if name == "steel" and law == "mindlin_deresiewicz":
                rebound_error = rebound - np.interp(x, fem_rx, fem_rebound)
                checks.less("test 5 steel [%s]: max |spin - FEM|" % law, float(np.abs(fem_error).max()), 0.15)
                checks.less("test 5 steel [%s]: RMS spin - FEM" % law, math.sqrt(np.mean(fem_error ** 2)), 0.08)
                checks.less("test 5 steel [%s]: max |rebound - FEM|" % law, float(np.abs(rebound_error).max()), 0.3)
                checks.less("test 5 steel [%s]: RMS rebound - FEM" % law,
                            math.sqrt(np.mean(rebound_error ** 2)), 0.15)
        checks.figure("test5_sticking_" + name, "Test 5, %s: rebound spin (e = 1, mu = %g)" % (name, mu),
                      "v_t / (mu v_n)", "R w' / (mu v_n)", series)
        print("\nTest 5, %s: R w'/(mu v_n) at x = v_t/(mu v_n)" % name)
        common.print_table(rows[0], rows[1:])


def test6_8(args, checks, curves68):
    (radius, e, mu), vn = co.TESTS[6], 0.2
    alpha = co.TSUJI_ALPHA[e]
    x = np.array(X6)
    spins = 3.5 * mu * (1 + e) * vn / (radius * x)
    al_alloy, nylon = co.material(6, "al_alloy"), co.material(6, "nylon")
    cases = [("test 6 Al alloy", al_alloy, None, dict(test=6, material="al_alloy")),
             ("test 6 nylon", nylon, None, dict(test=6, material="nylon")),
             ("test 8 Al on nylon-E sphere", al_alloy, nylon, dict(test=8, material="nylon", case="case_a"))]
    for label, sphere, other, published in cases:
        px, pbeta = digitised(curves68, **published)
        rows = [("x",) + tuple("%g" % v for v in x), ("published DEM",) + tuple("%.2f" % v for v in np.interp(x, px, pbeta))]
        for law in LAWS:
            if other is None:
                outcome = co.wall_impacts(args, "t6s_" + co.slug(label), sphere, None, radius, e, mu,
                                          [((0.0, -vn, 0.0), w0) for w0 in spins], tangential=law)
                beta = np.array([-(v[0] + radius * w[2]) / (radius * w0) for w0, (v, w, _) in zip(spins, outcome)])
                pair_chi = chi(sphere)
            else:
                beta, pair_chi = test8_runs(args, law, sphere, other, spins)
            w_out, _, _ = mindlin_impact.impacts(radius * spins / vn, pair_chi, mu, alpha, REFERENCE_MODEL[law])
            reference = -w_out / (radius * spins / vn)
            if law == "mindlin_deresiewicz" and other is None and label.endswith("alloy"):
                finer, _, _ = mindlin_impact.impacts(radius * spins / vn, pair_chi, mu, alpha, "mdr", steps=16000,
                                                     springs=300)
                checks.less("%s: the reference at twice the steps and springs, max |beta change|" % label,
                            float(np.abs(-finer / (radius * spins / vn) - reference).max()), 2e-3)
            rows.append((law,) + tuple("%.2f" % v for v in beta))
            rows.append(("  reference",) + tuple("%.2f" % v for v in reference))
            checks.less("%s [%s]: max |beta - its law's reference|" % (label, law),
                        float(np.abs(beta - reference).max()), TOLERANCE[law][1])
        print("\n%s: beta = -v_c'/v_c at x = 3.5 mu (1+e) v_n / v_c" % label)
        common.print_table(rows[0], rows[1:])


def test8_runs(args, law, sphere, other, spins):
    """Test 8's set-up (dem_chung_ooi.test8_impacts) at `spins`; returns beta per spin and the
    pair's chi."""
    r1 = co.TESTS[8][0]
    r2 = 5 * r1
    _, after, _, _, young, _ = co.test8_impacts(args, "t8s", law, sphere, other, spins)
    beta = []
    for k, w0 in enumerate(spins):
        u1, s1 = after["velocity"][2 * k:2 * k + 2], after["angular_velocity"][2 * k:2 * k + 2]
        slip = (u1[0, 1] + r1 * s1[0, 2]) - (u1[1, 1] - r2 * s1[1, 2])
        beta.append(-slip / (r1 * w0))
    _, shear = co.moduli(sphere, other)
    # m* of the pair is m1 to 1e-4: the scaled impact is a sphere on a plane of the pair's E*, G*.
    return np.array(beta), mindlin_impact.chi_of(young, shear)


def passivity(args, checks):
    (radius, _, _), speed = co.TESTS[4], 3.9
    alumina = co.material(4, "al_oxide")
    young_star = alumina[0] / (1 - alumina[1] ** 2)
    # 7 G*/E* = 1.6: G* = 1.6 E*/7, and for a rigid plane G* = G / (2 - nu).
    shear = 1.6 * young_star / 7 * (2 - alumina[1])
    sphere = alumina + (shear,)
    theta = math.radians(20)
    for law in LAWS:
        [(v, w, _)] = co.wall_impacts(args, "passive", sphere, None, radius, 1.0, 1000.0,
                                      [((speed * math.sin(theta), -speed * math.cos(theta), 0.0), 0.0)],
                                      tangential=law)
        e_c = (v[0] + radius * w[2]) / (speed * math.sin(theta))
        reference = float(mindlin_impact.impacts([1.0], chi(sphere), 1e9, 0.0, REFERENCE_MODEL[law])[0][0])
        print("  passivity, 7 G*/E* = %.3f, sticking: [%s] e_c = %.4f (reference %.4f)"
              % (chi(sphere), law, e_c, reference))
        if law == "mindlin_total":
            checks.at_least("passivity [%s]: e_c of a sticking impact at 7 G*/E* = 1.6 (it creates energy)" % law,
                            e_c, 1.0 + 1e-3)
        else:
            checks.less("passivity [%s]: e_c of a sticking impact at 7 G*/E* = 1.6" % law, e_c, 1.0)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    co.load_references()
    curves5 = common.reference_table("chung_ooi_2011_test5_digitised.csv")
    curves68 = common.reference_table("chung_ooi_2011_tests6_8_digitised.csv")
    test5(args, checks, curves5)
    test6_8(args, checks, curves68)
    passivity(args, checks)
    return checks.finish("Chung & Ooi (2011) tests 5, 6, 8: the sticking regime", started)


if __name__ == "__main__":
    common.main_wrapper(main)
