#!/usr/bin/python3
"""The pressure solver's options in a coupled bed: what each costs and what it changes.

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/solver_tuning/run.py --tsunagi build/app/tsunagi \\
      --work /tmp/solver_tuning [--case examples/tsuji1993_jet.opts --end-time 0.1 --repeats 5 --ranks 1]

Each choice (CHOICES below: preconditioners, BoomerAMG's main knobs, the Krylov method, the
tolerance, the preconditioner's rebuild interval) runs the case alternated with the default
(CG + PETSc's sparse Cholesky on one rank for this small grid, BoomerAMG on more ranks:
docs/solver-tuning.md), `--repeats` pairs, so that a machine whose speed drifts shares the drift
between the two. Per run: the "Fluid pressure" stage of -log_view (the pressure assembly,
set-up and solves), the process's CPU time (all ranks), the mean iterations of a pressure
solve (monitor.csv pressure_iterations: the last solve before each row) and the mean pressure drop over the run (monitor.csv
pressure_drop). The table gives the medians of the pair ratios with their range, and the
pressure drop's difference from the default's; solver_tuning.md, .csv and .png are written to
--out (default: this folder).
"""
import argparse
import csv
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))

CHOICES = [
    ("BoomerAMG", "-fluid_pressure_pc_type hypre"),
    ("gamg", "-fluid_pressure_pc_type gamg"),
    ("geometric mg", "-fluid_pressure_pc_type mg"),
    ("block Jacobi ICC(0)", "-fluid_pressure_pc_type bjacobi -fluid_pressure_sub_pc_type icc"),
    ("MUMPS Cholesky", "-fluid_pressure_pc_type cholesky -fluid_pressure_pc_factor_mat_solver_type mumps"),
    ("BoomerAMG HMIS and threshold 0.5", "-fluid_pressure_pc_hypre_boomeramg_coarsen_type HMIS "
                                      "-fluid_pressure_pc_hypre_boomeramg_strong_threshold 0.5"),
    ("BoomerAMG SOR/Jacobi relaxation", "-fluid_pressure_pc_hypre_boomeramg_relax_type_all SOR/Jacobi"),
    # One forward sweep down and one backward sweep up: a symmetric cycle (as CG wants) at the
    # cost of one sweep per level and direction, where the default symmetric-SOR/Jacobi does two.
    ("BoomerAMG forward down and backward up", "-fluid_pressure_pc_hypre_boomeramg_relax_type_down SOR/Jacobi "
                                            "-fluid_pressure_pc_hypre_boomeramg_relax_type_up backward-SOR/Jacobi"),
    ("GMRES", "-fluid_pressure_ksp_type gmres"),
    ("rtol 1e-6", "-fluid_pressure_ksp_rtol 1e-6"),
    ("rebuild every assembly", "-fluid_pressure_pc_rebuild_every 1"),
]


