#!/usr/bin/python3
"""Coarse graining in a discharging silo (issue 9): the discharge rate against l and against
Beverloo's correlation.

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/coarse_grain/silo.py --tsunagi build/app/tsunagi \\
      --work /tmp/cg_silo [--out DIR] [--factors 1,2,3,4] [--end-time 1.0] [--ranks 2] \\
      [--slot 0.024 --width 0.1]

A flat-bottomed slot silo, 100 mm wide (--width), periodic over a depth of 20 mm: the floor at
y = 150-155 mm is two solid boxes (-dem_wall_boxes) with a slot of D = 24 mm (--slot) between them, the
full depth long; below it the particles fall 150 mm into the bottom of the box (room for
all of them). Beads of 1.8-2.2 mm
(uniform; rho 2500 kg/m3, E 5 MPa, nu 0.45, e 0.5, mu 0.5, rolling resistance 0.05) poured
at random (solid fraction 0.3) into y = 160-310 mm, about 21,000 of them at l = 1; they settle
while the silo empties from the start. For each l the beads are l times larger
(-dem_coarse_grain l, the same solid mass).

Measured from an output every 0.02 s: the mass below the floor against time; the discharge
rate W is the slope of a straight line through it between 25 % and 60 % of the solid
discharged (the steady part: the head is still several D). A run that clogs (an arch forms
over the slot and the flow stops short of 60 %) is measured while it flowed, and marked. Against Beverloo et al. (1961)
for a slot (the 2D form; Nedderman 1992, ch. 10):
    W = C rho_b L sqrt(g) (D - k d)^(3/2),
with rho_b = 0.6 rho the bulk density, L the slot's length (the depth), d the mean
diameter of the simulated beads and k = 1.5; C is fitted to the l = 1 run and reported (the
literature's slot values lie near 1-1.2). The table gives each run's W, its error against
l = 1, the Beverloo prediction for l d at the l = 1 run's C (what the coarse beads' larger
size should cost, if Beverloo's k d term holds for them), and the CPU speed-up.
Writes silo.csv, silo.md and silo.png.
"""
import json
import math
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import benchlib  # noqa: E402
import plotlib  # noqa: E402

WIDTH, DEPTH, FLOOR, SLOT, RHO, D_MEAN = 0.1, 0.02, 0.15, 0.024, 2500.0, 0.002


def discharge(folder):
    """(times, mass fraction below the floor, total mass in kg) from the particle outputs."""
    times, fractions, total = [], [], 0.0
    for path in sorted(f for f in os.listdir(folder) if f.startswith("particles_") and f.endswith(".h5")):
        with h5py.File(os.path.join(folder, path), "r") as h:
            y = np.array(h["position"])[:, 1]
            m = np.array(h["mass"]).ravel()
            times.append(float(np.ravel(h.attrs["time"])[0]))
        fractions.append(float(m[y < FLOOR].sum() / m.sum()))
        total = float(m.sum())
    return np.array(times), np.array(fractions), total


def options(l, end_time, seed=1, slot=SLOT, width=WIDTH):
    """The silo scene at coarse-graining factor l (the same solid mass for every l), with a
    slot `slot` wide in the middle of a floor `width` wide (m)."""
    half = 0.5 * (width - slot)
    floors = "0,%r,-1,%r,%r,1,%r,%r,-1,%r,%r,1" % (FLOOR, half, FLOOR + 0.005, half + slot, FLOOR, width,
                                                    FLOOR + 0.005)
    return ["-particles", "-dem_domain", "0,0,0,%r,0.32,%r" % (width, DEPTH), "-dem_periodic", "z",
            "-dem_wall_boxes", floors, "-dem_source", "random", "-dem_solid_fraction", "0.3", "-dem_seed", str(seed),
            "-dem_source_region", "0,0.16,0,%r,0.31,%r" % (width, DEPTH), "-dem_size_distribution", "uniform",
            "-dem_size_parameters", "%r,%r" % (0.0018 * l, 0.0022 * l), "-dem_coarse_grain", repr(l),
            "-dem_density", repr(RHO), "-dem_young", "5e6", "-dem_poisson", "0.45", "-dem_restitution", "0.5",
            "-dem_friction", "0.5", "-dem_contact_rolling", "constant", "-dem_rolling_friction", "0.05",
            "-gravity", "0,-9.81,0", "-end_time", repr(end_time), "-output_every", "0.02"]


