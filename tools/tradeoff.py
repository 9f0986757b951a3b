#!/usr/bin/python3
"""Speed against accuracy: sweep one knob at a time from a reference case and measure both.

  /usr/bin/python3 tools/tradeoff.py CASE.opts --work DIR --end-time T --average-from T0
      [--knob stiffness=0.1,0.01] [--knob interval=10,20] [--knob rtol=1e-4,1e-3]
      [--knob grid=0.5,2] [--knob projection=pcm,gaussian] [--knob dt_fraction=0.1]
      [--knob=-ANY_OPTION=v1,v2] [--combine "stiffness=0.01 cfl=0.9"] [--jobs N] [--ranks N] [--option "-name value" ...] [--tsunagi BINARY]

The reference is CASE.opts as written (with --option additions and the run-time options
below). Each knob value is one run that differs from the reference in that knob alone:
  stiffness=f     the contact stiffness times f: -dem_stiffness_scale f (times the case's own),
                  which multiplies the linear spring, or for Hertz contacts the moduli of
                  particles and walls (the stiffness is proportional to E). The DEM step
                  follows from the contact time (t_c ~ f^-1/2 linear, f^-2/5 Hertz), and with
                  a fixed -coupling_interval the gas step with it. (Before 2026-12-17 this
                  knob set -dem_young times f, the same contacts for Hertz, none for linear
                  springs);
  grid=f          the gas cells per axis times f (rounded; axes of one cell stay one);
  interval=n      -coupling_interval n (DEM steps per gas step);
  rtol=x          -fluid_pressure_ksp_rtol x;
  projection=k    -coupling_projection k (pcm, divided, gaussian);
  dt_fraction=x   -dem_dt_fraction x (the DEM step as a fraction of the contact time);
  cfl=x           -fluid_cfl x (the gas step's Courant number);
  seed=n          -dem_seed n: another random initial packing and nothing else. Not a speed
                  knob: its errors are the noise floor, what a chaotic bed's statistics over
                  the window differ by between two equally valid runs;
  coarse_grain=l  scaled-up particles (-dem_coarse_grain l): the source's sizes times l, each
                  particle standing for l^3 of the reference's (the same solid mass with l^-3
                  as many particles; the contact time and so the DEM step grow as l);
  -OPTION=v       any option of the case, set to v.
--combine "NAME=v NAME=v" makes one run with several knobs at once (knob "combined").
--jobs N runs N cases at a time (the reference beside the others).
Every run goes to DIR/<knob>_<value> (the reference to DIR/reference); a run already complete
there (summary.json with status completed and the same command) is not run again, so a
sweep can be extended or resumed.
--checkpoint-every S gives every run a checkpoint each S simulated seconds: a run stopped
before its end (the machine needed elsewhere, a time limit) then continues from its newest
checkpoint when the sweep is run again with the same command, bit-for-bit, instead of
starting over, and its CPU time is that of all its parts (each checkpoint carries what was
spent to reach it: summary.json cumulative_cpu_time_s; the work after the last checkpoint
of a stopped part is redone, and counted once). For hour-long references.
--start-from CHECKPOINT starts every run from one checkpoint (of any run of the case, -restart),
each with its own knobs, instead of from the case's initial state: for a reference too dear to
run through its settling, all runs share a state already at steady state and are measured from
there. The knobs then act from the checkpoint on: give --average-from late enough after it
that the runs have forgotten their common start (a few bubble periods in a bubbling bed). The
CPU time is each run's own from the checkpoint on (what the checkpoint carries is not counted).
Knobs that cannot act from a checkpoint are refused: grid (the gas fields are the
checkpoint's) and coarse_grain (so are the particles).

Measured over the window t >= --average-from, for each run:
  - time-mean pressure drop and its standard deviation (monitor.csv pressure_drop: the case
    needs -monitor_pressure_drop), and the dominant frequency of its fluctuations (the peak
    of the periodogram of the mean-free series, Hann window, above 1/(window length/4));
  - mean bed height: per particle output in the window, the height below which 95 % of the
    particles' centres lie plus one radius (robust against a few thrown particles, unlike
    the top particle), averaged over the outputs;
  - the time-averaged solid fraction across the bed at two heights (--profile-heights,
    default 1/4 and 1/2 of the reference's bed height): the fields' solid_fraction in the row
    of cells containing that height, averaged over the outputs in the window (and over the
    depth in 3D), compared by relative L2 norm with the reference (on the reference's cells;
    a run on another grid is interpolated linearly across the bed first);
  - wall time of the run (summary.json wall_time_s), its CPU time (all ranks, from the
    operating system: on a machine shared with other work the wall time of the same run
    varies by tens of per cent, the CPU time much less) and speed-up = reference / run in
    CPU time (in wall time for runs that have no CPU time recorded);
  - bubbles, as tools/bubbles.py measures them with its defaults (metrics() there) over the
    field outputs in the window: the mean equivalent diameter of the bubbles, their mean rise
    velocity, and their frequency at half the reference's bed height (upward crossings per
    second); empty where a run has none (its outputs too far apart to follow bubbles: lower
    -output_every with --option).
Errors are relative to the reference's value. The reference's own statistical uncertainty is
given too: the standard error of the window means of pressure drop and bed height from
batch means (8 batches), relative: an error below it is noise, not the knob.
Writes DIR/tradeoff.csv, DIR/tradeoff.md and DIR/tradeoff.png (error against speed-up, one
marker per run, the criterion lines of --criterion).
"""
import argparse
import csv
import glob
import json
import math
import os
import shlex
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib  # noqa: E402
import bubbles  # noqa: E402
import plotlib  # noqa: E402

