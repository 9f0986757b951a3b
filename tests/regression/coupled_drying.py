#!/usr/bin/python3
"""Drying of a single wet particle in a warm air stream (-heat -mass).

The particle of coupled_heat.py's single case (d = 3.6 mm, held, in 21.6 mm gas cells, air at
6 m/s), porous and wet: rho_p = 1500 kg/m3, c_p 840 J/(kg K) plus its water's 4186; the air
at 333.15 K with a vapour mass fraction of 0.005; Ranz-Marshall for heat and (Sherwood,
Sc = mu/(rho D_v), D_v = 2.6e-5 m2/s) for mass; latent heat 2.45e6 J/kg.

The particle starts at the wet-bulb temperature T_wb of its own model, solved here by
bisection from the steady balance of its surface,
  h pi d^2 (T_g - T_wb) = h_fg k_m pi d^2 rho_g (Y_s(T_wb) - Y_g),
with h and k_m of the laws at Re = rho U d/mu and the code's saturation curve (Antoine,
coupling/drying.h; its own unit test holds it to the steam tables).
1. constant rate (moisture 0.3, critical 0.1): over 1-4 s the drying rate m dX/dt equals
   k_m pi d^2 rho_g (Y_s(T_p) - Y_g) at the particle's mean temperature within 2 % (issue 5),
   and T_p stays within 0.3 K of T_wb (the latent heat balances the convection: a check of
   the coupling of the two exchanges that the rate alone would not make);
2. falling rate (moisture 0.05 < critical 0.1, equilibrium 0): the rate over 0-2 s equals
   f(X) times the constant rate at the same T_p, f = X/X_cr at the mean X, within 2 %;
3. in both, the water is conserved: particle water + vapour in the gas - vapour that entered
   through the faces is constant to 1e-10 of the water evaporated.
"""
import math
import os
import time

import numpy as np

import common

D, RHO_P, CP_P = 0.0036, 1500.0, 840.0
RHO_G, MU, K_G, CP_G, U = 1.1854, 1.85e-5, 0.026, 1007.0, 6.0
T_G, Y_G, D_V, H_FG, P_AMB = 333.15, 0.005, 2.6e-5, 2.45e6, 101325.0
CELL = 0.0216


def y_sat(T):
    ps = 133.322368 * 10 ** (8.07131 - 1730.63 / (233.426 + T - 273.15))
    return 0.622 * ps / (P_AMB - 0.378 * ps)


def coefficients():
    re = RHO_G * U * D / MU
    pr, sc = CP_G * MU / K_G, MU / (RHO_G * D_V)
    h = (2 + 0.6 * math.sqrt(re) * pr ** (1 / 3)) * K_G / D
    k_m = (2 + 0.6 * math.sqrt(re) * sc ** (1 / 3)) * D_V / D
    return h, k_m