def run(args, name, options, index):
    out = os.path.join(args.work, "%s_%d" % (re.sub(r"[^A-Za-z0-9]+", "_", name), index))
    log = out + ".log_view"
    command = ([] if args.ranks == 1 else ["mpiexec", "--oversubscribe", "-n", str(args.ranks)]) + [
        args.tsunagi, "-options_file", args.case, "-end_time", str(args.end_time), "-output_every", "1",
        "-output_dir", out, "-quiet", "-log_view", "ascii:" + log] + options.split()
    before = os.times()
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    after = os.times()
    if result.returncode != 0:
        raise SystemExit("%s failed:\n%s" % (" ".join(command), result.stdout[-2000:]))
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    stages = {}
    for line in open(log):
        m = re.match(r"\s*\d+:\s+([A-Za-z ]+): (\S+)", line)
        if m:
            stages.setdefault(m.group(1).strip(), float(m.group(2)))
    with open(os.path.join(out, "monitor.csv"), newline="") as f:
        rows = list(csv.DictReader(f))[1:]
    iterations = statistics.mean(float(r["pressure_iterations"]) for r in rows)
    drop = statistics.mean(float(r["pressure_drop"]) for r in rows) if "pressure_drop" in rows[0] else float("nan")
    return dict(pressure_s=stages.get("Fluid pressure", float("nan")), cpu_s=cpu, iterations=iterations, drop=drop)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tsunagi", default=os.path.join(ROOT, "build", "app", "tsunagi"))
    parser.add_argument("--work", required=True)
    parser.add_argument("--case", default=os.path.join(ROOT, "examples", "tsuji1993_jet.opts"))
    parser.add_argument("--end-time", type=float, default=0.1)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--choices", default="", help="comma-separated names from CHOICES (default: all)")
    parser.add_argument("--out", default=HERE)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    chosen = [c for c in CHOICES if not args.choices or c[0] in args.choices.split(",")]
    table = []
    for name, options in chosen:
        pairs = []
        for r in range(args.repeats):
            # The order alternates too, so that neither is always the second of a pair.
            first, second = ((name, options), ("default", "")) if r % 2 == 0 else (("default", ""), (name, options))
            a = run(args, first[0], first[1], r)
            b = run(args, second[0], second[1], r)
            pairs.append((a, b) if first[0] == name else (b, a))
        row = dict(choice=name, options=options)
        for key in ("pressure_s", "cpu_s"):
            ratios = sorted(p[0][key] / p[1][key] for p in pairs)
            row[key + "_ratio"] = statistics.median(ratios)
            row[key + "_ratio_min"], row[key + "_ratio_max"] = ratios[0], ratios[-1]
            row[key] = statistics.median(p[0][key] for p in pairs)
            row["default_" + key] = statistics.median(p[1][key] for p in pairs)
        row["iterations"] = statistics.median(p[0]["iterations"] for p in pairs)
        row["default_iterations"] = statistics.median(p[1]["iterations"] for p in pairs)
        row["drop_difference"] = statistics.median(p[0]["drop"] / p[1]["drop"] - 1 for p in pairs)
        table.append(row)
        print("%-34s pressure %.2f (%.2f-%.2f)  cpu %.2f  iterations %.1f (default %.1f)  dp %+.2e" % (
            name, row["pressure_s_ratio"], row["pressure_s_ratio_min"], row["pressure_s_ratio_max"],
            row["cpu_s_ratio"], row["iterations"], row["default_iterations"], row["drop_difference"]), flush=True)
    write(args, table)


def write(args, table):
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "solver_tuning.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        writer.writeheader()
        writer.writerows(table)
    lines = ["Case `%s`, %g s, %d rank(s), %d alternated pairs per choice; the default is the code's own at the "
             "time of the run (CG, rtol 1e-8, the preconditioner set up every 10 assemblies; BoomerAMG, or PETSc's "
             "sparse Cholesky on one rank for a small grid: docs/solver-tuning.md, ksp_view of the default run)." % (
                 os.path.relpath(args.case, ROOT), args.end_time, args.ranks, args.repeats), "",
             "| choice | pressure stage / default (median, min-max) | whole run CPU / default | iterations per solve "
             "(default) | mean pressure drop vs default |", "|---|---|---|---|---|"]
    for r in table:
        lines.append("| %s | %.2f (%.2f-%.2f) | %.2f (%.2f-%.2f) | %.1f (%.1f) | %+.1e |" % (
            r["choice"], r["pressure_s_ratio"], r["pressure_s_ratio_min"], r["pressure_s_ratio_max"],
            r["cpu_s_ratio"], r["cpu_s_ratio_min"], r["cpu_s_ratio_max"], r["iterations"], r["default_iterations"],
            r["drop_difference"]))
    with open(os.path.join(args.out, "solver_tuning.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 0.45 * len(table) + 1.2))
    y = range(len(table))
    med = [r["pressure_s_ratio"] for r in table]
    err = [[r["pressure_s_ratio"] - r["pressure_s_ratio_min"] for r in table],
           [r["pressure_s_ratio_max"] - r["pressure_s_ratio"] for r in table]]
    ax.barh(list(y), med, xerr=err, color="tab:blue", alpha=0.7)
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_yticks(list(y))
    ax.set_yticklabels([r["choice"] for r in table], fontsize=8)
    ax.set_xlabel("pressure stage time / default\n(median of alternated pairs, min-max)", fontsize=9)
    ax.set_title(os.path.basename(args.case), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "solver_tuning.png"), dpi=120)


if __name__ == "__main__":
    main()