ROOT = plotlib.ROOT
LOOP_TIME = 0  # the simulated time's place in a checkpoint's /run/loop (after its count): run_loop.cpp LoopState
KNOBS = ("stiffness", "grid", "interval", "rtol", "projection", "dt_fraction", "cfl", "seed", "coarse_grain")


def parse_knob(text):
    if "=" not in text:
        raise SystemExit("--knob %s: give NAME=v1,v2,..." % text)
    name, values = text.split("=", 1)
    if not name.startswith("-") and name not in KNOBS:
        raise SystemExit("--knob %s: unknown knob '%s' (knobs: %s, or an option -NAME)" % (text, name, ", ".join(KNOBS)))
    return name, [v for v in values.split(",") if v]


def knob_options(name, value, resolved):
    """The options a knob value sets, from the reference's resolved case (case.opts)."""
    def need(option):
        if option not in resolved:
            raise SystemExit("knob %s: the reference case has no %s" % (name, option))
        return resolved[option]
    if name.startswith("-"):
        return [(name, value)]
    if name == "stiffness":
        # -dem_stiffness_scale multiplies the linear spring or the moduli (walls included).
        return [("-dem_stiffness_scale", repr(float(resolved.get("-dem_stiffness_scale", "1")) * float(value)))]
    if name == "grid":
        f = float(value)
        cells = [int(c) for c in need("-fluid_grid").split(",")]
        return [("-fluid_grid", ",".join(str(c if c == 1 else max(1, int(round(c * f)))) for c in cells))]
    if name == "interval":
        return [("-coupling_interval", value)]
    if name == "rtol":
        return [("-fluid_pressure_ksp_rtol", value)]
    if name == "projection":
        return [("-coupling_projection", value)]
    if name == "dt_fraction":
        return [("-dem_dt_fraction", value)]
    if name == "cfl":
        return [("-fluid_cfl", value)]
    if name == "seed":
        return [("-dem_seed", value)]
    if name == "coarse_grain":
        # Scaled-up particles: l times the source's sizes (every size parameter is a length),
        # each standing for l^3 of the reference's (the same solid mass: l^-3 as many).
        f = float(value)
        sizes = [float(x) for x in resolved.get("-dem_size_parameters", "0.002").split(",")]
        return [("-dem_coarse_grain", repr(f)), ("-dem_size_parameters", ",".join(repr(f * x) for x in sizes))]
    raise AssertionError(name)


