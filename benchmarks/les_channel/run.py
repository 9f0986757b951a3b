#!/usr/bin/python3
"""Turbulent channel at Re_tau = 178 on a coarse grid: LES (Smagorinsky + van Driest) against
the same grid without a model, and both against the DNS of Moser, Kim & Mansour (1999).

  /usr/bin/python3 benchmarks/les_channel/run.py --tsunagi build/app/tsunagi --work /tmp/les_channel
      [--cells 16,32,16] [--end 60] [--average-from 30] [--cs 0.1] [--pc gamg]

Channel pi x 2 x pi/2 (x, y across, z; --lx, --lz: the DNS's box is 2 pi x 2 x pi) in units
of the half-height h, a box of 565 x 283 wall units, above the minimal flow unit of Jimenez &
Moin (1991) so that turbulence survives on few cells; periodic in x and z,
no-slip walls at y = 0, 2; driven by a body force f = u_tau^2/h = 1, rho = 1, nu = 1/178.12
(so u_tau = 1 in the statistically steady state and Re_tau = 178.12, the DNS's). Uniform
cells (the MAC grid has no stretching: the first cell centre sits at y+ = 178 h_y/2). Start:
a parabola of bulk 15.7 (the DNS's bulk velocity) with three-dimensional perturbations; the
first --average-from time units (h/u_tau) are discarded, the mean profile U(y) is averaged over
x, z, both halves and the field outputs (every time unit) after that. Reports, for each run:
the bulk velocity against the DNS's, U+ at the centreline, the RMS difference of U+(y+) from
the DNS at the cell centres, and the wall shear (should be 1: the force balance), and writes
les_channel.png (U+ against y+, log axis, both runs and the DNS) and les_channel.csv.
Both runs go in parallel, one rank each.
"""
import argparse
import glob
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402

DATA = os.path.join(plotlib.DATA, "channel_mkm1999_retau180_mean.csv")
RE_TAU = 178.12


def read_dns():
    """y / h and U+ of the DNS."""
    return plotlib.columns(plotlib.read_csv(DATA), ["y_over_delta", "U_plus"], DATA)


def command(args, name, les):
    nx, ny, nz = (int(v) for v in args.cells.split(","))
    out = os.path.join(args.work, name)
    lx, lz = args.lx * math.pi, args.lz * math.pi
    c = [args.tsunagi, "-fluid", "-fluid_grid", args.cells, "-fluid_extent", "%r,2,%r" % (lx, lz),
         "-fluid_density", "1", "-fluid_viscosity", repr(1.0 / RE_TAU), "-fluid_body_force", "1,0,0",
         "-fluid_bc_xlo", "periodic", "-fluid_bc_xhi", "periodic", "-fluid_bc_zlo", "periodic",
         "-fluid_bc_zhi", "periodic", "-fluid_bc_ylo", "wall", "-fluid_bc_yhi", "wall",
         # Perturbations of the lowest modes of the box (a fifth of the bulk velocity).
         "-fluid_initial_u", "(23.55*(1-(y-1)^2)+6*sin(%r*z)*cos(%r*x)*(1-(y-1)^2))" % (4 * math.pi / lz, 2 * math.pi / lx),
         "-fluid_initial_v", "(3*sin(%r*x)*sin(3.14159265*y/2)*cos(%r*z))" % (2 * math.pi / lx, 2 * math.pi / lz),
         "-fluid_initial_w", "(3*cos(%r*x)*sin(3.14159265*y)*sin(%r*z))" % (4 * math.pi / lx, 2 * math.pi / lz),
         "-end_time", repr(args.end), "-output_every", "1", "-monitor_every", "0.5", "-output_dir", out, "-quiet"]
    if les:
        c += ["-les", "-les_cs", repr(args.cs), "-les_wall_damping", "van_driest"]
    if args.pc:
        c += ["-fluid_pressure_pc_type", args.pc]
    return c, out


