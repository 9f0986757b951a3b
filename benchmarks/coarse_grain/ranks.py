#!/usr/bin/python3
"""Coarse-grained chaotic flows on 1 and 2 ranks (issue 9, MPI): the drum and the silo at
l = 2 agree within their statistical error.

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/coarse_grain/ranks.py --tsunagi build/app/tsunagi \\
      --work /tmp/cg_ranks [--out DIR] [--seeds 1,2] [--factor 2] [--drum-end-time 3] [--silo-end-time 1.5]

Over a few thousand steps a dense granular flow forgets its round-off: the 1- and 2-rank
runs of one scene (the same initial particles; the sums over contacts are ordered
differently) become two independent samples of the same flow, so they can only agree
statistically (tests/regression/dem_coarse_grain.py checks the short, round-off-level case).
For each seed the scene runs on 1 and on 2 ranks:
- the drum of drum.py: time means of the dynamic angle of repose and of the surface speed,
  each with the standard error of the mean from 8 batch means of its series (the outputs
  from --average-from on, every 0.05 s);
- the silo of silo.py: the discharge rate W, with the standard error from the rates of
  4 consecutive parts of its fitting window.
A measure agrees when |1 rank - 2 ranks| <= 3 sqrt(se_1^2 + se_2^2). The difference
between the seeds (same rank count) is printed beside it: the size of a difference that
has nothing to do with the ranks. Writes ranks.csv and ranks.md; exits non-zero if a
measure disagrees.
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, HERE)
import benchlib  # noqa: E402
import drum  # noqa: E402
import silo  # noqa: E402


def silo_rate_error(folder, parts=4):
    """W and its standard error from the slopes of `parts` consecutive stretches of the fit."""
    t, fraction, rate, steady, _ = silo.discharge_rate(folder)
    total = silo.discharge(folder)[2]
    index = np.flatnonzero(steady)
    pieces = np.array_split(index, parts)
    rates = [np.polyfit(t[p], fraction[p], 1)[0] * total for p in pieces if len(p) >= 2]
    if len(rates) < 2:
        return rate, float("nan")
    return rate, float(np.std(rates, ddof=1) / math.sqrt(len(rates)))


def main():
    parser = benchlib.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="1,2")
    parser.add_argument("--factor", type=float, default=2.0)
    parser.add_argument("--drum-end-time", type=float, default=3.0)
    parser.add_argument("--average-from", type=float, default=1.0, help="start of the drum's averages (s)")
    parser.add_argument("--silo-end-time", type=float, default=1.5)
    args = parser.parse_args()
    tsunagi = os.path.abspath(args.tsunagi)
    work = os.path.abspath(args.work)
    out = os.path.abspath(args.out or work)
    os.makedirs(out, exist_ok=True)
    l = args.factor
    seeds = [int(s) for s in args.seeds.split(",")]
    values = {}  # (measure, seed, ranks) -> (mean, standard error)
    for seed in seeds:
        for ranks in (1, 2):
            def launch(name, options):
                folder = os.path.join(work, "%s_l%g_seed%d_np%d" % (name, l, seed, ranks))
                cpu = benchlib.timed_run(["mpiexec", "-n", str(ranks), "--oversubscribe", tsunagi] + options, folder)
                return folder, cpu
            folder, cpu = launch("drum", drum.options(l, args.drum_end_time, seed))
            angles, speeds = drum.series(folder, args.average_from)
            values[("drum angle of repose (deg)", seed, ranks)] = (float(np.mean(angles)), benchlib.batch_error(angles))
            values[("drum surface speed (m/s)", seed, ranks)] = (float(np.mean(speeds)), benchlib.batch_error(speeds))
            print("  drum seed %d, %d rank(s): angle %.2f, speed %.4f (%.0f s CPU)" %
                  (seed, ranks, np.mean(angles), np.mean(speeds), cpu))
            folder, cpu = launch("silo", silo.options(l, args.silo_end_time, seed))
            values[("silo discharge rate (kg/s)", seed, ranks)] = silo_rate_error(folder)
            print("  silo seed %d, %d rank(s): W %.4g kg/s (%.0f s CPU)" %
                  (seed, ranks, values[("silo discharge rate (kg/s)", seed, ranks)][0], cpu))
    header = ["measure", "seed", "1 rank", "2 ranks", "difference", "3 x combined standard error", "agrees",
              "seed-to-seed difference (2 ranks)"]
    table, failures = [], []
    for measure in dict.fromkeys(m for m, _, _ in values):
        for seed in seeds:
            (a, sa), (b, sb) = values[(measure, seed, 1)], values[(measure, seed, 2)]
            bound = 3 * math.hypot(sa, sb)
            agrees = abs(a - b) <= bound
            others = [values[(measure, s, 2)][0] for s in seeds if s != seed]
            seed_difference = "%.3g" % (others[0] - b) if others else ""
            table.append([measure, "%d" % seed, "%.4g +- %.2g" % (a, sa), "%.4g +- %.2g" % (b, sb), "%.3g" % (a - b),
                          "%.3g" % bound, "yes" if agrees else "NO", seed_difference])
            if not agrees:
                failures.append("%s, seed %d" % (measure, seed))
    path = benchlib.write_tables(out, "ranks", header, table, notes=(
        "\nl = %g; drum %g s (averaged from %g s), silo %g s. +- is the standard error of the mean.\n"
        % (l, args.drum_end_time, args.average_from, args.silo_end_time)))
    print("table: %s" % path)
    if failures:
        raise SystemExit("1 and 2 ranks disagree beyond 3 standard errors: " + "; ".join(failures))


if __name__ == "__main__":
    main()
