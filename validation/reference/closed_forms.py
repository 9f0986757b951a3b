#!/usr/bin/env python3
"""Writes the computed reference tables of this folder from their closed forms.

    /usr/bin/python3 validation/reference/closed_forms.py            # rewrite the tables
    /usr/bin/python3 validation/reference/closed_forms.py --check    # compare, exit 1 if any differs

Each table is an independent evaluation of a formula (or of a numerical integration) that a
test compares the code's own implementation with; the code never reads these tables. The
formulas, inputs and precision are stated in each table's header, which this script writes.
Only the Python standard library is used, so that the tables do not depend on the code.
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def tsuji_restitution(alpha, steps, clipped=True):
    """Restitution of m x'' = -k x^1.5 - alpha sqrt(m k) x^(1/4) x' (m = k = 1, v0 = 1) by RK4.
    clipped: the force is clipped at zero (no attraction, as Tsunagi's contact law): the
    contact ends when the overlap does or when the force vanishes while the spheres separate
    (from then on no force acts: the speed is the rebound speed). Not clipped (DPMFoam's
    pairSpringSliderDashpot, which attracts near the end of the contact): it ends when the
    overlap returns to 0, the speed interpolated to that instant."""
    h = 3.3 / steps  # the elastic contact lasts 3.2145 time units at m = k = v0 = 1

    def acceleration(x, v):
        if x <= 0:
            return 0.0
        a = -x ** 1.5 - alpha * x ** 0.25 * v
        return min(a, 0.0) if clipped else a

    x, v = 0.0, 1.0
    for _ in range(50 * steps):  # an overdamped unclipped contact creeps back for ever: e = 0
        k1x, k1v = v, acceleration(x, v)
        k2x, k2v = v + h / 2 * k1v, acceleration(x + h / 2 * k1x, v + h / 2 * k1v)
        k3x, k3v = v + h / 2 * k2v, acceleration(x + h / 2 * k2x, v + h / 2 * k2v)
        k4x, k4v = v + h * k3v, acceleration(x + h * k3x, v + h * k3v)
        x_new = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v_new = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if not clipped and x_new <= 0:
            return -(v + (v_new - v) * x / (x - x_new))
        x, v = x_new, v_new
        if x <= 0 or (v < 0 and acceleration(x, v) == 0.0):
            return -v
    return 0.0


def tsuji_alpha(e, clipped=True):
    """alpha giving restitution e, by bisection (e falls monotonically with alpha)."""
    lo, hi = 0.0, 10.0
    for _ in range(34):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if tsuji_restitution(mid, 20000, clipped) > e else (lo, mid)
    return 0.5 * (lo + hi)


def tsuji_table():
    header = """\
# Hertz contact with Tsuji's nonlinear damping: the damping constant alpha for a restitution e.
# Model: Y. Tsuji, T. Tanaka and T. Ishida (1992), Powder Technol. 71, 239-250:
#   m* x'' = -kappa x^(3/2) - alpha sqrt(m* kappa) x^(1/4) x'
#   (x the overlap, m* the reduced mass, kappa the Hertz constant 4/3 E* sqrt(R*)), the force
#   clipped at zero at the end of the contact (no attraction). In these variables e depends
#   on alpha alone, not on the impact speed, the masses or the moduli.
# Obtained: computed by validation/reference/closed_forms.py (RK4 over 1/20000 of 3.3
#   contact-time units, alpha by bisection to 1e-9); five decimals, accurate to about 1e-5.
#   Not data: an independent evaluation of the model, for the code's own alpha(e).
# Units: none.
# Used by: tests/unit/test_contact.cpp (Tsuji damping), tests/regression/dem_chung_ooi.py.
e,alpha
"""
    rows = ["%.2f,%.5f" % (e, tsuji_alpha(e))
            for e in (0.05, 0.10, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.85, 0.90, 0.95, 0.98, 0.99)]
    return header + "\n".join(rows) + "\n"


def dashpot_table():
    header = """\
# Linear spring with a linear dashpot: damping ratio and contact duration for a restitution e.
# Model: m* x'' = -k x - eta x' (Cundall and Strack 1979), the force allowed to turn
#   attractive before the spheres part (it is not clipped). Exact solution of the damped
#   oscillator: e = exp(-pi zeta / sqrt(1 - zeta^2)), i.e. zeta = -ln e / sqrt(pi^2 + ln^2 e),
#   with zeta = eta / (2 sqrt(m* k)), and contact duration t_c = pi / (omega_0 sqrt(1 - zeta^2)),
#   omega_0 = sqrt(k / m*). With the force clipped at zero the realised e is a little higher.
# Obtained: computed from those formulas by validation/reference/closed_forms.py (six decimals).
# Units: none (tc_times_omega0 = t_c omega_0).
# Used by: tests/unit/test_contact.cpp (linear spring-dashpot).
e,zeta,tc_times_omega0
"""
    rows = []
    for e in (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99, 1.0):
        log_e = math.log(e)
        zeta = -log_e / math.sqrt(math.pi ** 2 + log_e ** 2)
        rows.append("%g,%.6f,%.6f" % (e, zeta + 0.0, math.pi / math.sqrt(1 - zeta ** 2)))
    return header + "\n".join(rows) + "\n"


def hertz_impact(young, poisson, density, radius, speed, partner):
    """(E*, R*, m*, max overlap, peak force, duration) of an elastic Hertz impact of a sphere on
    an identical sphere (partner 'sphere', `speed` the relative speed) or on a rigid plane."""
    mass = 4.0 / 3.0 * math.pi * radius ** 3 * density
    compliance = (1 - poisson ** 2) / young
    if partner == "sphere":
        e_star, r_star, m_star = 1 / (2 * compliance), radius / 2, mass / 2
    else:
        e_star, r_star, m_star = 1 / compliance, radius, mass
    overlap = (15 * m_star * speed ** 2 / (16 * e_star * math.sqrt(r_star))) ** 0.4
    force = 4.0 / 3.0 * e_star * math.sqrt(r_star) * overlap ** 1.5
    # t_c = 2.9432 x_max / v exactly (the integral of the elastic Hertz impact).
    duration = 2 * overlap / speed * math.sqrt(math.pi) * math.gamma(0.4) / math.gamma(0.9) / 2.5
    return e_star, r_star, m_star, overlap, force, duration


def hertz_table():
    header = """\
# Elastic Hertz impacts of Chung and Ooi's (2011) tests 1 and 2: maximum overlap, peak force
# and contact duration.
# Cases: Y. C. Chung and J. Y. Ooi (2011), Granular Matter 13, 643-656, tests 1 (two identical
#   spheres, relative speed 20 m/s) and 2 (a sphere on a rigid plane, 0.2 m/s); materials of
#   chung_ooi_2011_materials.csv.
# Model: F = 4/3 E* sqrt(R*) x^(3/2), 1/E* = sum (1 - nu^2)/E over the bodies (rigid plane: 0),
#   1/R* = 1/R1 + 1/R2, 1/m* = 1/m1 + 1/m2 (plane: R2, m2 infinite). Energy balance gives
#   x_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and F_max = F(x_max); the duration is
#   t_c = 2 (x_max / v) sqrt(pi) Gamma(2/5) / (Gamma(9/10) 5/2) = 2.9432 x_max / v
#   (= 3.2145 (m*/kappa)^(2/5) v^(-1/5), kappa = 4/3 E* sqrt(R*)).
# Obtained: computed from those formulas by validation/reference/closed_forms.py.
# Units: SI (Pa, m, kg, m/s, m, N, s).
# Used by: tests/unit/test_contact.cpp (Hertz impacts, walls of a given material).
case,young_star_Pa,radius_star_m,mass_star_kg,speed_m_s,max_overlap_m,peak_force_N,duration_s
"""
    cases = (("test1_glass", "glass", 20.0, "sphere"), ("test1_limestone", "limestone", 20.0, "sphere"),
             ("test2_al_alloy_rigid_plane", "al_alloy", 0.2, "plane"),
             ("test2_mg_alloy_rigid_plane", "mg_alloy", 0.2, "plane"))
    materials = chung_ooi_materials()
    rows = []
    for name, material, speed, partner in cases:
        m = materials[(1 if name.startswith("test1") else 2, material)]
        values = hertz_impact(m["young_Pa"], m["poisson"], m["density_kg_m3"], m["radius_m"], speed, partner)
        rows.append("%s,%.6g,%.6g,%.6g,%g,%.6g,%.6g,%.6g" % ((name,) + values[:3] + (speed,) + values[3:]))
    return header + "\n".join(rows) + "\n"


def chung_ooi_materials():
    """{(test, material): row} of chung_ooi_2011_materials.csv (transcribed, not computed)."""
    rows = read_table(os.path.join(HERE, "chung_ooi_2011_materials.csv"))
    return {(int(r["test"]), r["material"]): {k: float(v) for k, v in r.items() if k not in ("test", "material")}
            for r in rows}


def ranz_marshall_table():
    # The inputs of the case (see the header).
    d, rho_p, cp_p, t_p0 = 0.0036, 8850.0, 55.0354860, 373.15
    rho_g, mu_g, k_g, cp_g, u, eps, t_g = 1.1854, 1.85e-5, 0.026, 1007.0, 6.0, 0.997576, 298.15
    re = rho_g * eps * u * d / mu_g
    pr = cp_g * mu_g / k_g
    nu = 2 + 0.6 * re ** 0.5 * pr ** (1.0 / 3.0)
    h = nu * k_g / d
    tau = rho_p * cp_p * d / (6 * h)
    header = """\
# One hot sphere cooled by a uniform gas stream: its temperature over time (lumped capacitance,
# Ranz-Marshall convection).
# Case: the heat-transfer tutorial of CFDEMcoupling-PFM (cfdemSolverRhoPimple,
#   HeatTransferRanzMarshall; after Z. Y. Zhou, A. B. Yu and P. Zulli, AIChE J. 55 (2009)
#   868-884): a nickel-like sphere, d = 3.6 mm, rho_p = 8850 kg/m3, c_p = 55.0354860 J/(kg K)
#   (small on purpose, for a short run), T0 = 373.15 K, held in air at T_g = 298.15 K,
#   rho_g = 1.1854 kg/m3, mu_g = 1.85e-5 Pa s, k_g = 0.026 W/(m K), c_p,g = 1007 J/(kg K),
#   u = 6 m/s, the cell's void fraction eps = 0.997576 (the particle's own volume).
# Model: Re = rho_g eps u d / mu_g, Pr = c_p,g mu_g / k_g, Nu = 2 + 0.6 Re^(1/2) Pr^(1/3)
#   (W. E. Ranz and W. R. Marshall 1952), h = Nu k_g / d, tau = rho_p c_p d / (6 h),
#   T(t) = T_g + (T0 - T_g) exp(-t / tau).
#   Here Re = %.4f, Pr = %.5f, Nu = %.5f, h = %.4f W/(m2 K), tau = %.5f s.
# Obtained: computed from those formulas by validation/reference/closed_forms.py (four decimals).
# Units: s, K.
# Used by: tests/unit/test_heat_transfer.cpp, tests/regression/coupled_heat.py.
t_s,T_particle_K
""" % (re, pr, nu, h, tau)
    rows = ["%g,%.4f" % (t, t_g + (t_p0 - t_g) * math.exp(-t / tau))
            for t in (0, 0.5, 1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20)]
    return header + "\n".join(rows) + "\n"


ZS_POROSITIES = (0.34, 0.36, 0.38, 0.40, 0.42, 0.44)


def zehner_schluender(kappa, eps):
    """k_e/k_g of a packed bed of spheres, Zehner & Schluender (1970) without radiation, the
    Smoluchowski reduction and the flattening term (see the table's header)."""
    b = 1.25 * ((1 - eps) / eps) ** (10.0 / 9.0)
    n = 1 - b / kappa
    core = 2 / n * (b * (kappa - 1) / (n * n * kappa) * math.log(kappa / b) - (b + 1) / 2 - (b - 1) / n)
    return 1 - math.sqrt(1 - eps) + math.sqrt(1 - eps) * core


def zehner_schluender_table():
    header = """\
# Effective conductivity of a packed bed of spheres in a stagnant gas, k_e/k_g, against the
# conductivity ratio k_s/k_g, at six porosities.
# Model: P. Zehner and E. U. Schluender (1970), Chem. Ing. Tech. 42, 933-941, in the form of
#   E. Tsotsas, VDI Heat Atlas (2nd ed. 2010) D6.3 with its shape factor for spheres:
#   k_e/k_g = 1 - sqrt(1 - eps) + sqrt(1 - eps) k_c,
#   k_c = 2/N [ B (kappa - 1)/(N^2 kappa) ln(kappa/B) - (B + 1)/2 - (B - 1)/N ],
#   N = 1 - B/kappa,  B = 1.25 ((1 - eps)/eps)^(10/9),  kappa = k_s/k_g.
#   Not included: radiation; the Smoluchowski reduction of the gas (Bauer and Schluender 1978;
#   a factor 1/(1 + l/d), l/d about 1e-4 for 2 mm spheres in air at 1 atm); the flattening
#   term phi k_s (phi = 0.0077 of Bauer and Schluender is a fitted contact area; the glass
#   spheres of the tests touch on Hertz spots of a/R about 1e-3, phi = (a/R)^2 about 1e-6).
# Obtained: computed from that formula by validation/reference/closed_forms.py (five
#   significant digits). A formula fitted to measured beds, not data.
# Units: none (k_e/k_g; kappa = k_s/k_g).
# Used by: tests/regression/dem_gas_conduction.py.
kappa,%s
""" % ",".join("eps_%.2f" % e for e in ZS_POROSITIES)
    rows = ["%g,%s" % (k, ",".join("%.5g" % zehner_schluender(k, e) for e in ZS_POROSITIES))
            for k in (2, 5, 10, 20, 30, 50, 100, 200, 300, 500, 1000, 2000)]
    return header + "\n".join(rows) + "\n"


# Glass spheres in air at 20 C, the bed of tests/regression/bed_wall_heat.py.
MW_PARTICLE = dict(d=1e-3, rho_p=2500.0, c_p=840.0)
MW_GAS = dict(rho_g=1.2, mu=1.8e-5, k_g=0.0257, c_pg=1007.0)
MW_POROSITIES = (0.34, 0.36, 0.38, 0.40, 0.42, 0.44, 0.46)
MW_RATIOS = (1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0)
G = 9.81


def ergun_minimum_fluidization(eps, d, rho_p, rho_g, mu):
    """U at which Ergun's pressure drop carries a bed of void fraction eps (a quadratic in U)."""
    a = 150.0 * mu * (1 - eps) ** 2 / (eps ** 3 * d * d)
    b = 1.75 * rho_g * (1 - eps) / (eps ** 3 * d)
    c = (1 - eps) * (rho_p - rho_g) * G
    return (math.sqrt(a * a + 4 * b * c) - a) / (2 * b)


def molerus_wirth(u, u_mf, eps_mf, rho_p, c_p, rho_g, mu, k_g, c_pg):
    """Bed-to-wall h (W/(m^2 K)) of a bubbling bed, Molerus & Wirth (1997), the form for
    10^2 <= Ar <= 10^5: particle convection plus gas convection, on the laminar length l."""
    excess = u - u_mf
    density_ratio = rho_g / (rho_p - rho_g)
    length = (mu / (math.sqrt(G) * (rho_p - rho_g))) ** (2.0 / 3.0)
    capacity_ratio = k_g / (2 * c_p * mu)
    velocity_group = (rho_p * c_p / (k_g * G)) ** (1.0 / 3.0) * excess
    relative_excess = excess / u_mf
    damping = 1 + capacity_ratio * (1 + 0.28 * (1 - eps_mf) ** 2 * math.sqrt(density_ratio)
                                    * velocity_group ** 2 / relative_excess)
    particles = 0.125 * (1 - eps_mf) / damping / (1 + 33.3 / (relative_excess ** (1.0 / 3.0) * velocity_group))
    prandtl = mu * c_pg / k_g
    gas = 0.165 * prandtl ** (1.0 / 3.0) * density_ratio ** (1.0 / 3.0) / (1 + 0.05 / relative_excess)
    return (particles + gas) * k_g / length


def molerus_wirth_table():
    p, g = MW_PARTICLE, MW_GAS
    archimedes = g["rho_g"] * (p["rho_p"] - g["rho_g"]) * G * p["d"] ** 3 / g["mu"] ** 2
    header = """\
# Bed-to-wall heat transfer coefficient h of a bubbling fluidized bed against the excess gas
# velocity, for glass spheres of d = %(d)g m, rho_p = %(rho_p)g kg/m3, c_p = %(c_p)g J/(kg K) in
# air (rho_g = %(rho_g)g kg/m3, mu = %(mu)g Pa s, k_g = %(k_g)g W/(m K), c_pg = %(c_pg)g J/(kg K)),
# g = 9.81 m/s2: Ar = %(ar).4g.
# Model: O. Molerus and K.-E. Wirth (1997), Heat Transfer in Fluidized Beds, Chapman & Hall
#   (after O. Molerus, A. Burschka and S. Dietz 1995, Chem. Eng. Sci. 50, 879-885), the form for
#   Geldart A and B beds in the range 10^2 <= Ar <= 10^5 (laminar and transitional flow round
#   the particles; the book's "mixed" regime). Transcribed from the public MATLAB code of the
#   sandTES Engineering Manual (S. Thanheiser, github.com/sthanhe/engMan, @FluBed/FluBed.m,
#   which cites the book's equations), not checked against the book itself:
#   h l / k_g = 0.125 (1 - eps_mf) / (1 + k_g/(2 c_p mu) [1 + 0.28 (1 - eps_mf)^2
#                 sqrt(rho_g/(rho_p - rho_g)) X^2 U_mf/(U - U_mf)])
#               / (1 + 33.3 / [((U - U_mf)/U_mf)^(1/3) X])
#             + 0.165 Pr^(1/3) (rho_g/(rho_p - rho_g))^(1/3) / (1 + 0.05 U_mf/(U - U_mf)),
#   l = (mu/(sqrt(g) (rho_p - rho_g)))^(2/3) the laminar length, X = (rho_p c_p/(k_g g))^(1/3)
#   (U - U_mf), Pr = mu c_pg / k_g; c_p is the particles'. The first term is the particle
#   convection, the second the gas convection. U_mf here is Ergun's for the bed's eps_mf
#   (150 and 1.75), the law the code's drag uses below eps = 0.8.
# Obtained: computed from that formula by validation/reference/closed_forms.py (five
#   significant digits). A correlation fitted to measured beds, not data; the scatter of the
#   measurements about it is not stated here (the book was not at hand: the test's 30 %% is
#   an assumed band, to be replaced by the book's figure).
# Units: U_mf, U m/s; h W/(m^2 K); Nu = h l / k_g.
# Used by: tests/regression/bed_wall_heat.py.
eps_mf,U_mf,U_over_Umf,U,h,Nu
""" % dict(p, **g, ar=archimedes)
    length = (g["mu"] / (math.sqrt(G) * (p["rho_p"] - g["rho_g"]))) ** (2.0 / 3.0)
    rows = []
    for eps in MW_POROSITIES:
        u_mf = ergun_minimum_fluidization(eps, p["d"], p["rho_p"], g["rho_g"], g["mu"])
        for ratio in MW_RATIOS:
            h = molerus_wirth(ratio * u_mf, u_mf, eps, p["rho_p"], p["c_p"], g["rho_g"], g["mu"], g["k_g"], g["c_pg"])
            rows.append("%.2f,%.5g,%g,%.5g,%.5g,%.5g" % (eps, u_mf, ratio, ratio * u_mf, h, h * length / g["k_g"]))
    return header + "\n".join(rows) + "\n"


def read_table(path):
    """Rows of a CSV of this folder as {column: text}, '#' lines skipped."""
    with open(path) as f:
        lines = [line.strip() for line in f if line.strip() and not line.startswith("#")]
    header = lines[0].split(",")
    return [dict(zip(header, line.split(","))) for line in lines[1:]]


TABLES = {
    "tsuji_damping_alpha.csv": tsuji_table,
    "linear_dashpot_restitution.csv": dashpot_table,
    "hertz_impacts_chung_ooi.csv": hertz_table,
    "ranz_marshall_single_particle.csv": ranz_marshall_table,
    "zehner_schluender_1970.csv": zehner_schluender_table,
    "molerus_wirth_1997.csv": molerus_wirth_table,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="compare the tables with their formulas; write nothing")
    args = parser.parse_args()
    differing = []
    for name, make in TABLES.items():
        path = os.path.join(HERE, name)
        text = make()
        if args.check:
            with open(path) as f:
                if f.read() != text:
                    differing.append(name)
        else:
            with open(path, "w") as f:
                f.write(text)
    if differing:
        print("differs from its formulas: " + ", ".join(differing) + " (run closed_forms.py to rewrite)")
        sys.exit(1)
    print("%s %d tables" % ("checked" if args.check else "wrote", len(TABLES)))


if __name__ == "__main__":
    main()