def mean_profile(out, start):
    profiles = []
    for path in glob.glob(os.path.join(out, "fields_*.h5")):
        with h5py.File(path, "r") as f:
            if float(np.ravel(f.attrs["time"])[0]) < start:
                continue
            u = np.array(f["velocity"])[..., 0]  # (z, y, x)
        profiles.append(u.mean(axis=(0, 2)))
    if not profiles:
        sys.exit("les_channel: no fields after t = %g in %s" % (start, out))
    p = np.mean(profiles, axis=0)
    return 0.5 * (p + p[::-1]), len(profiles)  # both halves


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsunagi", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--cells", default="16,32,16")
    parser.add_argument("--end", type=float, default=60.0)
    parser.add_argument("--average-from", type=float, default=30.0)
    parser.add_argument("--cs", type=float, default=0.1)
    parser.add_argument("--lx", type=float, default=1.0, help="box length / pi (2: the DNS's 2 pi)")
    parser.add_argument("--lz", type=float, default=0.5, help="box width / pi (1: the DNS's pi)")
    parser.add_argument("--pc", default=None, help="-fluid_pressure_pc_type (gamg: 1.8x faster here at 24x48x24)")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    started = time.monotonic()
    runs = {}
    for name, les in (("les", True), ("no_model", False)):
        c, out = command(args, name, les)
        log = open(os.path.join(args.work, name + ".log"), "w")
        runs[name] = (subprocess.Popen(c, stdout=log, stderr=subprocess.STDOUT), out, time.monotonic())
    for name, (proc, out, t0) in runs.items():
        if proc.wait() != 0:
            sys.exit("les_channel: the %s run failed (see %s.log)" % (name, os.path.join(args.work, name)))
        print("  %-9s finished in %.0f s" % (name, time.monotonic() - t0))
    y_dns, u_dns = read_dns()
    bulk_dns = np.trapz(u_dns, y_dns)  # over the half channel, h = 1
    ny = int(args.cells.split(",")[1])
    y = (np.arange(ny) + 0.5) * 2.0 / ny
    half = y < 1
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.semilogx(y_dns * RE_TAU, u_dns, "k-", lw=1.2, label="DNS, Moser, Kim & Mansour (1999)")
    with open(os.path.join(args.work, "les_channel.csv"), "w") as csv:
        csv.write("run,y_plus,U_plus,U_plus_dns\n")
        for name, (_, out, _) in runs.items():
            u, count = mean_profile(out, args.average_from)
            wall_shear = u[0] / (0.5 * 2.0 / ny) / RE_TAU  # nu du/dy at the wall, one-sided
            bulk = float(np.mean(u))
            u_ref = np.interp(y[half], y_dns, u_dns)
            rms = float(np.sqrt(np.mean((u[half] - u_ref) ** 2)))
            rows.append((name, bulk, bulk / bulk_dns - 1, u[ny // 2 - 1], rms, wall_shear, count))
            for yy, uu, rr in zip(y[half], u[half], u_ref):
                csv.write("%s,%r,%r,%r\n" % (name, yy * RE_TAU, uu, rr))
            ax.semilogx(y[half] * RE_TAU, u[half], "o-" if name == "les" else "s--", ms=3, lw=0.8,
                        label="Tsunagi %s, %s cells" % ("LES (C_s %.2g, van Driest)" % args.cs if name == "les"
                                                         else "no model", args.cells))
    ax.set_xlabel("y+")
    ax.set_ylabel("U+")
    ax.set_title("channel, Re_tau = 178, mean velocity (t > %g h/u_tau)" % args.average_from, fontsize=9)
    ax.legend(fontsize=7)
    plotlib.save(fig, os.path.join(args.work, "les_channel.png"))
    print("  DNS bulk U+ %.3f, centreline %.3f" % (bulk_dns, u_dns[-1]))
    print("  run       bulk U+  (vs DNS)   U+ near centre  RMS dU+ (cells)  wall shear (1)  fields")
    for r in rows:
        print("  %-9s %7.3f  (%+6.1f %%)   %7.3f         %6.3f           %6.3f          %d"
              % (r[0], r[1], 100 * r[2], r[3], r[4], r[5], r[6]))
    print("  plot: %s; wall time %.0f s" % (os.path.join(args.work, "les_channel.png"), time.monotonic() - started))


if __name__ == "__main__":
    main()
