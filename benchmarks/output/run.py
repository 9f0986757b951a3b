#!/usr/bin/python3
"""Time to write one output of 1e6 particles and a 1e6-cell gas field, in MB/s, on 1 and 2 ranks.

  /usr/bin/python3 benchmarks/output/run.py --tsunagi build/app/tsunagi --work /tmp/bench_output
      [--ranks 1,2] [--cells 100] [--repeat 1]

The scene: a coupled case in a 1 m cube of --cells^3 gas cells (100^3 = 1e6), filled with a
held lattice of --cells^3 spheres (d = 0.95 cell, spacing 0.9975 cell: 1e6 spheres), air at
rest, run for one gas step (-max_steps 1), so that it writes two outputs: t = 0 and after the
step. An output is fields_N.h5 (velocity, pressure, void fraction, solid fraction, solid
velocity: 9 reals a cell), particles_N.h5 (18 reals a particle, in id order) and the three
XDMF indices. Reported per rank count:
- the bytes written by the outputs (the .h5 and .xmf files),
- output s: the output wall time the run measures itself (summary.json,
  coupled.output_wall_time_s: everything CoupledScene::writeFields does: the projection of
  the solid fields onto the grid, the gas velocity at the cell centres, the particles' id
  order, the HDF5 files and the indices), per output, and MB/s = bytes / that time;
- HDF5 s: the time PETSc's -log_view gives the VecView calls (the collective dataset writes
  alone, the largest over the ranks), and MB/s over that.
- checkpoint: the run also writes one checkpoint after its step (-checkpoint_every_steps 1;
  the particles have friction, so each carries its 12 contact-history slots as a real run's
  do): its size, and its time from -log_view's Checkpoint stage (written, flushed to disk
  with fsync, renamed), and MB/s over that.
MB = 1e6 bytes. The files go to --work; the figures are those of that file system (the
page cache, unless the files outgrow it: nothing is synced). --repeat runs each rank count
that many times and keeps the fastest output.
"""
import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import time


def run_case(args, ranks, attempt):
    out = os.path.join(args.work, "np%d_%d" % (ranks, attempt))
    if os.path.isdir(out):
        shutil.rmtree(out)
    n = args.cells
    command = ["mpiexec", "-n", str(ranks), "--oversubscribe", args.tsunagi, "-particles", "-fluid",
               "-fluid_grid", "%d,%d,%d" % (n, n, n), "-fluid_extent", "1,1,1", "-fluid_density", "1.2",
               "-fluid_viscosity", "1.8e-5", "-dem_hold_particles", "true", "-dem_size_parameters",
               repr(0.95 / n), "-dem_lattice_gap", "0.05", "-max_steps", "1", "-end_time", "1",
               "-output_every", "1", "-dem_friction", "0.3", "-checkpoint_every_steps", "1",
               "-output_dir", out, "-quiet", "-log_view"]
    started = time.monotonic()
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - started
    if result.returncode != 0:
        sys.exit("tsunagi failed on %d ranks:\n%s\n%s" % (ranks, " ".join(command), result.stderr))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    # -log_view's event line: name, count, ratio, max time, ...
    view = re.search(r"^VecView\s+(\d+)\s+\S+\s+(\S+)", result.stdout, re.M)
    # -log_view's stage summary line: "N:      Checkpoint: <time> ..."
    stage = re.search(r"^\s*\d+:\s+Checkpoint:\s+(\S+)", result.stdout, re.M)
    checkpoints = glob.glob(os.path.join(out, "checkpoint_*.h5"))
    files = [p for p in glob.glob(os.path.join(out, "*.h5")) if p not in checkpoints] + \
        glob.glob(os.path.join(out, "*.xmf"))
    outputs = len(glob.glob(os.path.join(out, "fields_*.h5")))
    return {"ranks": ranks, "particles": summary["coupled"]["particles"], "cells": n ** 3, "outputs": outputs,
            "bytes": sum(os.path.getsize(p) for p in files),
            "output_s": summary["coupled"]["output_wall_time_s"], "hdf5_s": float(view.group(2)) if view else float("nan"),
            "checkpoint_bytes": sum(os.path.getsize(p) for p in checkpoints), "checkpoints": len(checkpoints),
            "checkpoint_s": float(stage.group(1)) if stage else float("nan"),
            "run_s": wall, "command": " ".join(command)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsunagi", default="build/app/tsunagi")
    parser.add_argument("--work", default="/tmp/bench_output")
    parser.add_argument("--ranks", default="1,2")
    parser.add_argument("--cells", type=int, default=100, help="cells (and spheres) along each axis")
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    args.tsunagi = os.path.abspath(args.tsunagi)
    os.makedirs(args.work, exist_ok=True)
    rows = []
    for ranks in (int(r) for r in args.ranks.split(",")):
        best = min((run_case(args, ranks, a) for a in range(args.repeat)), key=lambda r: r["output_s"])
        rows.append(best)
        print("ran %d rank(s): %.1f s in all; %s" % (ranks, best["run_s"], best["command"]))
    header = ("ranks", "particles", "cells", "MB/output", "output s/output", "MB/s", "HDF5 s/output", "HDF5 MB/s",
              "MB/checkpoint", "s/checkpoint", "checkpoint MB/s")
    table = []
    for r in rows:
        mb = r["bytes"] / 1e6 / r["outputs"]
        table.append(("%d" % r["ranks"], "%d" % r["particles"], "%d" % r["cells"], "%.1f" % mb,
                      "%.2f" % (r["output_s"] / r["outputs"]), "%.0f" % (mb * r["outputs"] / r["output_s"]),
                      "%.2f" % (r["hdf5_s"] / r["outputs"]), "%.0f" % (mb * r["outputs"] / r["hdf5_s"]),
                      "%.1f" % (r["checkpoint_bytes"] / 1e6 / max(r["checkpoints"], 1)),
                      "%.2f" % (r["checkpoint_s"] / max(r["checkpoints"], 1)),
                      "%.0f" % (r["checkpoint_bytes"] / 1e6 / r["checkpoint_s"])))
    widths = [max(len(h), *(len(t[c]) for t in table)) for c, h in enumerate(header)]
    print()
    print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
    for t in table:
        print("  ".join(v.rjust(w) for v, w in zip(t, widths)))
    with open(os.path.join(args.work, "output_benchmark.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