def discharge_rate(folder):
    """(times, fraction discharged, W in kg/s, the outputs W is fitted to, clogged) of a run.
    A run that clogs (an arch over the slot: the flow stops before 60 % is out) is measured
    while it still flowed, up to 5 % below where it stopped."""
    t, fraction, total_mass = discharge(folder)
    clogged = bool(fraction[-1] < 0.60)
    upper = min(0.60, fraction[-1] - 0.05)
    steady = (fraction >= 0.25) & (fraction <= upper)
    if clogged and steady.sum() < 3:  # it stopped early: from 10 %
        steady = (fraction >= 0.10) & (fraction <= upper)
    rate = float(np.polyfit(t[steady], fraction[steady], 1)[0]) * total_mass if steady.sum() >= 3 else float("nan")
    return t, fraction, rate, steady, clogged


def main():
    parser = benchlib.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("--factors", default="1,2,3,4")
    parser.add_argument("--end-time", type=float, default=1.0)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--slot", type=float, default=SLOT, help="slot width D (m); not the default: tables silo_slotNmm")
    parser.add_argument("--width", type=float, default=WIDTH, help="silo width (m)")
    parser.add_argument("--reuse", action="store_true",
                        help="keep the runs already complete in --work (their CPU time from cpu_s.txt)")
    args = parser.parse_args()
    args.tsunagi = os.path.abspath(args.tsunagi)
    work = os.path.abspath(args.work)
    out = os.path.abspath(args.out or work)
    os.makedirs(out, exist_ok=True)
    stem = "silo" if args.slot == SLOT else "silo_slot%gmm" % (1e3 * args.slot)
    rows, curves = [], []
    for l in (float(f) for f in args.factors.split(",")):
        folder = os.path.join(work, "l_%g" % l)
        scene = options(l, args.end_time, slot=args.slot, width=args.width)
        command = ["mpiexec", "-n", str(args.ranks), "--oversubscribe", args.tsunagi] + scene
        cpu_path = os.path.join(folder, "cpu_s.txt")
        if args.reuse and os.path.isfile(cpu_path) and os.path.isfile(os.path.join(folder, "summary.json")):
            with open(cpu_path) as f:
                cpu = float(f.read())
        else:
            cpu = benchlib.timed_run(command, folder)
            with open(cpu_path, "w") as f:
                f.write("%r\n" % cpu)
        t, fraction, rate, steady, clogged = discharge_rate(folder)
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)["particles"]
        rows.append(dict(l=l, particles=summary["count"], rate=rate, cpu=cpu, points=int(steady.sum()),
                         clogged=clogged, final=float(fraction[-1]), slot_diameters=args.slot / (l * D_MEAN)))
        curves.append((l, t, fraction))
        print("  l = %g: %d particles, discharge %.4g kg/s from %d outputs, %.1f s CPU%s" %
              (l, summary["count"], rate, steady.sum(), cpu,
               ", clogged at %.0f %% discharged" % (100 * fraction[-1]) if clogged else ""))
    reference = rows[0]
    bulk = 0.6 * RHO

    def beverloo(d):
        return bulk * DEPTH * math.sqrt(9.81) * (args.slot - 1.5 * d) ** 1.5
    c_fit = reference["rate"] / beverloo(D_MEAN)
    header = ["l", "particles", "slot_in_diameters", "W_kg_per_s", "W_error_pct", "beverloo_at_l_d_kg_per_s",
              "beverloo_error_pct", "clogged_at", "cpu_s", "speedup"]
    table = []
    for r in rows:
        predicted = c_fit * beverloo(r["l"] * D_MEAN)
        table.append(["%g" % r["l"], "%d" % r["particles"], "%.1f" % r["slot_diameters"], "%.4g" % r["rate"],
                      "%+.1f" % (100 * (r["rate"] / reference["rate"] - 1)), "%.4g" % predicted,
                      "%+.1f" % (100 * (r["rate"] / predicted - 1)),
                      "%.0f %%" % (100 * r["final"]) if r["clogged"] else "no", "%.1f" % r["cpu"],
                      "%.1f" % (reference["cpu"] / r["cpu"])])
    path = benchlib.write_tables(out, stem, header, table, notes=(
        "\nBeverloo's constant fitted to l = 1: C = %.3f (k = 1.5, rho_b = 0.6 rho, slot %g mm, length %g mm).\n"
        % (c_fit, args.slot * 1e3, DEPTH * 1e3)))
    spec = {"title": "Slot silo (D = %g mm), coarse-grained: solid discharged" % (1e3 * args.slot), "xlabel": "t (s)",
            "ylabel": "mass fraction below the floor", "xscale": "linear", "yscale": "linear",
            "series": [{"label": "l = %g" % l, "x": list(t), "y": list(f), "style": "-"} for l, t, f in curves]}
    print("plot: %s" % plotlib.draw_figure(spec, os.path.join(out, stem + ".png")))
    print("Beverloo C fitted to l = 1: %.3f; table: %s" % (c_fit, path))


if __name__ == "__main__":
    main()