def case_command(args, label, extra):
    out = os.path.join(args.work, label)
    command = [args.tsunagi, "-options_file", os.path.abspath(args.case)]
    for name, value in args.extra_options + [("-end_time", repr(args.end_time))] + extra:
        command += [name] + ([value] if value is not None else [])
    command += ["-output_dir", out, "-quiet"]
    if args.start_from:
        command += ["-restart", args.start_from]
    if args.ranks > 1:
        command = ["mpiexec", "-n", str(args.ranks), "--oversubscribe"] + command
    return out, command


def run_case(args, label, extra, started=None):
    """Runs one case unless it is complete from before; (output folder, failure or None).
    `started` (a threading.Event) is set once the run's case.opts exists, or it ended, or
    could not start (the caller waits on it)."""
    try:
        return _run_case(args, label, extra, started)
    finally:
        if started:
            started.set()


def _run_case(args, label, extra, started):
    out, command = case_command(args, label, extra)
    summary_path = os.path.join(out, "summary.json")
    command_path = os.path.join(out, "tradeoff_command.txt")
    text = " ".join(shlex.quote(c) for c in command)
    if os.path.isfile(summary_path) and os.path.isfile(command_path):
        with open(command_path) as f, open(summary_path) as g:
            previous = f.read().strip()
            completed = json.load(g).get("status") == "completed"
        if previous == text and completed:
            print("  %-28s (done before)" % label, flush=True)
            return out, None
        if completed:
            # A completed run of another command (another binary path, option or end time):
            # kept aside, not overwritten (an hour of CPU may be in it).
            kept = next(out + ".%d" % k for k in range(1, 1000) if not os.path.exists(out + ".%d" % k))
            os.rename(out, kept)
            print("  %-28s a completed run of another command is kept in %s" % (label, kept), flush=True)
    os.makedirs(out, exist_ok=True)
    # A run of this command stopped after a checkpoint continues from it (--checkpoint-every).
    started_path = os.path.join(out, "tradeoff_started.txt")
    resume = False
    if args.checkpoint_every > 0 and os.path.isfile(started_path) and glob.glob(os.path.join(out, "checkpoint_*.h5")):
        with open(started_path) as f:
            resume = f.read().strip() == text
    stale = [summary_path, command_path]  # of a run that did not finish (a stopped part's, when resuming)
    if not resume:
        stale += [os.path.join(out, "case.opts")] + glob.glob(os.path.join(out, "checkpoint_*.h5"))
        with open(started_path, "w") as f:
            f.write(text + "\n")
    for path in stale:
        if os.path.isfile(path):
            os.remove(path)
    print("  %-28s %s%s" % (label, " ".join("%s %s" % (n, v or "") for n, v in extra) or "(reference)",
                            " (resumed from its newest checkpoint)" if resume else ""), flush=True)
    log_path = os.path.join(out, "tradeoff_log.txt")
    with open(log_path, "a" if resume else "w") as log:
        if resume:
            # From this run's own newest checkpoint (instead of --start-from's, if given).
            command = command[:-2] + ["-restart", out] if args.start_from else command + ["-restart", out]
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
        if started:
            while process.poll() is None and not os.path.isfile(os.path.join(out, "case.opts")):
                time.sleep(0.5)
            started.set()
        # CPU time of this run alone (all its ranks: mpiexec waits for them, and wait4 reports
        # a process with its waited-for children), which other work on the machine changes
        # far less than the wall time; with --jobs > 1 the runs share the machine.
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    if resume and process.returncode == 0:
        # The parts before this one, up to the checkpoint it continued from.
        with open(summary_path) as f:
            done = json.load(f)
        cpu += done["cumulative_cpu_time_s"] - done["cpu_time_s"] - args.start_cpu
    with open(os.path.join(out, "tradeoff_cpu_s.txt"), "w") as f:
        f.write("%r\n" % cpu)
    if process.returncode != 0:
        with open(log_path) as f:
            lines = [line for line in f.read().splitlines() if line.strip()]
        message = next((line for line in lines if "tsunagi:" in line or "ERROR:" in line), lines[-1] if lines else "")
        return out, "failed (exit %d): %s" % (process.returncode, message.strip()[:300])
    with open(command_path, "w") as f:
        f.write(text + "\n")
    return out, None