def wet_bulb():
    h, k_m = coefficients()
    lo, hi = 273.2, T_G
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        residual = h * (T_G - mid) - H_FG * k_m * RHO_G * (y_sat(mid) - Y_G)
        lo, hi = (mid, hi) if residual > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    h, k_m = coefficients()
    t_wb = wet_bulb()
    area = math.pi * D * D
    mass = RHO_P * math.pi / 6 * D ** 3
    print("  h = %.3f W/m2K, k_m = %.5f m/s, wet bulb %.3f K (Y_s %.5f)" % (h, k_m, t_wb, y_sat(t_wb)))
    sphere = os.path.join(args.work, "sphere.csv")
    with open(sphere, "w") as f:
        f.write("x,y,z,r\n%r,%r,%r,%r\n" % (1.5 * CELL, 2.5 * CELL, 1.5 * CELL, 0.5 * D))
    base = [("-particles", None), ("-fluid", None), ("-heat", None), ("-mass", None), ("-dem_source", "file"),
            ("-dem_source_file", sphere), ("-dem_density", repr(RHO_P)), ("-dem_heat_capacity", repr(CP_P)),
            ("-dem_initial_temperature", repr(t_wb)), ("-dem_hold_particles", None), ("-gravity", "0,0,0"),
            ("-fluid_grid", "3,6,3"), ("-fluid_extent", common.csv_list([3 * CELL, 6 * CELL, 3 * CELL])),
            ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"), ("-fluid_bc_zlo", "periodic"),
            ("-fluid_bc_zhi", "periodic"), ("-fluid_bc_ylo", "inlet"), ("-fluid_bc_ylo_velocity", "0,6,0"),
            ("-fluid_bc_ylo_temperature", repr(T_G)), ("-fluid_bc_ylo_vapour", repr(Y_G)), ("-fluid_bc_yhi", "outlet"),
            ("-fluid_initial_velocity", "0,6,0"), ("-fluid_initial_temperature", repr(T_G)),
            ("-fluid_initial_vapour", repr(Y_G)), ("-fluid_density", repr(RHO_G)), ("-fluid_viscosity", repr(MU)),
            ("-fluid_conductivity", repr(K_G)), ("-fluid_heat_capacity", repr(CP_G)),
            ("-fluid_vapour_diffusivity", repr(D_V)), ("-coupling_latent_heat", repr(H_FG)),
            ("-coupling_critical_moisture", "0.1"), ("-coupling_equilibrium_moisture", "0"),
            ("-coupling_interval", "1"), ("-monitor_every", "0.05"), ("-output_every", "1")]

    def water_balance(m):
        total = m["particle_water"] + m["gas_vapour_mass"] - m["gas_vapour_boundary_in"]
        return float(np.max(np.abs(total - total[0])) / max(m["evaporated"][-1], 1e-300))

    def window_rate(m, t0, t1):
        w = (m["time"] >= t0) & (m["time"] <= t1)
        t, x = m["time"][w], m["particle_mean_moisture"][w]
        slope = np.polyfit(t, x, 1)[0]
        return -mass * slope, float(np.mean(m["particle_mean_temperature"][w])), float(np.mean(x))

    run = common.run_tsunagi(args.tsunagi, args.work, "constant", base + [("-dem_initial_moisture", "0.3"),
                                                                          ("-end_time", "4")])
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    rate, t_p, _ = window_rate(m, 1.0, 4.0)
    expected = k_m * area * RHO_G * (y_sat(t_p) - Y_G)
    print("  constant rate: %.6g kg/s at T_p = %.3f K; Sherwood: %.6g kg/s; T_p range %.3f-%.3f K"
          % (rate, t_p, expected, m["particle_mean_temperature"].min(), m["particle_mean_temperature"].max()))
    checks.less("constant rate: |rate / (k_m A rho (Y_s - Y_g)) - 1|", abs(rate / expected - 1), 0.02)
    at_1s = float(np.interp(1.0, m["time"], m["particle_mean_moisture"]))
    checks.figure("constant_rate", "Constant-rate drying of a wet 3.6 mm particle (X0 = 0.3)", "t (s)",
                  "moisture X (kg water / kg dry solid)",
                  [("Tsunagi", m["time"], m["particle_mean_moisture"], "-"),
                   ("Sherwood rate k_m A rho (Y_s - Y_g) (through X at 1 s)", m["time"][::8],
                    at_1s - expected / mass * (m["time"][::8] - 1.0), "o")])
    checks.less("constant rate: max |T_p - T_wet-bulb|", float(np.max(np.abs(m["particle_mean_temperature"] - t_wb))),
                0.3, " K")
    checks.less("constant rate: water balance / evaporated", water_balance(m), 1e-10)

    run = common.run_tsunagi(args.tsunagi, args.work, "falling", base + [("-dem_initial_moisture", "0.05"),
                                                                         ("-end_time", "2")])
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    rate, t_p, x = window_rate(m, 0.0, 2.0)
    expected = (x / 0.1) * k_m * area * RHO_G * (y_sat(t_p) - Y_G)
    print("  falling rate: %.6g kg/s at X = %.4f, T_p = %.3f K; f(X) times Sherwood: %.6g kg/s" % (rate, x, t_p,
                                                                                               expected))
    checks.less("falling rate: |rate / (f(X) k_m A rho (Y_s - Y_g)) - 1|", abs(rate / expected - 1), 0.02)
    checks.less("falling rate: water balance / evaporated", water_balance(m), 1e-10)
    return checks.finish("Drying of a single wet particle", started)


if __name__ == "__main__":
    common.main_wrapper(main)
