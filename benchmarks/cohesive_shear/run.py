#!/usr/bin/python3
"""Cohesive shear (issue 8): does a softer contact keep the stress of a cohesive flow, with
and without the dynamic adhesion force model (DAFM)?

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/cohesive_shear/run.py --tsunagi build/app/tsunagi \\
      --work /tmp/cohesive_shear [--out DIR] [--rates 10,30,100,300] [--strains 20] [--scales 0.1,0.01] [--jobs 2]

The scene: a 2D monolayer of 896 discs at area fraction 0.70 (radii 0.9 and 1.15 mm, half
each, placed at random on a hexagonal lattice of 2.351 mm; rho 2500 kg/m3), periodic in x
and y and sheared through Lees-Edwards boundaries at rate gamma' for --strains strains from
the linear profile. Contacts: linear spring k = 1e5 N/m (the original stiffness), linear
dashpot e = 0.5, frictionless (the code has no tangential law for linear springs yet), and a
constant adhesion F_ad (--adhesion, default 0.01 N) while the discs touch (the DAFM setting).
What decides whether two discs stick is their critical sticking velocity v_c, of order
F_ad / sqrt(m* k) (dem_cohesion.py has its closed form): about 0.016 m/s here, against the
collision speeds gamma' d of 0.02 m/s at 10 1/s (the discs stick and clump) to 0.6 m/s at
300 1/s (they bounce: nearly dry, Bagnold). With 2e-4 N (v_c 3e-4 m/s) nothing sticks at
these rates and the flow is dry. A softer spring raises v_c as s^(-1/2) unless DAFM rescales
F_ad.

Variants: the original stiffness; then each --scales s = k_R/k_O without a rescaling of the
adhesion (F_R = F_O) and with DAFM (F_R = F_O sqrt(s), which keeps the critical sticking
velocity; -dem_cohesion_scaling dafm). The time step follows the contact time, so a run at
s takes about s^(1/2) of the original's steps.

Per run, over strains 5 to the end: the mean shear stress tau = -P_xy (N/m) with its
standard error from 5 block means, the pressure P = (P_xx + P_yy)/2, the largest
agglomerate's share of the solid area and the number of agglomerates (of >= 2 discs), the
coordination number 2 x contacts / N; the CPU time (user + system of the run, os.wait4),
and for the reduced variants their error in tau against the original at the same rate and
their speed-up. Writes cohesive_shear.csv, cohesive_shear.md, cohesive_shear_stress.png
(tau against gamma') and cohesive_shear_agglomerates.png (largest agglomerate against strain
at the lowest rate), and states which variants keep tau within 10 % of the original at every
rate.
"""
import csv
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import benchlib  # noqa: E402
import plotlib  # noqa: E402

RADII = (0.9e-3, 1.15e-3)
SPACING = 2.351e-3
COLUMNS, ROWS = 28, 32
RHO, K, E = 2500.0, 1e5, 0.5


def write_discs(path, seed=11):
    rng = np.random.default_rng(seed)
    row_height = SPACING * math.sqrt(3) / 2
    length_x, length_y = COLUMNS * SPACING, ROWS * row_height
    area = 0.0
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz\n")
        for j in range(ROWS):
            for i in range(COLUMNS):
                r = RADII[rng.integers(2)]
                area += math.pi * r * r
                x = (i + 0.5 * (j % 2) + 0.25) * SPACING
                y = (j + 0.5) * row_height
                v = rng.normal(0, 0.01, 2)
                f.write("%r,%r,%r,%r,%r,%r,0\n" % (x, y, 0.5 * 2.3e-3, r, v[0], v[1]))
    return length_x, length_y, area / (length_x * length_y)


def run_case(tsunagi, work, name, options):
    """Runs tsunagi in work/name; returns (folder, CPU seconds)."""
    folder = os.path.join(work, name)
    return folder, benchlib.timed_run([tsunagi] + options, folder)


