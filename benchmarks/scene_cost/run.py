#!/usr/bin/python3
"""Scene cost: what heat transfer costs a bed that does not use it (issue 7).

  /usr/bin/python3 benchmarks/scene_cost/run.py --tsunagi build/app/tsunagi --work /tmp/bench_scene_cost
      [--without-heat BINARY] [--repeat 5] [--end-time 0.1]

One bed, the jet bed of examples/tsuji1993_jet.opts (2400 particles, 15 x 90 gas cells) for
--end-time simulated seconds, run three (or four) ways:
  plain        the example as it is: heat transfer compiled in (Tsunagi has no build-time
               model switches), the scene does not ask for it;
  heat_off     the same with the heat options present but off: `-heat false`. That is the
               only form "present but off" can take: the heat models' own options
               (-coupling_heat_transfer, -dem_heat_capacity, ...) without -heat are refused
               as unused (tests/regression/bad_input.py), so they cannot sit in a file
               that does not use them;
  heat_on      for scale, the same bed with -heat (gas temperature, particle temperature,
               Ranz-Marshall exchange) and everything else the same: what using it costs;
  without_heat (with --without-heat) a binary built from a commit before any heat code
               (bfa7470, the last commit before issue 5): the bed with heat not compiled in.
               Other changes since that commit are in the comparison too.
The variants alternate run by run (this VM's speed drifts by up to 30 % within an hour), and
each one's fastest run counts. Reported per variant: wall time of the steps
(summary.json coupled.step_wall_time_s) per particle-step (DEM steps x particles), and the
memory per particle: summary.json's memory.bytes_per_particle (the particle data's
containers) and the heap increase of the whole run per particle (memory.heap_increase_bytes
/ particles: everything the run allocated, the gas included). The binary without heat has no
memory report; for it and for all, the peak resident set (/usr/bin/time -v) is given too.
The check (issue 7): time per particle-step and memory per particle of heat_off and
without_heat within 3 % of plain. Writes scene_cost.csv and scene_cost.md to --work and
exits non-zero if the check fails.
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(ROOT, "examples", "tsuji1993_jet.opts")
TOLERANCE = 0.03


def run_variant(binary, extra, out, end_time):
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    command = ["/usr/bin/time", "-v", "-o", os.path.join(out, "time.txt"), binary, "-options_file", EXAMPLE,
               "-end_time", repr(end_time), "-output_every", repr(end_time), "-output_dir", out, "-quiet"] + extra
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit("run failed (%s):\n%s" % (" ".join(command), result.stdout[-3000:]))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "time.txt")) as f:
        rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", f.read()).group(1))
    coupled = summary["coupled"]
    memory = summary.get("memory", {})
    # (The binary from before the heat code has no dem_steps: its interval is fixed.)
    dem_steps = coupled.get("dem_steps", coupled["gas_steps"] * coupled["dem_steps_per_gas_step"])
    particle_steps = dem_steps * coupled["particles"]
    return dict(step_wall_time_s=coupled["step_wall_time_s"], particle_steps=particle_steps,
                time_per_particle_step=coupled["step_wall_time_s"] / particle_steps,
                particles=coupled["particles"],
                bytes_per_particle=memory.get("bytes_per_particle"),
                heap_per_particle=(memory["heap_increase_bytes"] / coupled["particles"]) if memory else None,
                bytes_per_cell=memory.get("bytes_per_cell"), rss_mb=rss_kb / 1024.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsunagi", default=os.path.join(ROOT, "build", "app", "tsunagi"))
    parser.add_argument("--without-heat", default=None, help="a tsunagi built before the heat code (bfa7470)")
    parser.add_argument("--work", default="/tmp/bench_scene_cost")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--end-time", type=float, default=0.1)
    args = parser.parse_args()
    variants = [("plain", args.tsunagi, []), ("heat_off", args.tsunagi, ["-heat", "false"]),
                ("heat_on", args.tsunagi, ["-heat"])]
    if args.without_heat:
        variants.append(("without_heat", args.without_heat, []))
    runs = {name: [] for name, _, _ in variants}
    for attempt in range(args.repeat):
        for name, binary, extra in variants:
            r = run_variant(binary, extra, os.path.join(args.work, "%s_%d" % (name, attempt)), args.end_time)
            runs[name].append(r)
            print("  %-12s run %d: %.3f s, %.4g s per particle-step, RSS %.1f MB" %
                  (name, attempt + 1, r["step_wall_time_s"], r["time_per_particle_step"], r["rss_mb"]), flush=True)
    best = {name: min(rs, key=lambda r: r["step_wall_time_s"]) for name, rs in runs.items()}
    plain = best["plain"]
    rows, failures = [], []
    for name, _, _ in variants:
        b = best[name]
        row = dict(variant=name, step_wall_time_s=b["step_wall_time_s"],
                   all_times_s=" ".join("%.3f" % r["step_wall_time_s"] for r in runs[name]),
                   ns_per_particle_step=1e9 * b["time_per_particle_step"],
                   time_vs_plain=b["time_per_particle_step"] / plain["time_per_particle_step"] - 1,
                   bytes_per_particle=b["bytes_per_particle"], heap_per_particle=b["heap_per_particle"],
                   bytes_per_cell=b["bytes_per_cell"], rss_mb=b["rss_mb"])
        for key in ("bytes_per_particle", "heap_per_particle"):
            row[key + "_vs_plain"] = (b[key] / plain[key] - 1) if b[key] is not None else None
        row["rss_vs_plain"] = b["rss_mb"] / plain["rss_mb"] - 1
        rows.append(row)
        if name in ("heat_off", "without_heat"):
            checks = [("time per particle-step", row["time_vs_plain"])]
            checks += [(key, row[key + "_vs_plain"]) for key in ("bytes_per_particle", "heap_per_particle")
                       if row[key + "_vs_plain"] is not None]
            if name == "without_heat":
                checks.append(("peak resident set", row["rss_vs_plain"]))
            for what, value in checks:
                ok = abs(value) <= TOLERANCE
                print("  %s: %s %+.2f %% of plain (within %g %%: %s)" % (name, what, 100 * value, 100 * TOLERANCE,
                                                                        "yes" if ok else "NO"))
                if not ok:
                    failures.append("%s %s %+.2f %%" % (name, what, 100 * value))
    with open(os.path.join(args.work, "scene_cost.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)

    def pct(v):
        return "" if v is None else "%+.1f %%" % (100 * v)

    def num(v, fmt):
        return "n/a" if v is None else fmt % v
    lines = ["| variant | steps wall time (s), best of %d | ns per particle-step | vs plain | bytes per particle "
             "(particle data) | vs plain | heap per particle (whole run) | vs plain | bytes per cell | peak RSS (MB) |"
             % args.repeat, "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %.3f (%s) | %.1f | %s | %s | %s | %s | %s | %s | %.1f |" % (
            r["variant"], r["step_wall_time_s"], r["all_times_s"], r["ns_per_particle_step"], pct(r["time_vs_plain"]),
            num(r["bytes_per_particle"], "%.0f"), pct(r["bytes_per_particle_vs_plain"]),
            num(r["heap_per_particle"], "%.0f"), pct(r["heap_per_particle_vs_plain"]),
            num(r["bytes_per_cell"], "%.0f"), r["rss_mb"]))
    with open(os.path.join(args.work, "scene_cost.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    if failures:
        sys.exit("scene cost: not within %g %% of plain: %s" % (100 * TOLERANCE, "; ".join(failures)))
    print("scene cost: heat_off%s within %g %% of plain in time and memory per particle" %
          (" and without_heat" if args.without_heat else "", 100 * TOLERANCE))


if __name__ == "__main__":
    main()
