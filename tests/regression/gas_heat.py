#!/usr/bin/python3
"""Regression: the gas temperature (-heat) against closed forms and its own energy balance.

Two 2D gas-only scenes:
  front       uniform plug flow u = 1 m/s through a channel 1 m long (50 cells, inlet on
              x low, outlet on x high, slip walls), gas at 300 K, inlet gas at 400 K, no
              conduction: pure advection of a step, run to t = 0.5 s. Checks: the gas
              enthalpy changes by exactly the heat that entered through the faces (the
              conservative scheme: 1e-10 of the heat that entered); the step (T = 350 K) lies
              at x = u t within 1.5 cells; T stays within [300, 400] K to 1e-9 K (the TVD
              limiter); the gas leaving is still at 300 K. The same scene on 2 ranks gives
              the same temperatures to 1e-12 relative.
  conduction  gas at rest in a closed box 0.1 m long (10 cells), a heat flux q = 500 W/m² into
              the gas through the x-low wall, the x-high wall held at 300 K, the other walls
              adiabatic: the steady profile is T = 300 + q (L - x)/k, which the finite-volume
              scheme with its half-cell wall conductance reproduces exactly (the profile is
              linear), so the check is 1e-6 K after 25 decay times of the slowest mode
              exp(-α (π/2L)² t), whose amplitude (8/π²) q L/k = 33 K is then 5e-10 K.
              The enthalpy balance as above, against q A t. Then with the conductivity following
              Sutherland's law (-fluid_thermal_properties sutherland): the profile of the
              Kirchhoff transform, within 0.05 K on 10 cells and second order in the cell size.
  couette     a lid at 600 K moving over a wall at 300 K, mu and k by Sutherland's law: the
              velocity profile of uniform shear stress mu(T) du/dy across the Kirchhoff
              temperature, within 1 % of the lid speed (a constant viscosity's line is 5 %+
              away).
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

RHO, CP = 1.2, 1007.0
T0, T_IN = 300.0, 400.0
U, LENGTH, CELLS = 1.0, 1.0, 50
END_FRONT = 0.5
# Conduction: α = k/(ρ c_p) = 1e-3 m²/s; slowest mode of the Neumann/Dirichlet rod decays as
# exp(-α (π/(2L))² t): 25 decay times, its initial amplitude (8/π²)(q L/k) = 33 K becomes 5e-10 K.
K_COND, Q_WALL, L_COND, CELLS_COND = 1e-3 * RHO * CP, 500.0, 0.1, 10
END_CONDUCTION = 25.0 / (1e-3 * (math.pi / (2 * L_COND)) ** 2)


def base_options():
    return [("-fluid", None), ("-heat", None), ("-fluid_density", repr(RHO)), ("-fluid_heat_capacity", repr(CP)),
            ("-fluid_initial_temperature", repr(T0)), ("-fluid_viscosity", "1e-5")]


def last_temperature(run):
    path = common.field_files(run)[-1]
    with h5py.File(path, "r") as f:
        return np.array(f["temperature"], dtype=float), float(np.ravel(f.attrs["time"])[0])


def enthalpy_balance(run):
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    change = m["gas_enthalpy"][-1] - m["gas_enthalpy"][0]
    return change, m["gas_boundary_heat_in"][-1] - m["gas_boundary_heat_in"][0], m


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()

    front = base_options() + [
        ("-fluid_grid", "%d,2" % CELLS), ("-fluid_extent", common.csv_list([LENGTH, 0.04])),
        ("-fluid_bc_xlo", "inlet"), ("-fluid_bc_xlo_velocity", "1,0,0"), ("-fluid_bc_xlo_temperature", repr(T_IN)),
        ("-fluid_bc_xhi", "outlet"), ("-fluid_bc_ylo", "slip"), ("-fluid_bc_yhi", "slip"),
        ("-fluid_initial_velocity", "1,0,0"), ("-fluid_conductivity", "0"),
        ("-end_time", repr(END_FRONT)), ("-output_every", repr(END_FRONT)), ("-monitor_every", "0.05")]
    run = common.run_tsunagi(args.tsunagi, args.work, "front", front)
    T, t = last_temperature(run)
    change, heat_in, m = enthalpy_balance(run)
    expected_in = RHO * CP * U * 0.04 * (T_IN - T0) * t  # J/m: the inflow's excess enthalpy
    print("  front: t = %.4f s, enthalpy change %.9g J/m, heat in through the faces %.9g J/m "
          "(excess inflow rho c U A (T_in - T0) t = %.9g)" % (t, change, heat_in, expected_in))
    checks.less("front: |gas enthalpy change - heat in| / heat in", abs(change - heat_in) / abs(heat_in), 1e-10)
    profile = T.mean(axis=0)  # along x
    x = (np.arange(CELLS) + 0.5) * LENGTH / CELLS
    crossing = np.nonzero(profile < 0.5 * (T0 + T_IN))[0][0]
    # Linear interpolation of the 350 K crossing between the two cells around it.
    x_front = x[crossing - 1] + (profile[crossing - 1] - 0.5 * (T0 + T_IN)) / (
        profile[crossing - 1] - profile[crossing]) * (x[crossing] - x[crossing - 1])
    h = LENGTH / CELLS
    print("  front at x = %.4f m (u t = %.4f m); T in [%.12g, %.12g] K" % (x_front, U * t, T.min(), T.max()))
    checks.less("front: |x(T = 350 K) - u t| / cell", abs(x_front - U * t) / h, 1.5)
    checks.figure("front", "Temperature front advected at u = %g m/s, t = %g s (no conduction)" % (U, t), "x (m)",
                  "T (K)", [("Tsunagi (cell means)", x, profile, "o-"),
                            ("exact (a step at u t)", x, np.where(x < U * t, T_IN, T0), "k--")])
    checks.less("front: overshoot beyond [300, 400] K (TVD)", max(T.max() - T_IN, T0 - T.min(), 0.0), 1e-9, " K")
    checks.less("front: outlet gas temperature - 300 K", abs(m["gas_outlet_temperature"][-1] - T0), 1e-9, " K")
    run2 = common.run_tsunagi(args.tsunagi, args.work, "front_2ranks", front, ranks=2)
    T2, _ = last_temperature(run2)
    checks.less("front: 2 ranks against 1, max |dT| / T", float(np.max(np.abs(T2 - T)) / T_IN), 1e-12)

    conduction = base_options() + [
        ("-fluid_grid", "%d,1" % CELLS_COND), ("-fluid_extent", common.csv_list([L_COND, L_COND])),
        ("-fluid_conductivity", repr(K_COND)),
        ("-fluid_bc_xlo_thermal", "flux"), ("-fluid_bc_xlo_heat_flux", repr(Q_WALL)),
        ("-fluid_bc_xhi_thermal", "temperature"), ("-fluid_bc_xhi_temperature", repr(T0)),
        ("-end_time", repr(END_CONDUCTION)), ("-output_every", repr(END_CONDUCTION)), ("-monitor_every", "1")]
    run = common.run_tsunagi(args.tsunagi, args.work, "conduction", conduction)
    T, t = last_temperature(run)
    x = (np.arange(CELLS_COND) + 0.5) * L_COND / CELLS_COND
    exact = T0 + Q_WALL * (L_COND - x) / K_COND
    error = float(np.max(np.abs(T.mean(axis=0) - exact)))
    change, heat_in, _ = enthalpy_balance(run)
    scale = Q_WALL * L_COND * t  # J/m: what the flux wall alone gave
    print("  conduction: t = %.1f s, max |T - T_exact| = %.3g K (wall at x = 0: %.4f K, exact %.4f K); enthalpy "
          "change %.9g J/m, heat in %.9g J/m" % (t, error, T.mean(axis=0)[0], exact[0], change, heat_in))
    checks.less("conduction: max |T - (300 + q (L - x)/k)|", error, 1e-6, " K")
    conduction_profile = (x, T.mean(axis=0), exact)
    checks.less("conduction: |gas enthalpy change - heat in| / (q A t)", abs(change - heat_in) / scale, 1e-10)
    # The same rod with a conductivity that follows Sutherland's law (S = 194 K, k = K_COND at
    # 300 K): the steady profile solves the Kirchhoff form int_{300}^{T(x)} k(T) dT = q (L - x).
    def k_of(t):
        return K_COND * (t / 300.0) ** 1.5 * (300.0 + 194.0) / (t + 194.0)

    def kirchhoff(x):
        target, lo, hi = Q_WALL * (L_COND - x), 300.0, 600.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            ts = np.linspace(300.0, mid, 401)
            integral = np.trapz(k_of(ts), ts)
            lo, hi = (mid, hi) if integral < target else (lo, mid)
        return 0.5 * (lo + hi)

    errors = []
    for cells in (CELLS_COND, 2 * CELLS_COND):
        varying = [o for o in conduction if o[0] != "-fluid_grid"] + [
            ("-fluid_grid", "%d,1" % cells), ("-fluid_thermal_properties", "sutherland"),
            ("-fluid_reference_temperature", "300")]
        run = common.run_tsunagi(args.tsunagi, args.work, "conduction_sutherland_%d" % cells, varying)
        T, _ = last_temperature(run)
        xs = (np.arange(cells) + 0.5) * L_COND / cells
        errors.append(float(np.max(np.abs(T.mean(axis=0) - np.array([kirchhoff(x) for x in xs])))))
    print("  conduction with k(T) (Sutherland): max |T - Kirchhoff| = %.4g K (10 cells), %.4g K (20 cells)"
          % tuple(errors))
    checks.less("conduction, k(T): max |T - T_Kirchhoff| on 10 cells", errors[0], 0.05, " K")
    checks.figure("conduction", "Steady conduction, heat flux q at x = 0, 300 K at x = L (constant k)", "x (m)",
                  "T (K)", [("Tsunagi (cell centres)", conduction_profile[0], conduction_profile[1], "o"),
                            ("300 + q (L - x) / k", conduction_profile[0], conduction_profile[2], "k--")])
    checks.at_least("conduction, k(T): error ratio 10 -> 20 cells (second order: 4)", errors[0] / errors[1], 3.0)
    # Couette flow between a wall at 300 K and a lid at 600 K moving at 0.1 m/s, mu and k by
    # Sutherland's law (given at 300 K): the temperature solves the Kirchhoff form across the
    # gap, int_300^T k dT = (y/H) int_300^600 k dT, and the shear stress mu(T) du/dy is
    # uniform, so u(y) = U int_0^y dy'/mu / int_0^H dy'/mu, far from the linear profile of a
    # constant viscosity (mu(600 K)/mu(300 K) = 1.63).
    H, LID, NY = 0.01, 0.1, 16

    def k_couette(t):
        return 1.0 * (t / 300.0) ** 1.5 * (300.0 + 194.0) / (t + 194.0)

    def mu_couette(t):
        return 1e-3 * (t / 300.0) ** 1.5 * (300.0 + 110.4) / (t + 110.4)

    ts = np.linspace(300.0, 600.0, 3001)
    kirchhoff_integral = np.concatenate([[0.0], np.cumsum(0.5 * (k_couette(ts[1:]) + k_couette(ts[:-1])) *
                                                          np.diff(ts))])
    ys = np.linspace(0.0, H, 2001)
    temperature_y = np.interp(ys / H * kirchhoff_integral[-1], kirchhoff_integral, ts)
    inverse = 1.0 / mu_couette(temperature_y)
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (inverse[1:] + inverse[:-1]) * np.diff(ys))])
    couette = [("-fluid", None), ("-heat", None), ("-fluid_grid", "4,%d" % NY),
               ("-fluid_extent", common.csv_list([0.004, H])), ("-fluid_density", "1"), ("-fluid_viscosity", "1e-3"),
               ("-fluid_heat_capacity", "1000"), ("-fluid_conductivity", "1"), ("-fluid_initial_temperature", "300"),
               ("-fluid_thermal_properties", "sutherland"), ("-fluid_reference_temperature", "300"),
               ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
               ("-fluid_bc_ylo_thermal", "temperature"), ("-fluid_bc_ylo_temperature", "300"),
               ("-fluid_bc_yhi", "moving"), ("-fluid_bc_yhi_velocity", "%r,0,0" % LID),
               ("-fluid_bc_yhi_thermal", "temperature"), ("-fluid_bc_yhi_temperature", "600"),
               ("-end_time", "1"), ("-output_every", "1"), ("-monitor_every", "0.1")]
    run = common.run_tsunagi(args.tsunagi, args.work, "couette_sutherland", couette)
    fields = common.load_last_fields(run)
    u = fields["velocity"][..., 0].mean(axis=-1).ravel()  # (y) of the x component at cell centres
    yc = (np.arange(NY) + 0.5) * H / NY
    u_exact = LID * np.interp(yc, ys, cumulative) / cumulative[-1]
    error = float(np.max(np.abs(u - u_exact)) / LID)
    linear = float(np.max(np.abs(LID * yc / H - u_exact)) / LID)
    print("  Couette with mu(T): max |u - u_exact| = %.3g of U (the constant-viscosity line is %.3g of U away)"
          % (error, linear))
    checks.less("Couette, mu(T) and k(T): max |u - u_exact| / U", error, 0.01)
    checks.figure("couette", "Couette flow between 300 K and 600 K walls, Sutherland mu(T) and k(T)", "y (m)",
                  "u / U_lid", [("Tsunagi (cell centres)", yc, u / LID, "o"),
                                ("uniform-stress profile", yc, u_exact / LID, "k--"),
                                ("constant viscosity (linear)", yc, yc / H, ":")])
    checks.at_least("Couette: the exact profile is not the linear one (|linear - exact| / U)", linear, 0.05)
    return checks.finish("Gas temperature: advection, conduction, energy balance", started)


if __name__ == "__main__":
    common.main_wrapper(main)