def read_monitor(folder):
    with open(os.path.join(folder, "monitor.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def block_mean(values, blocks=5):
    parts = np.array_split(values, blocks)
    means = np.array([p.mean() for p in parts])
    return float(values.mean()), float(means.std(ddof=1) / math.sqrt(blocks))


def main():
    parser = benchlib.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("--rates", default="10,30,100,300")
    parser.add_argument("--strains", type=float, default=20.0)
    parser.add_argument("--scales", default="0.1,0.01")
    parser.add_argument("--adhesion", type=float, default=0.01, help="F_ad (N) at the original stiffness")
    parser.add_argument("--jobs", type=int, default=1, help="runs side by side (each timed by its own CPU time)")
    args = parser.parse_args()
    tsunagi = os.path.abspath(args.tsunagi)
    work = os.path.abspath(args.work)
    out = os.path.abspath(args.out or work)
    os.makedirs(work, exist_ok=True)
    os.makedirs(out, exist_ok=True)
    rates = [float(r) for r in args.rates.split(",")]
    scales = [float(s) for s in args.scales.split(",")]
    discs = os.path.join(work, "discs.csv")
    length_x, length_y, fraction = write_discs(discs)
    print("scene: %d discs, box %.4g x %.4g m, area fraction %.4f" % (COLUMNS * ROWS, length_x, length_y, fraction))

    variants = [("original", 1.0, "none")]
    for s in scales:
        variants += [("k x %g" % s, s, "none"), ("k x %g + DAFM" % s, s, "dafm")]
    jobs = []
    for label, scale, scaling in variants:
        for rate in rates:
            name = "%s_%g" % (label.replace(" ", "").replace("+", "_"), rate)
            options = ["-particles", "-dem_dim", "2", "-dem_source", "file", "-dem_source_file", discs,
                       "-dem_domain", "0,0,0,%r,%r,0.0023" % (length_x, length_y), "-dem_periodic", "x,y",
                       "-dem_density", repr(RHO), "-dem_contact_normal", "linear", "-dem_stiffness", repr(K),
                       "-dem_restitution", repr(E), "-dem_contact_tangential", "none", "-gravity", "0,0,0",
                       "-dem_cohesion", "constant", "-dem_adhesion_force", repr(args.adhesion),
                       "-dem_shear_rate", repr(rate), "-end_time", repr(args.strains / rate),
                       "-monitor_every", repr(0.05 / rate), "-output_every", repr(args.strains / rate)]
            if scale != 1.0:
                options += ["-dem_stiffness_scale", repr(scale), "-dem_cohesion_scaling", scaling]
            jobs.append((label, scale, scaling, rate, name, options))

    results = {}
    if args.jobs > 1:
        from concurrent.futures import ThreadPoolExecutor
        with ThreadPoolExecutor(args.jobs) as pool:
            done = list(pool.map(lambda j: run_case(tsunagi, work, j[4], j[5]), jobs))
    else:
        done = [run_case(tsunagi, work, j[4], j[5]) for j in jobs]
    for (label, scale, scaling, rate, name, _), (folder, cpu) in zip(jobs, done):
        m = read_monitor(folder)
        steady = m["time"] * rate >= 5
        tau, tau_error = block_mean(m["shear_stress"][steady])
        pressure, _ = block_mean(0.5 * (m["stress_xx"] + m["stress_yy"])[steady])
        largest, _ = block_mean(m["largest_agglomerate_share"][steady])
        count, _ = block_mean(m["agglomerates"][steady])
        coordination = float((2 * m["contacts"][steady] / m["particles"][steady]).mean())
        results[(label, rate)] = dict(label=label, scale=scale, scaling=scaling, rate=rate, tau=tau,
                                      tau_error=tau_error, pressure=pressure, largest=largest, count=count,
                                      coordination=coordination, cpu=cpu, steps=int(m["step"][-1]),
                                      strain=m["time"] * rate, largest_series=m["largest_agglomerate_share"])
        print("  %-16s rate %5g: tau %.4g +- %.2g N/m, P %.4g, largest agglomerate %.3f, %5.1f agglomerates, "
              "Z %.2f, %d steps, %.1f s CPU" % (label, rate, tau, tau_error, pressure, largest, count, coordination,
                                                 results[(label, rate)]["steps"], cpu))

    rows, keeps = [], {}
    for label, scale, scaling in variants:
        keeps[label] = True
        for rate in rates:
            r = results[(label, rate)]
            o = results[("original", rate)]
            error = r["tau"] / o["tau"] - 1
            speedup = o["cpu"] / r["cpu"]
            if label != "original" and abs(error) > 0.10:
                keeps[label] = False
            rows.append([label, "%g" % scale, scaling, "%g" % rate, "%.4g" % r["tau"], "%.2g" % r["tau_error"],
                         "%+.1f" % (100 * error), "%.4g" % r["pressure"], "%.3f" % r["largest"], "%.1f" % r["count"],
                         "%.2f" % r["coordination"], "%d" % r["steps"], "%.1f" % r["cpu"], "%.2f" % speedup])
    header = ["variant", "k_R/k_O", "scaling", "rate_1_per_s", "tau_N_per_m", "tau_std_error", "tau_error_pct",
              "P_N_per_m", "largest_agglomerate", "agglomerates", "coordination", "steps", "cpu_s", "speedup"]
    benchlib.write_tables(out, "cohesive_shear", header, rows, notes=(
        "\nWithin 10 %% of the original's shear stress at every rate: %s.\n" %
        (", ".join(k for k, v in keeps.items() if v and k != "original") or "none") +
        "Not within 10 %% at some rate: %s.\n" % (", ".join(k for k, v in keeps.items() if not v) or "none")))
    styles = ["k-o", "r--s", "r-s", "b--^", "b-^", "g--v", "g-v"]
    series = []
    for (label, _, _), style in zip(variants, styles):
        series.append((label, rates, [results[(label, r)]["tau"] for r in rates], style))
    print("plot: %s" % plotlib.draw_figure({
        "title": "Cohesive 2D shear (F_ad = %g N): shear stress against rate" % args.adhesion,
        "xlabel": "shear rate (1/s)",
        "ylabel": "shear stress tau (N/m)", "xscale": "log", "yscale": "log",
        "series": [{"label": l, "x": x, "y": y, "style": s} for l, x, y, s in series]},
        os.path.join(out, "cohesive_shear_stress.png")))
    low = rates[0]
    series = [{"label": label, "x": list(results[(label, low)]["strain"]),
               "y": list(results[(label, low)]["largest_series"]), "style": style.replace("o", "").replace("s", "")
               .replace("^", "").replace("v", "")}
              for (label, _, _), style in zip(variants, styles)]
    print("plot: %s" % plotlib.draw_figure({
        "title": "Largest agglomerate at %g 1/s" % low, "xlabel": "strain", "ylabel": "share of the solid area",
        "xscale": "linear", "yscale": "linear", "series": series},
        os.path.join(out, "cohesive_shear_agglomerates.png")))
    print("within 10 %% of the original at every rate: %s" % [k for k, v in keeps.items() if v and k != "original"])
    print("table: %s" % os.path.join(out, "cohesive_shear.md"))


if __name__ == "__main__":
    main()
