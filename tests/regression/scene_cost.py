#!/usr/bin/env python3
"""Memory per particle and per cell in summary.json, and the trade-off tool on a short bed.

1. Memory (summary.json "memory", core/memory.h). A particle-only pour of frictional spheres
   (d = 2 mm, random at solid fraction 0.3) at two sizes, N and 4 N, 200 steps each:
   - the particle data grows with N: its marginal bytes per particle from N to 4 N agree with
     the 4 N figure within 10 %, and what does not grow (the batched kernel's 144 kB block,
     scratch) is below 0.5 MB; the figure lies between 340 B and 4 kB (the working set's
     position, velocity, spin, force, torque, radius, mass, id and species, 152 B, and the
     force loop's records, 192 B, are always held: a report of less is wrong, of much more
     a leak);
   - the heap increase of the whole run, from N to 4 N, grows by the particle data's
     bytes within 10 % (measured 2 %; leaving the neighbour list out of the count, 15 % of
     it, fails this): the accounted containers are what a particle costs;
   - a gas-only cavity at 128^2 and 256^2 cells: bytes per cell agree within 25 % (PETSc's
     Vecs, the pressure matrix and hypre's hierarchy scale with the cells; what does not,
     about 2 MB of DMs and solver set-up, is in the per-cell figure too, 3 kB a cell at
     32^2 against 1.3 kB at 64^2: the figure is for beds of some size).
2. -heat false costs nothing in memory: the jet bed of examples/tsuji1993_jet.opts for
   0.01 s plain and with -heat false has the same particle bytes exactly and heap
   increase within 1 %; with -heat the particles carry one more field (their temperature).
3. tools/tradeoff.py on the same bed (0.04 s, window from 0.02 s): a knob that sets an
   option to the value it already has (-fluid_pressure_ksp_rtol at its resolved default)
   reproduces the reference exactly (every error 0: the runs are deterministic, so any
   difference is the tool's); a stiffness knob of 0.5 changes the pressure drop; the table,
   CSV and plot are written, and a refused run is reported as a row, not a crash.
4. tools/tradeoff_replicas.py on a tradeoff.csv of known rows: the reference's packings
   (the reference and knob seed), a knob with its seed=N combination and a combination
   with seeds in another order are each one setting; means, standard errors over the
   packings (s/sqrt(n)), differences from the reference's mean and the 5 % verdict equal
   the values worked out by hand (to 1e-12), a failed row is left out, and the table and
   plot are written.
5. tools/tradeoff_windows.py on the reference run of 3: its bed height over two windows
   equals the mean over the window's particle outputs of the 95th percentile of the
   centres' heights plus the mean radius, computed here from the files (within half a unit
   of the 4th decimal the tool prints).
6. tools/tradeoff.py --checkpoint-every: a sweep killed during its reference and run again
   resumes the reference from its newest checkpoint, with the uninterrupted result (monitor.csv
   byte for byte) and the CPU time of both parts (resumed_sweep).
7. tools/tradeoff.py --start-from: a sweep from the uninterrupted reference's checkpoint at
   0.03 s (its runs checkpointing every 0.004 s), killed during its reference and run again, resumes
   that reference from its own newest checkpoint, not from the common start; its monitor.csv
   from 0.03 s to 0.04 s (it runs on to 0.06 s) is the uninterrupted reference's, byte for byte
   (but for the step that lands on 0.04 s, the end there, an output time here), and its CPU time is the
   runs' own after the common start, without what that checkpoint carries; a knob at its
   reference value has errors of 0; the grid knob, which cannot act from a checkpoint, is
   refused up front (started_sweep).
"""
import csv
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EXAMPLE = os.path.join(ROOT, "examples", "tsuji1993_jet.opts")
TRADEOFF = os.path.join(ROOT, "tools", "tradeoff.py")
REPLICAS = os.path.join(ROOT, "tools", "tradeoff_replicas.py")
WINDOWS = os.path.join(ROOT, "tools", "tradeoff_windows.py")


def summary(run):
    with open(os.path.join(run, "summary.json")) as f:
        return json.load(f)


def memory(run):
    return summary(run)["memory"]


