#!/usr/bin/python3
"""Regression: steady plane Poiseuille flow, driven two ways.

(a) Periodic channel: periodic in x, no-slip walls at y = 0 and y = H, body force f along
    x. Steady state u = f/(2 nu) y (H - y), v = 0, centre-line speed U_c = f H^2/(8 nu).
(b) Inlet/outlet channel of length 2H: a parabolic inlet u = 6 U y(H - y)/H^2 (mean U,
    peak 1.5 U), a pressure outlet, no-slip walls. The inlet profile is already the fully
    developed one, so the steady state is that parabola all along the channel with the
    pressure gradient dp/dx = -12 mu U / H^2.

Both runs start from rest. The slowest transient mode decays as exp(-pi^2 nu t / H^2);
the end time makes its remaining amplitude a small fraction of the tolerances, and the
script checks that (the change over the last 10 % of the run), so that a shortened run
cannot pass for a steady one or fail for being unsteady.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import numpy as np  # noqa: E402

H = 1.0           # channel height
NU = 0.1          # kinematic = dynamic viscosity (density 1)
U_C = 1.0         # (a) centre-line speed
U_MEAN = 1.0      # (b) mean inlet speed
NY = 32           # cells across the channel
# pi^2 nu T / H^2 = 9.9: the slowest mode is down to exp(-9.9) = 5e-5 of its start.
END_TIME = 1.0 * H * H / NU

PROFILE_TOLERANCE = 0.005   # of U_c (a) or of the peak 1.5 U (b)
GRADIENT_TOLERANCE = 0.02   # relative, dp/dx in (b)
NORMAL_TOLERANCE_A = 1e-8   # of U_c: v is zero by symmetry in (a), up to round-off
STEADY_FRACTION = 0.1       # allowed late-time change, as a fraction of PROFILE_TOLERANCE


def common_options(viscous):
    return [("-fluid_viscous", viscous)] + [
        ("-fluid_density", 1),
        ("-fluid_viscosity", repr(NU)),
        ("-fluid_bc_ylo", "wall"), ("-fluid_bc_yhi", "wall"),
        ("-end_time", repr(END_TIME)),
        # One extra output at 0.9 T to measure how steady the final state is.
        ("-output_every", repr(0.9 * END_TIME)),
    ]


def late_change(run_dir, component=0):
    """max |u(T) - u(0.9 T)| over cells: an estimate of the transient left at T."""
    files = common.field_files(run_dir)
    if len(files) < 3:
        raise common.TsunagiFailed("%s: expected outputs at 0, 0.9 T and T" % run_dir)
    before, last = common.load_fields(files[-2]), common.load_fields(files[-1])
    return float(np.max(np.abs(last["velocity"][..., component] -
                               before["velocity"][..., component])))


def periodic_channel(args, checks):
    """Case (a): body-force-driven periodic channel."""
    nx, lx = 4, 1.0  # u does not depend on x: a few cells suffice
    force = 8.0 * NU * U_C / (H * H)
    options = [
        ("-fluid_grid", "%d,%d" % (nx, NY)),
        ("-fluid_extent", common.csv_list([lx, H])),
        ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
        ("-fluid_body_force", common.csv_list([force, 0.0])),
    ] + common_options(args.viscous)
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "periodic", options)
    fields = common.load_last_fields(run_dir, expected_time=END_TIME)
    velocity = fields["velocity"]  # [j, i, component]
    if velocity.shape != (NY, nx, 3):
        raise common.TsunagiFailed("/velocity has shape %s, expected %s"
                                   % (velocity.shape, (NY, nx, 3)))
    y = (np.arange(NY) + 0.5) * (H / NY)
    # u is uniform along x, so the mean of two x-faces is the exact value at the centre.
    u_exact = (force / (2.0 * NU) * y * (H - y))[:, np.newaxis]
    u_error = float(np.max(np.abs(velocity[..., 0] - u_exact))) / U_C
    v_max = float(np.max(np.abs(velocity[..., 1]))) / U_C
    checks.less("(a) max|u - exact| / U_c", u_error, PROFILE_TOLERANCE)
    checks.figure("periodic", "(a) periodic channel, body force: u across at steady state", "y / H", "u / U_c",
                  [("Tsunagi (cell centres)", y, velocity[:, 0, 0] / U_C, "o"),
                   ("exact", y, u_exact[:, 0] / U_C, "k--")])
    checks.less("(a) max|v| / U_c", v_max, NORMAL_TOLERANCE_A)
    checks.less("(a) steady: max|u(T)-u(0.9T)| / U_c", late_change(run_dir) / U_C,
                STEADY_FRACTION * PROFILE_TOLERANCE)


def inlet_outlet_channel(args, checks):
    """Case (b): parabolic inlet at x = 0, pressure outlet at x = 2H."""
    lx, nx = 2.0 * H, 2 * NY
    dx = lx / nx
    peak = 1.5 * U_MEAN
    mu = NU  # density 1
    probe_points = 2 * NY + 1  # walls, faces and cell centres across the channel
    x_probe = 0.5 * lx
    options = [
        ("-fluid_grid", "%d,%d" % (nx, NY)),
        ("-fluid_extent", common.csv_list([lx, H])),
        ("-fluid_bc_xlo", "inlet"),
        ("-fluid_bc_xlo_velocity", common.csv_list([U_MEAN, 0.0, 0.0])),
        ("-fluid_bc_xlo_profile", "6*y*(%r-y)/%r" % (H, H * H)),
        ("-fluid_bc_xhi", "outlet"),  # outlet pressure 0 (default)
        ("-probe_line", common.csv_list(["across", x_probe, 0.0, 0.0, x_probe, H, 0.0,
                                         probe_points])),
    ] + common_options(args.viscous)
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "inlet_outlet", options)

    probe = common.read_csv(os.path.join(run_dir, "probe_across.csv"))
    if len(probe["u"]) != probe_points:
        raise common.TsunagiFailed("probe_across.csv has %d rows, expected %d"
                                   % (len(probe["u"]), probe_points))
    y = probe["y"]
    u_exact = 6.0 * U_MEAN * y * (H - y) / (H * H)
    u_error = float(np.max(np.abs(probe["u"] - u_exact))) / peak
    v_max = float(np.max(np.abs(probe["v"]))) / peak
    checks.less("(b) probe x=%g: max|u - exact| / 1.5U" % x_probe, u_error, PROFILE_TOLERANCE)
    checks.figure("inlet_outlet", "(b) inlet/outlet channel: u across at x = %g (probe)" % x_probe, "y / H",
                  "u / U_mean", [("Tsunagi (probe)", y, probe["u"] / U_MEAN, "o"),
                                 ("exact", y, u_exact / U_MEAN, "k--")])
    checks.less("(b) probe x=%g: max|v| / 1.5U" % x_probe, v_max, PROFILE_TOLERANCE)

    # Pressure gradient from the two cell columns whose centres straddle x = L/2, row by
    # row, so that a pressure varying across the channel shows up as a bad row.
    fields = common.load_last_fields(run_dir, expected_time=END_TIME)
    pressure = fields["pressure"]  # [j, i]
    if pressure.shape != (NY, nx):
        raise common.TsunagiFailed("/pressure has shape %s, expected %s"
                                   % (pressure.shape, (NY, nx)))
    i_high = int(round(x_probe / dx))  # first cell centred beyond x = L/2
    gradient = (pressure[:, i_high] - pressure[:, i_high - 1]) / dx
    expected = -12.0 * mu * U_MEAN / (H * H)
    worst = float(np.max(np.abs(gradient - expected))) / abs(expected)
    print("  (b) dp/dx between x = %.4f and %.4f: mean %.6f, rows %.6f..%.6f, exact %.6f"
          % ((i_high - 0.5) * dx, (i_high + 0.5) * dx, gradient.mean(), gradient.min(),
             gradient.max(), expected))
    checks.less("(b) dp/dx worst row, relative error", worst, GRADIENT_TOLERANCE)
    checks.less("(b) steady: max|u(T)-u(0.9T)| / 1.5U", late_change(run_dir) / peak,
                STEADY_FRACTION * PROFILE_TOLERANCE)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0], lambda p: p.add_argument(
        "--viscous", choices=("explicit", "implicit"), default="explicit",
        help="time integration of the viscous term (the steady state must not depend on it)"))
    started = time.monotonic()
    print("Plane Poiseuille: H = %g, nu = %g, %d cells across, t_end = %g, %s viscous term"
          % (H, NU, NY, END_TIME, args.viscous))
    checks = common.Checks()
    periodic_channel(args, checks)
    inlet_outlet_channel(args, checks)
    return checks.finish("Plane Poiseuille flow", started)


if __name__ == "__main__":
    common.main_wrapper(main)
