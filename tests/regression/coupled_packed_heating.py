#!/usr/bin/python3
"""A packed bed heated by hot gas: the thermal front against Schumann's (1929) solution.

A column 8 x 160 x 8 mm (2 x 40 x 2 gas cells of 4 mm, periodic across) holds a simple cubic
lattice of 1280 touching spheres of d = 2 mm (eps = 1 - pi/6 = 0.476), held in place. Air
(rho 1.2 kg/m3, c_p 1007 J/(kg K), mu 1.8e-5 Pa s) at 300 K; from t = 0 air at 400 K enters
at the bottom at the superficial velocity U = 0.5 m/s. The solid's heat capacity is made
small (rho_s c_s = 2500 x 8.4 J/(m3 K)) so that the front crosses half the bed in 1.5 s.
No contact conduction, and the gas's own conduction along the bed is negligible (cell
Peclet number U h/(eps alpha) = 200): the model of Schumann (1929, J. Franklin Inst. 208:405),
  eps rho_g c_g dT_g/dt + rho_g c_g U dT_g/dz = h_v (T_s - T_g),
  (1 - eps) rho_s c_s dT_s/dt = h_v (T_g - T_s),
h_v = h a_v, a_v = 6 (1 - eps)/d, h from Ranz-Marshall at Re = rho U d/mu (the code's own law:
uniform here). In xi = h_v z/(rho_g c_g U), eta = h_v (t - eps z/U)/((1 - eps) rho_s c_s) its
solution is
  (T_g - T0)/(T_in - T0) = J(xi, eta),   (T_s - T0)/(T_in - T0) = 1 - J(eta, xi),
  J(x, y) = 1 - int_0^x exp(-y - s) I0(2 sqrt(y s)) ds
(0 where eta < 0: the gas has not arrived). The script checks its J against a fine
second-order box-scheme solution of the same equations (to 1e-3), then compares the code's
gas profile (cell means) and solid profile (means of the particles of each cell layer) at
t = 1.5 s with it. The gas cells are 0.85 heat-transfer lengths rho_g c_g U/h_v long, so the
TVD scheme's numerical dispersion and the first-order (backward-Euler) exchange smear the
front: the check is 5 % of T_in - T0 (max over the profile) and 2 % in the front position
(where T_s crosses the middle). Measured 2026-12-16 (max error gas / solid, front position):
  20 cells (8 mm):  6.6 % / 6.5 %, front -0.01 %
  40 cells (4 mm):  3.4 % / 3.3 %, front -0.24 %   (the CTest case)
  80 cells (2 mm):  1.7 % / 1.7 %, front -0.21 %
first order in the cell size, as the limiter near the front and the backward-Euler exchange are.
"""
import glob
import math
import os
import time

import h5py
import numpy as np

import common

D, RHO_S, C_S = 0.002, 2500.0, 8.4
RHO_G, C_G, MU, K_G = 1.2, 1007.0, 1.8e-5, 0.0257
U, T0, T_IN = 0.5, 300.0, 400.0
WIDTH, HEIGHT, CELLS = 0.008, 0.16, 40
END = 1.5
EPS = 1.0 - math.pi / 6.0


def i0_scaled(z):
    """exp(-z) I0(z) for z >= 0 without overflow (numpy's i0 below 700, the asymptotic series above)."""
    z = np.asarray(z, dtype=float)
    small = z < 600
    out = np.empty_like(z)
    out[small] = np.i0(z[small]) * np.exp(-z[small])
    big = z[~small]
    out[~small] = (1 + 1 / (8 * big) + 9 / (128 * big ** 2)) / np.sqrt(2 * math.pi * big)
    return out


def schumann_j(x, y, n=4001):
    """J(x, y) = 1 - int_0^x exp(-y - s) I0(2 sqrt(y s)) ds, by Simpson's rule on n points."""
    if x <= 0:
        return 1.0
    s = np.linspace(0.0, x, n)
    z = 2 * np.sqrt(y * s)
    integrand = np.exp(-(np.sqrt(y) - np.sqrt(s)) ** 2) * i0_scaled(z)  # = exp(-y-s) I0(z)
    h = s[1] - s[0]
    integral = h / 3 * (integrand[0] + integrand[-1] + 4 * integrand[1:-1:2].sum() + 2 * integrand[2:-1:2].sum())
    return 1.0 - integral