def dominant_frequency(t, x):
    if len(t) < 16:
        return float("nan")
    dt = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1], dt)
    y = np.interp(grid, t, x)
    y = (y - y.mean()) * np.hanning(len(y))
    power = np.abs(np.fft.rfft(y)) ** 2
    freq = np.fft.rfftfreq(len(y), dt)
    keep = freq >= 4.0 / (grid[-1] - grid[0])
    return float(freq[keep][np.argmax(power[keep])]) if np.any(keep) else float("nan")


def output_time(path):
    with h5py.File(path, "r") as f:
        return float(np.ravel(f.attrs["time"])[0])


def vertical_axis(out, vertical_3d):
    """The run's vertical axis: y in 2D, `vertical_3d` in 3D."""
    options = plotlib.read_case_options(out)
    return 1 if len(options.get("-fluid_grid", "1,1").split(",")) == 2 else vertical_3d


def bed_heights(out, vertical_3d, start=-math.inf):
    """(time, bed height) of each particle output of the run in `out` from time `start` on:
    the height below which 95 % of the particles' centres lie plus their mean radius (robust
    against a few thrown particles), above the bottom of the box, along y in 2D and along
    axis `vertical_3d` in 3D."""
    box = plotlib.scene_box(out)
    vertical = vertical_axis(out, vertical_3d)
    rows = []
    for path in plotlib.particle_files(out):
        with h5py.File(path, "r") as f:
            t = float(np.ravel(f.attrs["time"])[0])
            if t < start - 1e-12:
                continue
            y, r = np.array(f["position"])[:, vertical], np.array(f["radius"])
        rows.append((t, float(np.percentile(y, 95) + np.mean(r) - box[0][vertical])))
    return rows


def measure(out, args):
    monitor = plotlib.read_csv(os.path.join(out, "monitor.csv"))
    t = monitor["time"]
    if "pressure_drop" not in monitor:
        raise SystemExit("%s: monitor.csv has no pressure_drop: give the case -monitor_pressure_drop" % out)
    w = t >= args.average_from - 1e-12
    if np.count_nonzero(w) < 16:
        raise SystemExit("%s: fewer than 16 monitor rows after --average-from %g" % (out, args.average_from))
    dp = monitor["pressure_drop"][w]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    cpu_path = os.path.join(out, "tradeoff_cpu_s.txt")
    cpu = float(open(cpu_path).read()) if os.path.isfile(cpu_path) else None
    # All the parts of a resumed run, less what --start-from's checkpoint carries.
    wall = summary.get("cumulative_wall_time_s", summary["wall_time_s"]) - args.start_wall
    m = dict(wall_time_s=wall, cpu_time_s=cpu, dp_mean=float(np.mean(dp)), dp_std=float(np.std(dp)),
             dp_frequency=dominant_frequency(t[w], dp), dp_mean_se=benchlib.batch_error(dp))
    m["step_set_by"] = step_set_by(summary)
    box, vertical = plotlib.scene_box(out), vertical_axis(out, args.vertical)
    heights = [h for _, h in bed_heights(out, args.vertical, args.average_from)]
    if not heights:
        raise SystemExit("%s: no particle output after --average-from %g (lower -output_every)" % (out, args.average_from))
    m["bed_height"] = float(np.mean(heights))
    m["bed_height_se"] = benchlib.batch_error(np.array(heights)) if len(heights) >= 16 else float("nan")
    m["outputs"] = len(heights)
    # Time-averaged solid fraction: (ny, nx) in 2D, (nz, ny, nx) in 3D, natural order.
    total, count = None, 0
    for path in sorted(glob.glob(os.path.join(out, "fields_*.h5"))):
        if output_time(path) < args.average_from - 1e-12:
            continue
        with h5py.File(path, "r") as f:
            phi = np.array(f["solid_fraction"])
        total = phi if total is None else total + phi
        count += 1
    m["solid_fraction"] = total / count if count else None
    m["box"] = box
    m["vertical"] = vertical
    m["out"] = out
    return m