def pour(args, name, height):
    return common.run_tsunagi(args.tsunagi, args.work, name, [
        ("-particles", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
        ("-dem_domain", common.csv_list([0, 0, 0, 0.03, height, 0.03])), ("-dem_size_parameters", "0.002"),
        ("-dem_young", "5e6"), ("-dem_poisson", "0.45"), ("-dem_restitution", "0.9"), ("-dem_friction", "0.3"),
        ("-max_steps", "200"), ("-end_time", "1"), ("-output_every", "1"), ("-monitor_every", "1e-4")])


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    # 1. Particles at two sizes.
    pours = [summary(pour(args, name, height)) for name, height in (("pour_small", 0.025), ("pour_large", 0.1))]
    (small, n_small), (large, n_large) = [(s["memory"], s["particles"]["count"]) for s in pours]
    print("  pour: %d particles %.0f B each (heap +%.2f MB), %d particles %.0f B each (heap +%.2f MB)" % (
        n_small, small["bytes_per_particle"], small["heap_increase_bytes"] / 1e6, n_large,
        large["bytes_per_particle"], large["heap_increase_bytes"] / 1e6))
    total_small, total_large = small["bytes_per_particle"] * n_small, large["bytes_per_particle"] * n_large
    marginal = (total_large - total_small) / (n_large - n_small)
    print("  pour: marginal %.0f B a particle, fixed part %.0f kB" % (marginal, (total_small - marginal * n_small) / 1e3))
    checks.less("bytes per particle at 4 N against the marginal bytes from N to 4 N: relative difference",
                abs(large["bytes_per_particle"] / marginal - 1), 0.10)
    checks.less("the particle data's fixed part (not growing with N)", (total_small - marginal * n_small) / 1e6, 0.5,
                " MB")
    checks.at_least("bytes per particle (at least the working set and the force records)", large["bytes_per_particle"],
                    340, "B")
    checks.less("bytes per particle (no more than 4 kB)", large["bytes_per_particle"], 4000, "B")
    grown_heap = large["heap_increase_bytes"] - small["heap_increase_bytes"]
    grown_particles = large["particle_bytes"] - small["particle_bytes"]
    checks.less("heap growth N -> 4 N against the particle data's growth: relative difference",
                abs(grown_heap / grown_particles - 1), 0.10)
    # 1b. Gas at two sizes.
    cells = {}
    for n in (128, 256):
        run = common.run_tsunagi(args.tsunagi, args.work, "cavity_%d" % n, [
            ("-fluid_grid", "%d,%d" % (n, n)), ("-fluid_bc_yhi", "moving"), ("-fluid_bc_yhi_velocity", "1,0,0"),
            ("-fluid_viscosity", "0.01"), ("-max_steps", "5"), ("-end_time", "1"), ("-output_every", "1")])
        cells[n] = memory(run)
        print("  cavity %d^2: %.0f B per cell" % (n, cells[n]["bytes_per_cell"]))
    checks.less("bytes per cell, 128^2 and 256^2: relative difference",
                abs(cells[256]["bytes_per_cell"] / cells[128]["bytes_per_cell"] - 1), 0.25)
    # 2. The jet bed plain, -heat false, -heat.
    jet = {}
    for label, extra in (("plain", []), ("heat_off", [("-heat", "false")]), ("heat_on", [("-heat", None)])):
        run = common.run_tsunagi(args.tsunagi, args.work, "jet_" + label, [("-options_file", EXAMPLE)] + extra + [
            ("-end_time", "0.01"), ("-output_every", "0.01")])
        jet[label] = memory(run)
        print("  jet bed %s: %.0f B per particle, %.0f B per cell, heap +%.2f MB" % (
            label, jet[label]["bytes_per_particle"], jet[label]["bytes_per_cell"],
            jet[label]["heap_increase_bytes"] / 1e6))
    checks.less("-heat false: particle bytes against plain, relative difference",
                abs(jet["heat_off"]["particle_bytes"] / jet["plain"]["particle_bytes"] - 1), 1e-12)
    checks.less("-heat false: heap increase against plain, relative difference",
                abs(jet["heat_off"]["heap_increase_bytes"] / jet["plain"]["heap_increase_bytes"] - 1), 0.01)
    checks.at_least("-heat: particle bytes grow (the temperature field), bytes per particle",
                    jet["heat_on"]["bytes_per_particle"] - jet["plain"]["bytes_per_particle"], 8, "B")
    # 3. tools/tradeoff.py.
    rtol = "1e-08"  # the pressure solver's default (fluid/pressure.cpp), given explicitly
    work = os.path.join(args.work, "tradeoff")
    command = [sys.executable, TRADEOFF, EXAMPLE, "--work", work, "--end-time", "0.04", "--average-from", "0.02",
               "--option", "-output_every 0.004", "--option", "-monitor_every 0.001", "--tsunagi", args.tsunagi,
               "--knob=-fluid_pressure_ksp_rtol=%s" % rtol, "--knob", "stiffness=0.5",
               "--knob=-dem_dt_fraction=0.5"]
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print("\n".join("    " + line for line in result.stdout.splitlines()[-8:]))
    checks.less("tradeoff.py exit status", result.returncode, 0.5)
    rows = {}
    if result.returncode == 0:
        with open(os.path.join(work, "tradeoff.csv"), newline="") as f:
            for row in csv.DictReader(f):
                rows[row["knob"] + "=" + row["value"]] = row
    same = rows.get("-fluid_pressure_ksp_rtol=" + rtol)
    soft = rows.get("stiffness=0.5")
    refused = rows.get("-dem_dt_fraction=0.5")
    keys = ["dp_mean_error", "dp_std_error", "bed_height_error", "dp_frequency_error", "profile1_error",
            "profile2_error"]
    checks.less("knob at the reference's own value: largest |error|",
                max(abs(float(same[k])) for k in keys) if same else 1.0, 1e-14)
    checks.at_least("stiffness 0.5: |mean pressure drop error|", abs(float(soft["dp_mean_error"])) if soft else 0.0,
                    1e-6)
    checks.less("a refused setting (-dem_dt_fraction 0.5 > 0.2) is a row marked failed",
                0.0 if refused and refused["status"].startswith("failed") else 1.0, 0.5)
    done = [r for r in rows.values() if r["status"] == "ok"]
    checks.less("tradeoff.csv says what set the steps (step_set_by, gas and DEM) in every completed row",
                0.0 if done and all("DEM: " in r.get("step_set_by", "") for r in done) else 1.0, 0.5)
    reference_summary = os.path.join(work, "reference", "summary.json")
    if os.path.isfile(reference_summary):
        with open(reference_summary) as f:
            reference_run = json.load(f)
        checks.less("summary.json: the steps per limit that set them add up to the steps (difference)",
                    abs(sum(reference_run.get("time_step_limits", {}).values()) - reference_run["steps"]), 0.5)
        coupled = reference_run["coupled"]
        checks.less("summary.json: the DEM steps per limit add up to the DEM steps (difference)",
                    abs(sum(coupled.get("dem_step_limits", {}).values()) - coupled["dem_steps"]), 0.5)
    checks.less("tradeoff.png and tradeoff.md written",
                0.0 if all(os.path.isfile(os.path.join(work, n)) for n in ("tradeoff.png", "tradeoff.md")) else 1.0,
                0.5)
    # Again with the reference's end time changed: the completed runs of the first command
    # are kept aside (reference.1, ...), not overwritten.
    if result.returncode == 0:
        again = [c if c != "0.04" else "0.03" for c in command]
        subprocess.run(again, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
        checks.less("tradeoff.py, another command: the first reference kept as reference.1 (0 = kept)",
                    0.0 if os.path.isfile(os.path.join(work, "reference.1", "summary.json")) else 1.0, 0.5)
    # 4. tools/tradeoff_replicas.py on known rows (dp, height, CPU).
    work = os.path.join(args.work, "replicas")
    os.makedirs(work, exist_ok=True)
    known = [("reference", "", "ok", 500, 0.060, 1000), ("seed", "2", "ok", 520, 0.064, 1200),
             ("coarse_grain", "2", "ok", 530, 0.058, 100), ("combined", "coarse_grain=2 seed=2", "ok", 540, 0.060, 140),
             ("combined", "seed=3 cfl=0.9 coarse_grain=2", "ok", 400, 0.050, 50),
             ("combined", "coarse_grain=2 cfl=0.9", "ok", 420, 0.052, 70),
             ("stiffness", "0.1", "failed (exit 1): refused", 0, 0, 1)]
    fields = ["knob", "value", "status", "dp_mean", "dp_std", "bed_height", "cpu_time_s"]
    with open(os.path.join(work, "tradeoff.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(fields)
        for knob, value, status, dp, height, cpu in known:
            writer.writerow([knob, value, status, dp, 0.1 * dp, height, cpu])
    result = subprocess.run([sys.executable, REPLICAS, work], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    checks.less("tradeoff_replicas.py exit status", result.returncode, 0.5)
    table = {}
    if result.returncode == 0:
        with open(os.path.join(work, "replicas.csv"), newline="") as f:
            table = {row["setting"]: row for row in csv.DictReader(f)}
    # By hand: reference dp 510 +- 10 (s = 14.14, n = 2), height 0.062 +- 0.002, CPU 1100;
    # coarse_grain=2: dp 535 +- 5, height 0.059 +- 0.001, CPU 120; with cfl=0.9: dp 410,
    # height 0.051, CPU 60.
    expected = {
        "reference": {"packings": 2, "dp_mean": 510, "dp_mean_se": 10, "bed_height": 0.062, "speed_up": 1},
        "coarse_grain=2": {"packings": 2, "dp_mean": 535, "dp_mean_se": 5, "bed_height_se": 0.001,
                           "dp_mean_difference": 535 / 510 - 1, "dp_mean_difference_se": (125 ** 0.5) / 510,
                           "bed_height_difference": 0.059 / 0.062 - 1, "speed_up": 1100 / 120},
        "cfl=0.9 coarse_grain=2": {"packings": 2, "dp_mean": 410, "bed_height_difference": 0.051 / 0.062 - 1,
                                   "speed_up": 1100 / 60}}
    worst = 0.0 if set(table) == set(expected) else 1.0
    for setting, values in expected.items():
        for key, value in values.items():
            got = float(table[setting][key]) if setting in table else float("nan")
            worst = max(worst, abs(got - value) / abs(value)) if got == got else 1.0
    print("    replicas: settings %s, worst relative difference %.3g" % (sorted(table), worst))
    checks.less("tradeoff_replicas.py: settings, means, errors, differences and speed-ups against the hand values",
                worst, 1e-12)
    checks.less("tradeoff_replicas.py: replicas.md and replicas.png written (0 = both)",
                0.0 if all(os.path.isfile(os.path.join(work, n)) for n in ("replicas.md", "replicas.png")) else 1.0, 0.5)
    verdicts = {k: table[k]["within"] for k in table}
    checks.less("tradeoff_replicas.py: coarse_grain=2 within 5 % (+4.9 %, -4.8 %), cfl=0.9 with it not (0 = right)",
                0.0 if verdicts.get("coarse_grain=2") == "True" and verdicts.get("cfl=0.9 coarse_grain=2") == "False"
                else 1.0, 0.5)
    # 5. tools/tradeoff_windows.py against the particle files read here.
    reference = os.path.join(args.work, "tradeoff", "reference")
    result = subprocess.run([sys.executable, WINDOWS, reference, "--windows", "0-0.012,0.012-0.03"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    checks.less("tradeoff_windows.py exit status", result.returncode, 0.5)
    printed = result.stdout.splitlines()[-1].split()[1:] if result.returncode == 0 else []
    print("    windows: %s" % " ".join(printed))
    bottom = 0.0  # the example's box starts at the origin
    series = []
    for name in sorted(n for n in os.listdir(reference) if n.startswith("particles_") and n.endswith(".h5")):
        with h5py.File(os.path.join(reference, name), "r") as f:
            y, r = np.array(f["position"])[:, 1], np.array(f["radius"])
            series.append((float(np.ravel(f.attrs["time"])[0]), np.percentile(y, 95) + r.mean() - bottom))
    series = np.array(series)
    worst = 0.0 if len(printed) == 2 else 1.0
    for (a, b), text in zip([(0, 0.012), (0.012, 0.03)], printed):
        inside = (series[:, 0] >= a - 1e-9) & (series[:, 0] <= b + 1e-9)
        # The tool prints 4 decimals: compare at that precision (half a unit of the last).
        worst = max(worst, abs(float(text) - series[inside, 1].mean()) / 0.5e-4)
    checks.less("tradeoff_windows.py: window means against the files, in half units of the printed 4th decimal",
                worst, 1.0)
    resumed_sweep(args, checks)
    return checks.finish("Scene cost and trade-off tool", started)


def kill_after_first_checkpoint(command, reference):
    """Runs the sweep `command` and kills it (SIGKILL to its whole process group) once its
    reference folder holds a checkpoint: (whether it was stopped before the reference
    finished, the CPU seconds its newest checkpoint says were spent to reach it)."""
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.time() + 300
    while process.poll() is None and time.time() < deadline and not glob.glob(
            os.path.join(reference, "checkpoint_*.h5")):
        time.sleep(0.05)
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    stopped_early = not os.path.isfile(os.path.join(reference, "tradeoff_command.txt"))
    newest = sorted(glob.glob(os.path.join(reference, "checkpoint_*.h5")))
    spent = 0.0
    if newest:
        with h5py.File(newest[-1], "r") as f:
            spent = float(np.ravel(f["run/cost"])[1])
    return stopped_early, spent


def resumed_sweep(args, checks):
    """6. tools/tradeoff.py --checkpoint-every: a sweep killed during its reference (SIGKILL
    to the whole process group, after the reference's first checkpoint) and run again with
    the same command resumes the reference from its newest checkpoint; the result is the
    uninterrupted sweep's, byte for byte in monitor.csv, and its CPU time is the part after
    the restart plus what the checkpoint says was spent to reach it."""
    base = [sys.executable, TRADEOFF, EXAMPLE, "--end-time", "0.04", "--average-from", "0.02", "--option",
            "-output_every 0.004", "--option", "-monitor_every 0.001", "--tsunagi", args.tsunagi,
            "--checkpoint-every", "0.01"]
    straight = os.path.join(args.work, "tradeoff_straight")
    killed = os.path.join(args.work, "tradeoff_killed")
    for folder in (straight, killed):  # a sweep complete from an earlier test run would not be run again
        shutil.rmtree(folder, ignore_errors=True)
    result = subprocess.run(base + ["--work", straight], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    checks.less("tradeoff.py --checkpoint-every, uninterrupted: exit status", result.returncode, 0.5)
    reference = os.path.join(killed, "reference")
    stopped_early, spent = kill_after_first_checkpoint(base + ["--work", killed], reference)
    checks.less("the sweep was killed before its reference finished (0 = it was)", 0.0 if stopped_early else 1.0, 0.5)
    result = subprocess.run(base + ["--work", killed], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print("\n".join("    " + line for line in result.stdout.splitlines()[:3]))
    checks.less("tradeoff.py run again: exit status", result.returncode, 0.5)
    checks.less("the reference resumed from its newest checkpoint (0 = it says so)",
                0.0 if "resumed from its newest checkpoint" in result.stdout else 1.0, 0.5)
    same = os.path.isfile(os.path.join(reference, "monitor.csv")) and open(
        os.path.join(reference, "monitor.csv"), "rb").read() == open(
            os.path.join(straight, "reference", "monitor.csv"), "rb").read()
    checks.less("resumed reference's monitor.csv against the uninterrupted one's (0 = identical)",
                0.0 if same else 1.0, 0.5)
    if os.path.isfile(os.path.join(reference, "tradeoff_cpu_s.txt")):
        cpu = float(open(os.path.join(reference, "tradeoff_cpu_s.txt")).read())
        own = summary(reference)["cpu_time_s"]
        print("    resumed reference: %.3f CPU s in all, %.3f at the checkpoint, %.3f after it" % (cpu, spent, own))
        # The operating system's count of the part after the restart is its own count plus
        # the process's start and exit (well below a second here).
        checks.at_least("resumed reference: CPU time - the checkpoint's - its last part's own, not below 0 (s)",
                        cpu - spent - own, -1e-6)
        checks.less("resumed reference: CPU time - the checkpoint's - its last part's own, below 2 (s)",
                    cpu - spent - own, 2.0)
        checks.at_least("the checkpoint's CPU seconds (s)", spent, 1e-3)
    started_sweep(args, checks, base, straight)


def monitor_rows_between(path, start, end):
    """The lines of monitor.csv after the header whose time is in (start, end]."""
    with open(path) as f:
        return [line for line in f.read().splitlines()[1:] if start + 1e-12 < float(line.split(",")[0]) <= end + 1e-12]


def started_sweep(args, checks, base, straight):
    """7. tools/tradeoff.py --start-from, killed and resumed (see the module's docstring)."""
    checkpoints = sorted(glob.glob(os.path.join(straight, "reference", "checkpoint_*.h5")))
    if len(checkpoints) < 2:
        checks.less("the uninterrupted reference kept two checkpoints (0 = it did)", 1.0, 0.5)
        return
    start = checkpoints[0]  # of the two kept (-checkpoint_keep 2), the earlier: about 0.03 s
    with h5py.File(start, "r") as f:
        start_time = float(np.ravel(f["run/loop"])[1])
        carried = float(np.ravel(f["run/cost"])[1])
    work = os.path.join(args.work, "tradeoff_started")
    shutil.rmtree(work, ignore_errors=True)
    rtol = "1e-08"  # the pressure solver's default, as in 3.
    # Its runs checkpoint every 0.004 s (the uninterrupted one's every 0.01), so that the
    # kill comes soon after the common start, and end at 0.06 s, so that the window
    # (from 0.004 s after the start) holds enough monitor rows; up to 0.04 s they are the
    # uninterrupted reference's.
    changed = {"0.02": repr(start_time + 0.004), "0.01": "0.004", "0.04": "0.06"}
    command = [changed.get(c, c) for c in base] + [
        "--work", work, "--start-from", start, "--knob=-fluid_pressure_ksp_rtol=%s" % rtol]
    refused = subprocess.run(command + ["--knob", "grid=0.5"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
    checks.less("--start-from with the grid knob: refused before any run (0 = exit status 1 with the reason, "
                "no run folder)", 0.0 if refused.returncode == 1 and "cannot act from a checkpoint" in refused.stdout
                and not os.path.isdir(work) else 1.0, 0.5)
    reference = os.path.join(work, "reference")
    stopped_early, spent = kill_after_first_checkpoint(command, reference)
    checks.less("the started sweep was killed before its reference finished (0 = it was)",
                0.0 if stopped_early else 1.0, 0.5)
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print("\n".join("    " + line for line in result.stdout.splitlines()[:3]))
    checks.less("tradeoff.py --start-from run again: exit status", result.returncode, 0.5)
    checks.less("the started reference resumed from its own newest checkpoint (0 = it says so)",
                0.0 if "resumed from its newest checkpoint" in result.stdout else 1.0, 0.5)
    restarted = summary(reference).get("restarted_from", "") if os.path.isfile(
        os.path.join(reference, "summary.json")) else ""
    checks.less("its last part restarted from its own checkpoint, not the common start (0 = it did)",
                0.0 if os.path.dirname(os.path.abspath(restarted)) == os.path.abspath(reference) else 1.0, 0.5)
    # Up to the step before 0.04 s: that step is cut to land on the end time in the
    # uninterrupted run and on an output time (0.036 + 0.004, which rounds otherwise) here.
    mine = monitor_rows_between(os.path.join(reference, "monitor.csv"), start_time, 0.0399) if restarted else []
    theirs = monitor_rows_between(os.path.join(straight, "reference", "monitor.csv"), start_time, 0.0399)
    print("    started reference: %d monitor rows from t = %.4f s to 0.0399 s, the uninterrupted run %d" %
          (len(mine), start_time, len(theirs)))
    checks.less("started reference's monitor.csv after the common start against the uninterrupted one's "
                "(0 = identical)", 0.0 if mine == theirs and len(mine) > 5 else 1.0, 0.5)
    if os.path.isfile(os.path.join(reference, "tradeoff_cpu_s.txt")):
        cpu = float(open(os.path.join(reference, "tradeoff_cpu_s.txt")).read())
        last = summary(reference)["cpu_time_s"]
        print("    started reference: %.3f CPU s counted; at the common start %.3f, at its own checkpoint %.3f, "
              "its last part %.3f" % (cpu, carried, spent, last))
        # Counted: its first part up to its own checkpoint (that checkpoint's cost less the
        # common start's) and its last part, each with its process's start and exit
        # (measured 0.015 s).
        checks.at_least("started reference: CPU counted - its parts' own, not below 0 (s)",
                        cpu - (spent - carried) - last, -1e-6)
        # Below what the common start carries (1.3 s), so that counting it too fails.
        checks.less("started reference: CPU counted - its parts' own, below 0.5 (s)", cpu - (spent - carried) - last,
                    0.5)
    rows = {}
    if result.returncode == 0:
        with open(os.path.join(work, "tradeoff.csv"), newline="") as f:
            rows = {row["knob"]: row for row in csv.DictReader(f)}
    same = rows.get("-fluid_pressure_ksp_rtol")
    keys = ["dp_mean_error", "dp_std_error", "bed_height_error", "profile1_error", "profile2_error"]
    checks.less("--start-from: knob at the reference's own value, largest |error|",
                max(abs(float(same[k])) for k in keys) if same else 1.0, 1e-14)


if __name__ == "__main__":
    common.main_wrapper(main)