def box_scheme(xi_max, eta_max, n=400):
    """dTg/dxi = Ts - Tg, dTs/deta = Tg - Ts, Tg(0, eta) = 1, Ts(xi, 0) = 0, by the
    trapezoidal box scheme on an n x n grid; returns (xi, eta, Tg, Ts)."""
    xi = np.linspace(0, xi_max, n + 1)
    eta = np.linspace(0, eta_max, n + 1)
    a, b = 0.5 * (xi[1] - xi[0]), 0.5 * (eta[1] - eta[0])
    tg = np.zeros((n + 1, n + 1))
    ts = np.zeros((n + 1, n + 1))
    tg[:, 0] = np.exp(-xi)  # eta = 0: cold solid
    for j in range(n):
        tg[0, j + 1] = 1.0
        ts[0, j + 1] = (ts[0, j] + b * (tg[0, j] - ts[0, j] + tg[0, j + 1])) / (1 + b)
        for i in range(n):
            # Unknowns g = tg[i+1, j+1], s = ts[i+1, j+1]:
            #   s = ts[i+1,j] + b (tg[i+1,j] - ts[i+1,j] + g - s)
            #   g = tg[i,j+1] + a (ts[i,j+1] - tg[i,j+1] + s - g)
            rs = ts[i + 1, j] + b * (tg[i + 1, j] - ts[i + 1, j])
            rg = tg[i, j + 1] + a * (ts[i, j + 1] - tg[i, j + 1])
            # (1+b) s - b g = rs;  -a s + (1+a) g = rg
            det = (1 + b) * (1 + a) - a * b
            ts[i + 1, j + 1] = (rs * (1 + a) + b * rg) / det
            tg[i + 1, j + 1] = ((1 + b) * rg + a * rs) / det
    return xi, eta, tg, ts


def add_arguments(parser):
    parser.add_argument("--cells", type=int, default=40, help="gas cells along the bed (160 mm)")