def step_set_by(summary):
    """What set the run's steps (summary.json of its last part): the limit that set most gas
    steps, and for a coupled run most DEM steps, with the DEM step's mean share of its own
    stable step (well below 1: the contacts do not set the cost, and a softer contact will not
    pay)."""
    def most(counts):
        key = max(counts, key=counts.get)
        return "%s (%.0f %%)" % (key, 100.0 * counts[key] / sum(counts.values()))
    parts = []
    if summary.get("time_step_limits"):
        parts.append(most(summary["time_step_limits"]))
    coupled = summary.get("coupled", {})
    if coupled.get("dem_step_limits"):
        parts.append("DEM: %s, %.2f of its stable step" % (most(coupled["dem_step_limits"]),
                                                          coupled.get("dem_step_over_its_limit_mean", float("nan"))))
    return "; ".join(parts)


def profile(m, height):
    """Solid fraction across the bed in the row of cells at `height` above the bottom, as
    (positions across, values): the first horizontal axis, averaged over the other."""
    phi, box, vertical = m["solid_fraction"], m["box"], m["vertical"]
    if phi.ndim == 2:  # (ny, nx)
        ny, nx = phi.shape
        row = min(ny - 1, int(height / ((box[1][1] - box[0][1]) / ny)))
        values = phi[row, :]
    else:  # (nz, ny, nx), vertical axis given
        axis = {0: 2, 1: 1, 2: 0}[vertical]
        n = phi.shape[axis]
        row = min(n - 1, int(height / ((box[1][vertical] - box[0][vertical]) / n)))
        plane = np.take(phi, row, axis=axis)  # 2D: the two horizontal axes
        values = plane.mean(axis=0)
    across = 0 if vertical != 0 else 1
    width = box[1][across] - box[0][across]
    x = (np.arange(len(values)) + 0.5) * width / len(values)
    return x, values


def profile_error(m, ref, height):
    if m["solid_fraction"] is None or ref["solid_fraction"] is None:
        return float("nan")
    xr, vr = profile(ref, height)
    x, v = profile(m, height)
    v_on_ref = np.interp(xr, x, v)
    return float(np.linalg.norm(v_on_ref - vr) / np.linalg.norm(vr)) if np.linalg.norm(vr) > 0 else float("nan")


BED_METRICS = [("dp_mean", "mean pressure drop"), ("dp_std", "std of pressure drop"),
               ("bed_height", "mean bed height"), ("dp_frequency", "dominant frequency")]
BUBBLE_METRICS = [("bubble_diameter", "mean bubble diameter"), ("bubble_rise_velocity", "mean bubble rise velocity"),
                  ("bubble_frequency", "bubble frequency at half the bed height")]
