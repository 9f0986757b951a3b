#!/usr/bin/python3
"""Regression: steady Poiseuille flow in a square duct (3D).

Periodic along x, no-slip walls on y and z, body force f along x, density 1. The steady
axial velocity solves mu (u_yy + u_zz) = -G (G = rho f) with u = 0 on the walls; for the
duct -a < y < a, -b < z < b it is the Fourier series of White, Viscous Fluid Flow,
eq. (3-48):
    u = 16 a^2 G / (mu pi^3) * sum_{i = 1, 3, 5, ...} (-1)^((i-1)/2)
          [1 - cosh(i pi z / 2a) / cosh(i pi b / 2a)] cos(i pi y / 2a) / i^3.
Before it is used as the reference, the script checks that the series satisfies the PDE
and the wall condition numerically and reproduces the known centre value
0.29468 G a^2 / mu of a square duct, so that a wrong series fails loudly instead of
passing or failing the solver for the wrong reason.

Pass: max over all cells of |u - u_exact| < 1 % of the peak analytic velocity; v and w are
zero by symmetry (to round-off); the state is steady (change over the last 10 % of the
run below a tenth of the tolerance).
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import numpy as np  # noqa: E402

SIDE = 1.0                 # square cross-section, so a = b = SIDE / 2
HALF = 0.5 * SIDE
N_ACROSS = 24              # cells along y and along z
NX, LX = 4, 1.0            # u does not depend on x: a few cells suffice
NU = 0.1                   # kinematic = dynamic viscosity (density 1)
U_PEAK = 1.0               # the body force is chosen to give this centre-line speed
# The slowest transient mode sin(pi y/L) sin(pi z/L) decays as exp(-2 pi^2 nu t / L^2):
# 2 pi^2 nu T / L^2 = 9.9, so it is down to 5e-5 of its starting amplitude.
END_TIME = 0.5 * SIDE * SIDE / NU

TERMS = 200                # odd i = 1 .. 399; the truncation error is ~1e-7 of the peak
SQUARE_CENTRE = 0.29468    # u(0, 0) / (G a^2 / mu) for a square duct (the known value)
TOLERANCE = 0.01           # of the peak analytic velocity
NORMAL_TOLERANCE = 1e-8    # of the peak: v = w = 0 by symmetry, up to round-off
STEADY_FRACTION = 0.1      # allowed late-time change, as a fraction of TOLERANCE


def duct_velocity(y, z, a, b, g_over_mu, terms=TERMS):
    """White (3-48) at points (y, z) measured from the duct axis, |y| <= a, |z| <= b."""
    y = np.asarray(y, dtype=float)[..., np.newaxis]
    z = np.abs(np.asarray(z, dtype=float))[..., np.newaxis]
    i = np.arange(1, 2 * terms, 2, dtype=float)
    alpha = i * math.pi / (2.0 * a)
    # cosh(alpha z)/cosh(alpha b) written with decaying exponentials: cosh overflows for
    # the high terms long before the ratio stops being well defined.
    cosh_ratio = (np.exp(alpha * (z - b)) * (1.0 + np.exp(-2.0 * alpha * z)) /
                  (1.0 + np.exp(-2.0 * alpha * b)))
    sign = np.where(((i - 1) / 2) % 2 == 0, 1.0, -1.0)
    series = np.sum(sign * (1.0 - cosh_ratio) * np.cos(alpha * y) / i ** 3, axis=-1)
    return 16.0 * a * a * g_over_mu / math.pi ** 3 * series


def verify_series():
    """Raises AssertionError unless duct_velocity solves the duct problem it claims to."""
    a = b = HALF
    g_over_mu = 1.0
    scale = g_over_mu * a * a
    centre = float(duct_velocity(0.0, 0.0, a, b, g_over_mu)) / scale
    assert abs(centre - SQUARE_CENTRE) < 5e-5, \
        "series centre value %.6f G a^2/mu, expected %.5f" % (centre, SQUARE_CENTRE)
    # Wall condition on all four walls.
    s = np.linspace(-1.0, 1.0, 41)
    walls = np.concatenate([duct_velocity(s * a, np.full_like(s, b), a, b, g_over_mu),
                            duct_velocity(s * a, np.full_like(s, -b), a, b, g_over_mu),
                            duct_velocity(np.full_like(s, a), s * b, a, b, g_over_mu),
                            duct_velocity(np.full_like(s, -a), s * b, a, b, g_over_mu)])
    assert np.max(np.abs(walls)) < 1e-10 * scale, \
        "series is %.3g on a wall, not 0" % np.max(np.abs(walls))
    # PDE and walls together: an independent second-order finite-difference solution of
    # u_yy + u_zz = -G/mu with u = 0 on the walls, by diagonalising the 1D Dirichlet
    # second difference (its eigenvectors are discrete sines). Differentiating the series
    # term by term instead would converge only like 1/terms (the series of u_yy is that of
    # a constant), so it could not check the series to a useful precision.
    n = 127
    h = 2.0 * a / (n + 1)
    k = np.arange(1, n + 1)
    sines = np.sqrt(2.0 / (n + 1)) * np.sin(np.outer(k, k) * math.pi / (n + 1))
    eigenvalues = -4.0 / (h * h) * np.sin(k * math.pi / (2.0 * (n + 1))) ** 2
    rhs = np.full((n, n), -g_over_mu)
    discrete = sines @ ((sines @ rhs @ sines) /
                        (eigenvalues[:, np.newaxis] + eigenvalues[np.newaxis, :])) @ sines
    nodes = -a + k * h
    y, z = np.meshgrid(nodes, nodes, indexing="ij")
    residual = float(np.max(np.abs(duct_velocity(y, z, a, b, g_over_mu) - discrete))) / scale
    # The O(h^2) difference of the discrete solution is ~1e-5 here.
    assert residual < 1e-4, \
        "series differs from a finite-difference solution of the duct problem by %.3g G a^2/mu" \
        % residual
    return centre, residual


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    centre, residual = verify_series()
    print("Series check: centre %.7f G a^2/mu (known %.5f), max|series - FD Poisson| %.1e G a^2/mu, walls 0"
          % (centre, SQUARE_CENTRE, residual))

    mu = NU  # density 1
    # G = rho f; choose f so that the analytic centre-line speed is U_PEAK.
    force = U_PEAK * mu / (centre * HALF * HALF)
    print("Square duct: side %g, %dx%d cells across, nu = %g, f = %.6g, t_end = %g"
          % (SIDE, N_ACROSS, N_ACROSS, NU, force, END_TIME))
    options = [
        ("-fluid_grid", "%d,%d,%d" % (NX, N_ACROSS, N_ACROSS)),
        ("-fluid_extent", common.csv_list([LX, SIDE, SIDE])),
        ("-fluid_density", 1),
        ("-fluid_viscosity", repr(NU)),
        ("-fluid_bc_xlo", "periodic"), ("-fluid_bc_xhi", "periodic"),
        ("-fluid_bc_ylo", "wall"), ("-fluid_bc_yhi", "wall"),
        ("-fluid_bc_zlo", "wall"), ("-fluid_bc_zhi", "wall"),
        ("-fluid_body_force", common.csv_list([force, 0.0, 0.0])),
        ("-end_time", repr(END_TIME)),
        # One extra output at 0.9 T to measure how steady the final state is.
        ("-output_every", repr(0.9 * END_TIME)),
    ]
    run_dir = common.run_tsunagi(args.tsunagi, args.work, "duct", options)
    files = common.field_files(run_dir)
    fields = common.load_last_fields(run_dir, expected_time=END_TIME)
    velocity = fields["velocity"]  # [k, j, i, component]
    expected_shape = (N_ACROSS, N_ACROSS, NX, 3)
    if velocity.shape != expected_shape:
        raise common.TsunagiFailed("/velocity has shape %s, expected %s"
                                   % (velocity.shape, expected_shape))

    h = SIDE / N_ACROSS
    centres = (np.arange(N_ACROSS) + 0.5) * h - HALF  # from the duct axis
    z, y = np.meshgrid(centres, centres, indexing="ij")  # [k, j] like the output
    # u is uniform along x, so the mean of two x-faces is the exact value at the centre.
    u_exact = duct_velocity(y, z, HALF, HALF, force / mu)[:, :, np.newaxis]
    peak = float(duct_velocity(0.0, 0.0, HALF, HALF, force / mu))
    error = np.abs(velocity[..., 0] - u_exact)
    worst = np.unravel_index(int(np.argmax(error)), error.shape)
    print("  largest error at cell (k, j, i) = %s: u = %.6f, exact %.6f"
          % (tuple(int(c) for c in worst), velocity[..., 0][worst], u_exact[worst[0], worst[1], 0]))
    print("  centre-line: computed max u = %.6f, analytic peak %.6f"
          % (float(np.max(velocity[..., 0])), peak))

    before = common.load_fields(files[-2])
    late_change = float(np.max(np.abs(velocity[..., 0] - before["velocity"][..., 0])))

    checks = common.Checks()
    checks.less("max|u - exact| / u_peak", float(np.max(error)) / peak, TOLERANCE)
    middle = N_ACROSS // 2  # the row of cells next to the mid-plane z = 0
    checks.figure("profile", "u across the duct (y) in the cells next to z = 0", "y from the axis", "u / u_peak",
                  [("Tsunagi (cell centres)", centres, velocity[middle, :, 0, 0] / peak, "o"),
                   ("series solution", centres, u_exact[middle, :, 0] / peak, "k--")])
    checks.less("max|v|, |w| / u_peak", float(np.max(np.abs(velocity[..., 1:]))) / peak,
                NORMAL_TOLERANCE)
    checks.less("steady: max|u(T)-u(0.9T)| / u_peak", late_change / peak,
                STEADY_FRACTION * TOLERANCE)
    return checks.finish("Square-duct Poiseuille flow", started)


if __name__ == "__main__":
    common.main_wrapper(main)