def main():
    global CELLS
    args = common.parse_arguments(__doc__.splitlines()[0], add_arguments)
    CELLS = args.cells
    started = time.monotonic()
    checks = common.Checks()
    re = RHO_G * U * D / MU
    pr = C_G * MU / K_G
    h = (2.0 + 0.6 * math.sqrt(re) * pr ** (1.0 / 3.0)) * K_G / D
    h_v = h * 6.0 * (1.0 - EPS) / D
    length = RHO_G * C_G * U / h_v

    def dimensionless(z, t):
        return h_v * z / (RHO_G * C_G * U), h_v * (t - EPS * z / U) / ((1 - EPS) * RHO_S * C_S)

    def gas_exact(z, t):
        xi, eta = dimensionless(z, t)
        return 0.0 if eta <= 0 else schumann_j(xi, eta)

    def solid_exact(z, t):
        xi, eta = dimensionless(z, t)
        return 0.0 if eta <= 0 else 1.0 - schumann_j(eta, xi)

    # The reference checked against an independent solution of the same equations.
    xi_max, eta_max = dimensionless(HEIGHT, END)[0], dimensionless(0.0, END)[1]
    xi, eta, tg, ts = box_scheme(xi_max, eta_max)
    worst = 0.0
    for i in range(0, len(xi), 40):
        for j in range(40, len(eta), 40):
            worst = max(worst, abs(schumann_j(xi[i], eta[j]) - tg[i, j]), abs(1 - schumann_j(eta[j], xi[i]) - ts[i, j]))
    checks.less("reference: |Schumann J - box scheme| (self-check)", worst, 1e-3)

    options = [("-particles", None), ("-fluid", None), ("-heat", None), ("-dem_source", "lattice"),
               ("-dem_lattice_gap", "0"), ("-dem_size_parameters", repr(D)),
               ("-dem_source_region", common.csv_list([0, 0, 0, WIDTH, HEIGHT, WIDTH])),
               ("-dem_hold_particles", None), ("-dem_density", repr(RHO_S)), ("-dem_heat_capacity", repr(C_S)),
               ("-dem_initial_temperature", repr(T0)), ("-dem_conduction", "none"), ("-gravity", "0,-9.81,0"),
               ("-fluid_grid", "2,%d,2" % CELLS), ("-fluid_extent", common.csv_list([WIDTH, HEIGHT, WIDTH])),
               ("-fluid_density", repr(RHO_G)), ("-fluid_viscosity", repr(MU)), ("-fluid_heat_capacity", repr(C_G)),
               ("-fluid_conductivity", repr(K_G)), ("-fluid_initial_temperature", repr(T0)),
               ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"), ("-fluid_bc_zlo", "periodic"),
               ("-fluid_bc_zhi", "periodic"), ("-fluid_bc_ylo", "inlet"), ("-fluid_bc_ylo_velocity", "0,%r,0" % U),
               ("-fluid_bc_ylo_superficial", "true"), ("-fluid_bc_ylo_temperature", repr(T_IN)),
               ("-fluid_bc_yhi", "outlet"), ("-coupling_interval", "1"),
               ("-end_time", repr(END)), ("-output_every", repr(END / 3)), ("-monitor_every", "0.05")]
    run = common.run_tsunagi(args.tsunagi, args.work, "column", options)
    fields = common.field_files(run)[-1]
    with h5py.File(fields, "r") as f:
        t = float(np.ravel(f.attrs["time"])[0])
        gas = np.array(f["temperature"], dtype=float)  # (z, y, x): 2, 40, 2
    gas_profile = (gas.reshape(2, CELLS, 2).mean(axis=(0, 2)) - T0) / (T_IN - T0)
    particles = sorted(glob.glob(os.path.join(run, "particles_*.h5")))[-1]
    with h5py.File(particles, "r") as f:
        y = np.array(f["position"])[:, 1]
        tp = np.array(f["temperature"], dtype=float)
    layer = np.clip((y / (HEIGHT / CELLS)).astype(int), 0, CELLS - 1)
    solid_profile = (np.bincount(layer, tp, CELLS) / np.bincount(layer, minlength=CELLS) - T0) / (T_IN - T0)
    z = (np.arange(CELLS) + 0.5) * HEIGHT / CELLS
    gas_ref = np.array([gas_exact(zz, t) for zz in z])
    solid_ref = np.array([solid_exact(zz, t) for zz in z])
    gas_error = float(np.max(np.abs(gas_profile - gas_ref)))
    solid_error = float(np.max(np.abs(solid_profile - solid_ref)))

    def crossing(profile):
        k = int(np.nonzero(profile < 0.5)[0][0])
        return z[k - 1] + (profile[k - 1] - 0.5) / (profile[k - 1] - profile[k]) * (z[k] - z[k - 1])

    print("  solid profile (code): " + " ".join("%.3f" % v for v in solid_profile))
    print("  solid profile (ref):  " + " ".join("%.3f" % v for v in solid_ref))
    front, front_ref = crossing(solid_profile), crossing(solid_ref)
    print("  Re = %.2f, h = %.3f W/m2K, h_v = %.4g W/m3K, heat-transfer length %.2f mm (cells %.1f mm); t = %.3f s"
          % (re, h, h_v, 1e3 * length, 1e3 * HEIGHT / CELLS, t))
    print("  z (mm) | gas: code, Schumann | solid: code, Schumann")
    for k in range(0, CELLS, 4):
        print("  %6.1f | %.4f %.4f | %.4f %.4f" % (1e3 * z[k], gas_profile[k], gas_ref[k], solid_profile[k],
                                                 solid_ref[k]))
    print("  max error (of T_in - T0): gas %.4f, solid %.4f; solid front (T = middle) at %.2f mm, Schumann %.2f mm"
          % (gas_error, solid_error, 1e3 * front, 1e3 * front_ref))
    checks.less("gas profile: max |T - T_Schumann| / (T_in - T0)", gas_error, 0.05)
    fine = np.linspace(0.0, HEIGHT, 161)
    checks.figure("profiles", "Packed bed heated from below, t = %.3g s, %d cells along the bed" % (t, CELLS),
                  "height z (mm)", "(T - T0) / (T_in - T0)",
                  [("gas: Tsunagi (cell layers)", 1e3 * z, gas_profile, "o"),
                   ("solid: Tsunagi (particle layers)", 1e3 * z, solid_profile, "s"),
                   ("gas: Schumann (1929)", 1e3 * fine, [gas_exact(zz, t) for zz in fine], "k-"),
                   ("solid: Schumann (1929)", 1e3 * fine, [solid_exact(zz, t) for zz in fine], "k--")])
    checks.less("solid profile: max |T - T_Schumann| / (T_in - T0)", solid_error, 0.05)
    checks.less("solid front position: |z - z_Schumann| / z_Schumann", abs(front / front_ref - 1), 0.02)
    return checks.finish("Packed bed heated by hot gas (Schumann 1929)", started)


if __name__ == "__main__":
    common.main_wrapper(main)