METRICS = BED_METRICS + BUBBLE_METRICS


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], epilog=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="the reference case (a PETSc options file)")
    parser.add_argument("--work", required=True, help="folder for the runs and the table")
    parser.add_argument("--end-time", type=float, required=True, help="simulated time of every run (s)")
    parser.add_argument("--average-from", type=float, required=True, help="start of the averaging window (s)")
    parser.add_argument("--knob", action="append", default=[], help="NAME=v1,v2,... (repeatable)")
    parser.add_argument("--option", action="append", default=[], help='"-name value" added to every run')
    parser.add_argument("--profile-heights", default=None, help="two heights above the bottom (m), comma-separated")
    parser.add_argument("--vertical", type=int, default=1, help="vertical axis of a 3D case (0, 1, 2; default 1)")
    parser.add_argument("--criterion", default="0.05", help="error line drawn on the plot (default 0.05)")
    parser.add_argument("--combine", action="append", default=[],
                        help='"NAME=v NAME=v ...": one run with all these knob values (repeatable)')
    parser.add_argument("--jobs", type=int, default=1,
                        help="runs at a time (default 1; more share the machine's cores, which slows each run's "
                             "CPU time a little through shared memory bandwidth)")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--checkpoint-every", type=float, default=0.0,
                        help="simulated seconds between checkpoints of every run (0: none): a stopped run resumes")
    parser.add_argument("--start-from", default=None,
                        help="a checkpoint file every run starts from (-restart), each with its own knobs")
    parser.add_argument("--tsunagi", default=os.path.join(ROOT, "build", "app", "tsunagi"))
    parser.add_argument("--title", default=None)
    args = parser.parse_args()
    if not os.path.isfile(args.case):
        raise SystemExit("no case file %s" % args.case)
    args.extra_options = []
    for text in args.option:
        parts = shlex.split(text)
        args.extra_options.append((parts[0], parts[1] if len(parts) > 1 else None))
    if not args.checkpoint_every >= 0:
        raise SystemExit("--checkpoint-every %g: give the simulated seconds between checkpoints (> 0), or 0 for none"
                         % args.checkpoint_every)
    if args.checkpoint_every > 0:
        args.extra_options += [("-checkpoint_every", repr(args.checkpoint_every)), ("-checkpoint_keep", "2")]
    args.start_cpu = args.start_wall = 0.0  # what --start-from's checkpoint carries: not a cost of the runs
    if args.start_from:
        args.start_from = os.path.abspath(args.start_from)
        if not os.path.isfile(args.start_from):
            raise SystemExit("--start-from %s: give a checkpoint file (checkpoint_*.h5)" % args.start_from)
        with h5py.File(args.start_from, "r") as f:
            start_time = float(np.ravel(f["/run/loop"])[1 + LOOP_TIME])
            if "/run/cost" in f:
                args.start_cpu, args.start_wall = (float(x) for x in np.ravel(f["/run/cost"])[1:3])
        if args.average_from < start_time + 1e-12 or args.end_time <= start_time:
            raise SystemExit("--start-from %s is at t = %g s: give --average-from after it (time for the runs to "
                             "forget their common start) and --end-time after that" % (args.start_from, start_time))
    knobs = [parse_knob(k) for k in args.knob]
    # A combination: several knobs at one value each, in one run.
    combos = []
    for text in args.combine:
        parts = [parse_knob(k) for k in text.split()]
        if not parts or any(len(values) != 1 for _, values in parts):
            raise SystemExit("--combine '%s': give NAME=v items with one value each, space-separated" % text)
        combos.append([(name, values[0]) for name, values in parts])
    fixed = {"grid", "coarse_grain"} & {name for name, _ in knobs + [nv for combo in combos for nv in combo]}
    if args.start_from and fixed:
        raise SystemExit("--start-from: the knob%s %s cannot act from a checkpoint (its gas grid and particles are "
                         "the checkpoint's); sweep %s from the case's initial state" %
                         ("s" if len(fixed) > 1 else "", ", ".join(sorted(fixed)), "them" if len(fixed) > 1 else "it"))
    os.makedirs(args.work, exist_ok=True)
    print("tradeoff: reference %s, %g s simulated, averaged from %g s" % (args.case, args.end_time, args.average_from))
    # The knobs' options come from the reference's resolved options (case.opts, written at
    # its set-up), so the other runs can start beside it when --jobs > 1.
    pool = ThreadPoolExecutor(max_workers=max(1, args.jobs))
    started = threading.Event()
    reference_run = pool.submit(run_case, args, "reference", [], started)
    started.wait()
    out = os.path.join(args.work, "reference")
    if not os.path.isfile(os.path.join(out, "case.opts")):
        raise SystemExit("the reference run failed: %s" % reference_run.result()[1])
    resolved = plotlib.read_case_options(out)
    planned = [(name, value, knob_options(name, value, resolved), "%s_%s" % (name.lstrip("-"), value))
               for name, values in knobs for value in values]
    for combo in combos:
        extra = [option for name, value in combo for option in knob_options(name, value, resolved)]
        planned.append(("combined", " ".join("%s=%s" % nv for nv in combo), extra,
                        "+".join("%s_%s" % (name.lstrip("-"), value) for name, value in combo)))
    runs = [pool.submit(run_case, args, label, extra) for _, _, extra, label in planned]
    out, failure = reference_run.result()
    if failure:
        raise SystemExit("the reference run failed: %s" % failure)
    ref = measure(out, args)
    if args.profile_heights:
        heights = [float(h) for h in args.profile_heights.split(",")]
    else:
        heights = [0.25 * ref["bed_height"], 0.5 * ref["bed_height"]]
    measured = [("reference", "", ref, None)]
    for (name, value, _, _), run in zip(planned, runs):
        out, failure = run.result()
        measured.append((name, value, measure(out, args) if not failure else None, failure))
    pool.shutdown()
    bubble_height = 0.5 * ref["bed_height"]
    for _, _, m, _ in measured:
        if m is not None:
            m.update(bubbles.metrics(m["out"], args.average_from, bubble_height))
    rows = []
    for name, value, m, failure in measured:
        row = dict(knob=name, value=value, status="ok" if not failure else failure)
        if m is not None:
            row["wall_time_s"] = m["wall_time_s"]
            row["cpu_time_s"] = m["cpu_time_s"]
            row["step_set_by"] = m["step_set_by"]
            # From the CPU times where both runs have them (runs of an older tradeoff.py do
            # not), else from the wall times.
            row["speed_up_by"] = "cpu" if m["cpu_time_s"] and ref["cpu_time_s"] else "wall"
            row["speed_up"] = (ref["cpu_time_s"] / m["cpu_time_s"] if row["speed_up_by"] == "cpu"
                               else ref["wall_time_s"] / m["wall_time_s"])
            row["wall_speed_up"] = ref["wall_time_s"] / m["wall_time_s"]
            for key, _ in METRICS:
                row[key] = m[key]
                row[key + "_error"] = m[key] / ref[key] - 1 if ref[key] else float("nan")
            for i, h in enumerate(heights):
                row["profile%d_error" % (i + 1)] = profile_error(m, ref, h)
        rows.append(row)
    fields = ["knob", "value", "status", "wall_time_s", "cpu_time_s", "speed_up", "speed_up_by", "wall_speed_up"] + \
             [k for key, _ in METRICS for k in (key, key + "_error")] + ["profile1_error", "profile2_error", "step_set_by"]
    with open(os.path.join(args.work, "tradeoff.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)

    def pct(v):
        return "" if v is None or (isinstance(v, float) and math.isnan(v)) else "%+.1f %%" % (100 * v)
    criterion = float(args.criterion)
    lines = ["Reference: `%s`, %g s simulated, window from %g s: mean pressure drop %.1f Pa (standard error %.2f %%), "
             "std %.1f Pa, bed height %.4f m (standard error %s), dominant frequency %.2f Hz, wall time %.1f s. "
             "Solid-fraction profiles at %.4f and %.4f m. Bubbles: mean diameter %.4g m, rise velocity %.3g m/s, "
             "frequency %.3g /s at %.4f m." % (
                 args.case, args.end_time, args.average_from, ref["dp_mean"], 100 * ref["dp_mean_se"] / ref["dp_mean"],
                 ref["dp_std"], ref["bed_height"],
                 "%.2f %%" % (100 * ref["bed_height_se"] / ref["bed_height"]) if not math.isnan(ref["bed_height_se"])
                 else "n/a", ref["dp_frequency"], ref["wall_time_s"], heights[0], heights[1], ref["bubble_diameter"],
                 ref["bubble_rise_velocity"], ref["bubble_frequency"], bubble_height), "",
             "| knob | value | wall time (s) | CPU time (s) | speed-up | mean dp | std dp | bed height | frequency | "
             "profile 1 | profile 2 | bubble D | rise velocity | bubble frequency | dp and height within %g %% | "
             "step set by |" % (100 * criterion), "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append("| %s | %s | %s |%s" % (r["knob"], r["value"], r["status"], "  |" * 13))
            continue
        within = abs(r["dp_mean_error"]) <= criterion and abs(r["bed_height_error"]) <= criterion
        lines.append("| %s | %s | %.1f | %s | %.2f%s | %s | %s | %s | %s | %.1f %% | %.1f %% | %s | %s | %s | %s | %s |" % (
            r["knob"], r["value"], r["wall_time_s"], "%.1f" % r["cpu_time_s"] if r["cpu_time_s"] else "n/a",
            r["speed_up"], "" if r["speed_up_by"] == "cpu" else " (wall)", pct(r["dp_mean_error"]), pct(r["dp_std_error"]),
            pct(r["bed_height_error"]), pct(r["dp_frequency_error"]), 100 * r["profile1_error"],
            100 * r["profile2_error"], pct(r["bubble_diameter_error"]), pct(r["bubble_rise_velocity_error"]),
            pct(r["bubble_frequency_error"]), "yes" if within else "no", r.get("step_set_by", "")))
    lines.append("")
    lines.append("Speed-up: from the CPU times of the run and the reference (all ranks), or from the wall times "
                 "where a run has no CPU time recorded (marked wall).")
    unchanged = [r["value"] for r in rows if r["knob"] == "seed" and r["status"] == "ok" and
                 all(r[key + "_error"] == 0 for key, _ in BED_METRICS)]
    if unchanged:
        lines.append("**Seed %s changed nothing**: this case's particle source does not draw on -dem_seed (a lattice "
                     "or a file), so those rows are no noise floor; perturb the packing another way." %
                     ", ".join(unchanged))
    if any(r["knob"] == "seed" for r in rows):
        lines.append("Rows of knob seed differ from the reference in the random initial packing alone: their errors "
                     "are the noise floor of these statistics over this window, below which no knob's error means "
                     "anything.")
    lines.append("Errors relative to the reference; profiles: relative L2 difference of the time-averaged solid "
                 "fraction across the bed. Command: `/usr/bin/python3 tools/tradeoff.py %s`" %
                 " ".join(shlex.quote(a) for a in sys.argv[1:]))
    with open(os.path.join(args.work, "tradeoff.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    draw(rows, criterion, args, os.path.join(args.work, "tradeoff.png"))
    print("tradeoff: %s/tradeoff.csv, tradeoff.md, tradeoff.png" % args.work)


def draw(rows, criterion, args, path):
    plt = plotlib.plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    markers = dict(zip(["reference"] + list(KNOBS) + ["combined"], "*ovs^Dp<>hP"))
    knobs = list(dict.fromkeys(r["knob"] for r in rows))
    colours = {k: "C%d" % (i % 10) for i, k in enumerate(knobs)}
    for ax, key, label in [(axes[0], "dp_mean_error", "mean pressure drop"),
                           (axes[1], "bed_height_error", "mean bed height")]:
        for r in rows:
            if r["status"] != "ok" or r["knob"] == "reference":
                continue
            err = max(abs(r[key]), 1e-4)
            # One colour and marker per knob, so that the legend names every point's knob.
            ax.loglog(r["speed_up"], err, markers.get(r["knob"], "x"), color=colours[r["knob"]], label=r["knob"], ms=7)
            text = r["value"].replace("stiffness=", "k×").replace(" ", ", ") if r["knob"] == "combined" else r["value"]
            ax.annotate(text, (r["speed_up"], err), textcoords="offset points", xytext=(4, 3), fontsize=7)
        speed = [r["speed_up"] for r in rows if r["status"] == "ok"]
        ax.set_xlim(min(0.5, 0.7 * min(speed)), max(20.0, 1.5 * max(speed)))
        ax.axhline(criterion, color="r", ls="--", lw=1)
        ax.axvline(10, color="g", ls=":", lw=1)
        ax.set_xlabel("speed-up against the reference")
        ax.set_ylabel("|relative error| in %s" % label)
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(args.title or "Speed against accuracy: %s" % os.path.basename(args.case))
    plotlib.save(fig, path)


if __name__ == "__main__":
    main()
