#!/usr/bin/python3
"""Regression: convergence order of the 2D Taylor-Green vortex.

Periodic box [0, 2 pi]^2, density 1, kinematic viscosity nu:
    u =  sin x cos y exp(-2 nu t),   v = -cos x sin y exp(-2 nu t)
is an exact solution of the incompressible Navier-Stokes equations (the advection term is
balanced by the pressure gradient), so the run exercises advection, diffusion and the
projection together. The error at t_end is the RMS over cells of the cell-centre velocity
error vector, divided by the peak exact speed exp(-2 nu t_end). The exact reference is
averaged the way tsunagi builds its cell-centre output (mean of the two staggered face
values of each component), so the O(h^2) averaging itself is not counted as solver error.

Pass: the error falls by at least 3.5 per grid halving (second order is 4) on every
successive pair of grids.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import numpy as np  # noqa: E402

RATIO_THRESHOLD = 3.5


def add_arguments(parser):
    parser.add_argument("--limiter", default=None,
                        help="-fluid_advection_limiter NAME (default: not given, i.e. the "
                             "code's default)")
    parser.add_argument("--viscosity", type=float, default=0.01,
                        help="kinematic viscosity nu (density is 1); default 0.01")
    parser.add_argument("--end-time", type=float, default=1.0,
                        help="end time; default 1 (a vortex turnover is ~2 pi)")
    parser.add_argument("--grids", default="16,32,64,128",
                        help="comma-separated cells per side, each twice the previous")


def exact_cell_velocity(n, nu, t):
    """Exact (u, v) at cell centres as the mean of the exact values on the two faces of
    each component, arrays indexed [j, i] like tsunagi's output."""
    length = 2.0 * math.pi
    h = length / n
    centres = (np.arange(n) + 0.5) * h
    # Broadcast as [j, i]: y varies along axis 0, x along axis 1.
    x, y = centres[np.newaxis, :], centres[:, np.newaxis]
    decay = math.exp(-2.0 * nu * t)
    # u sits on x-faces at x -/+ h/2 of the centre, v on y-faces at y -/+ h/2.
    u = 0.5 * (np.sin(x - 0.5 * h) + np.sin(x + 0.5 * h)) * np.cos(y) * decay
    v = -0.5 * (np.sin(y - 0.5 * h) + np.sin(y + 0.5 * h)) * np.cos(x) * decay
    return u, v


def main():
    args = common.parse_arguments(__doc__.splitlines()[0], add_arguments)
    started = time.monotonic()
    grids = [int(g) for g in args.grids.split(",")]
    if len(grids) < 3 or any(b != 2 * a for a, b in zip(grids, grids[1:])):
        print("FAILED: --grids needs at least three sizes, each twice the previous")
        return 1
    nu, t_end = args.viscosity, args.end_time
    length = 2.0 * math.pi
    print("Taylor-Green vortex: nu = %g, t_end = %g, limiter = %s"
          % (nu, t_end, args.limiter or "(code default)"))

    errors = []
    for n in grids:
        options = [
            ("-fluid_grid", "%d,%d" % (n, n)),
            ("-fluid_extent", common.csv_list([length, length])),
            ("-fluid_density", 1),
            ("-fluid_viscosity", repr(nu)),  # dynamic = kinematic at density 1
            ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
            ("-fluid_bc_ylo", "periodic"), ("-fluid_bc_yhi", "periodic"),
            ("-fluid_initial_u", "sin(x)*cos(y)"),
            ("-fluid_initial_v", "0-cos(x)*sin(y)"),  # a leading '-' would be a PETSc option
            ("-end_time", repr(t_end)),
        ]
        if args.limiter:
            options.append(("-fluid_advection_limiter", args.limiter))
        run_dir = common.run_tsunagi(args.tsunagi, args.work, "n%d" % n, options)
        fields = common.load_last_fields(run_dir, expected_time=t_end)
        velocity = fields["velocity"]
        if velocity.shape != (n, n, 3):
            raise common.TsunagiFailed("/velocity has shape %s, expected %s"
                                       % (velocity.shape, (n, n, 3)))
        u_exact, v_exact = exact_cell_velocity(n, nu, fields["time"])
        squared = (velocity[..., 0] - u_exact) ** 2 + (velocity[..., 1] - v_exact) ** 2
        peak_speed = math.exp(-2.0 * nu * fields["time"])  # max of |(u, v)| at (pi/2, 0)
        errors.append(math.sqrt(float(np.mean(squared))) / peak_speed)

    print()
    rows, checks = [], common.Checks()
    for c, n in enumerate(grids):
        if c == 0:
            rows.append(("%d^2" % n, "%.4e" % errors[c], "", ""))
            continue
        ratio = errors[c - 1] / errors[c]
        rows.append(("%d^2" % n, "%.4e" % errors[c], "%.3f" % ratio, "%.2f" % math.log2(ratio)))
        checks.at_least("error ratio %d->%d" % (grids[c - 1], n), ratio, RATIO_THRESHOLD)
    common.print_table(("grid", "relative RMS error", "ratio", "observed order"), rows)
    checks.figure("convergence", "Taylor-Green vortex, nu = %g, t = %g: error against the grid" % (nu, t_end),
                  "cells per side", "relative RMS velocity error",
                  [("Tsunagi", grids, errors, "o-"),
                   ("second order", grids, [errors[0] * (grids[0] / n) ** 2 for n in grids], "k--")],
                  xscale="log", yscale="log")
    return checks.finish("Taylor-Green convergence (threshold: ratio >= %g per halving)"
                         % RATIO_THRESHOLD, started)


if __name__ == "__main__":
    common.main_wrapper(main)
