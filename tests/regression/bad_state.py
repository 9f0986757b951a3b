#!/usr/bin/env python3
"""Bad input never runs, never crashes, never hangs; a state that blows up stops the run.

1. PETSc solver options a user can get wrong (an unknown -..._ksp_type or -..._pc_type, a choice
   PETSc does not know, a value out of range, a solver that cannot work here) and a file HDF5
   cannot read are refused with exactly one "tsunagi: error:" line: no PETSc traceback, no
   HDF5 diagnostics, no bug-report line, a non-zero exit status and no summary.json.
2. A gas grid too large for PETSc's 32-bit indices, or surely too large for this machine's
   memory, is refused with the count and the limit.
3. A signal (SIGSEGV sent to a running case) keeps PETSc's report and ends with the line
   asking for a bug report.
4. Genuine blow-ups, a fixed -dt far above the stability limit with -dt_guard false: the gas
   of the lid-driven cavity (explicit viscous term, -dt 5 s against a CFL limit of 0.03 s) and
   the heat of a frozen bed of particles (explicit conduction, -dt 1e4 s against a limit of
   11 s). Each stops at the first step whose state is not finite, with a message that names
   the quantity, where (the face or particle and its position) and when; the same on 1 and 2
   ranks. The checkpoint it names is the newest in the folder and reads back (h5py), every
   output file reads back, no temporary file is left, and there is no summary.json.
"""
import glob
import os
import re
import signal
import subprocess
import time

import h5py

import common

HERE = os.path.dirname(os.path.abspath(__file__))
CAVITY = os.path.join(HERE, "..", "..", "examples", "cavity.opts")
SMALL_CAVITY = [("-options_file", CAVITY), ("-fluid_grid", "16,16"), ("-max_steps", "2")]

# (name, extra options, phrase the one line must hold)
REFUSED = [
    ("unknown ksp type", [("-fluid_pressure_ksp_type", "foo")],
     "unknown -fluid_pressure_ksp_type 'foo'; the choices are cg, "),
    ("unknown pc type", [("-fluid_pressure_pc_type", "foo")],
     "unknown -fluid_pressure_pc_type 'foo'; the choices are none, jacobi"),
    ("unknown sub pc type", [("-fluid_pressure_pc_type", "bjacobi"), ("-fluid_pressure_sub_pc_type", "foo")],
     "unknown -fluid_pressure_sub_pc_type 'foo'"),
    ("unknown momentum ksp type", [("-fluid_viscous", "implicit"), ("-fluid_momentum_ksp_type", "bar")],
     "unknown -fluid_momentum_ksp_type 'bar'"),
    ("unknown norm type", [("-fluid_pressure_ksp_norm_type", "foo")],
     "unknown -fluid_pressure_ksp_norm_type 'foo'; the choices are none, preconditioned"),
    ("unknown pc side", [("-fluid_pressure_ksp_pc_side", "foo")],
     "unknown -fluid_pressure_ksp_pc_side 'foo'; the choices are left, right, symmetric"),
    ("unknown ordering", [("-fluid_pressure_pc_type", "ilu"), ("-fluid_pressure_pc_factor_mat_ordering_type", "foo")],
     "unknown -fluid_pressure_pc_factor_mat_ordering_type 'foo'"),
    ("unsupported norm and side", [("-fluid_pressure_ksp_type", "cg"), ("-fluid_pressure_ksp_norm_type", "natural"),
                                   ("-fluid_pressure_ksp_pc_side", "right")], "does not support"),
    ("preonly with an initial guess", [("-fluid_pressure_ksp_type", "preonly")], "preonly"),
    ("negative tolerance", [("-fluid_pressure_ksp_rtol", "-1")], "Relative tolerance"),
    ("negative restart", [("-fluid_pressure_ksp_type", "gmres"), ("-fluid_pressure_ksp_gmres_restart", "-3")],
     "Restart must be positive"),
    ("negative fill", [("-fluid_pressure_pc_type", "ilu"), ("-fluid_pressure_pc_factor_levels", "-2")],
     "Levels of fill"),
    ("not a logical", [("-fluid_pressure_ksp_initial_guess_nonzero", "maybe")], "maybe"),
    ("grid beyond 32-bit indices", [("-fluid_grid", "30000,30000")],
     "-fluid_grid 30000,30000 has 9e+08 cells: too many for this PETSc"),
    ("grid beyond the memory", [("-fluid_grid", "20000,20000")],
     "-fluid_grid 20000,20000 has 4e+08 cells, which take at least"),
]

FROZEN_BED = [
    ("-particles", None), ("-heat", None), ("-dem_domain", "0,0,0,0.01,0.01,0.01"), ("-dem_source", "lattice"),
    ("-dem_lattice_gap", "0"), ("-dem_size_parameters", "0.001"), ("-dem_source_region", "0,0,0,0.01,0.004,0.01"),
    ("-dem_density", "2500"), ("-dem_young", "1e7"), ("-dem_poisson", "0.3"), ("-dem_conductivity", "1000"),
    ("-dem_heat_capacity", "0.84"), ("-dem_initial_temperature", "300+1e6*x*x*z"),
    ("-dem_freeze_mechanics_at", "0"), ("-dem_frozen_conduction", "explicit"), ("-gravity", "0,0,0"),
    ("-dt", "1e4"), ("-dt_guard", "false"), ("-end_time", "1e7"), ("-output_every", "4e5"),
    ("-checkpoint_every_steps", "30")]
CAVITY_BLOWUP = [("-options_file", CAVITY), ("-fluid_grid", "16,16"), ("-fluid_viscous", "explicit"), ("-dt", "5"),
                 ("-dt_guard", "false"), ("-end_time", "100"), ("-output_every", "5"),
                 ("-checkpoint_every_steps", "2")]
STOPPED = re.compile(r"tsunagi: error: (the .+?) became (NaN|[+-]inf) (at (?:face|cell|particle) .*?) at t=(\S+) s, "
                     r"step (\d+); the last complete checkpoint is (\S+), and")


def error_lines(output):
    return [line for line in output.splitlines() if "tsunagi: error:" in line]


def check_one_line(checks, name, status, output, phrase, run_dir):
    lines = error_lines(output)
    ok = (status != 0 and len(lines) == 1 and phrase in lines[0] and "PETSC ERROR" not in output
          and "HDF5-DIAG" not in output and "internal error" not in output
          and not os.path.exists(os.path.join(run_dir, "summary.json")))
    if not ok:
        print("  %s: status %d, output:\n%s" % (name, status, output[-3000:]))
    checks.at_least(name + ": one line, no traceback", 1 if ok else 0, 1)


def refused_cases(args, checks):
    for name, extra, phrase in REFUSED:
        label = re.sub(r"\W+", "_", name)
        status, output = common.run_tsunagi_refused(args.tsunagi, args.work, label, SMALL_CAVITY + extra, timeout=120)
        check_one_line(checks, name, status, output, phrase, os.path.join(args.work, label))
    # A -restart file that is not HDF5: HDF5's own diagnostics must not reach the user.
    notes = os.path.join(args.work, "notes.h5")
    with open(notes, "w") as f:
        f.write("not a checkpoint\n")
    status, output = common.run_tsunagi_refused(args.tsunagi, args.work, "restart_not_hdf5",
                                                SMALL_CAVITY + [("-restart", notes)], timeout=120)
    check_one_line(checks, "restart from a file that is not HDF5", status, output, "",
                   os.path.join(args.work, "restart_not_hdf5"))


def signal_case(args, checks):
    """A crash keeps PETSc's report and asks for a bug report."""
    run_dir, command = common._prepare_run(args.tsunagi, args.work, "signal",
                                           [("-options_file", CAVITY), ("-fluid_grid", "64,64")], None)
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Wait until the run is in its time loop (monitor.csv exists), then crash it.
    deadline = time.monotonic() + 60
    while not os.path.exists(os.path.join(run_dir, "monitor.csv")) and time.monotonic() < deadline:
        time.sleep(0.05)
    process.send_signal(signal.SIGSEGV)
    output, _ = process.communicate(timeout=60)
    ok = "Caught signal number 11 SEGV" in output and "tsunagi: internal error" in output
    if not ok:
        print("  signal: output:\n%s" % output[-3000:])
    checks.at_least("SIGSEGV: PETSc's report and the bug-report line", 1 if ok else 0, 1)


def readable(path):
    try:
        with h5py.File(path, "r") as f:
            f.visit(lambda name: None)
        return True
    except OSError:
        return False


def blowup_case(args, checks, name, options, quantity, kind):
    """The run stops with the message; the same on 1 and 2 ranks. Returns nothing."""
    found = []
    for ranks in (1, 2):
        label = "%s_np%d" % (name, ranks)
        status, output = common.run_tsunagi_refused(args.tsunagi, args.work, label, options, timeout=120,
                                                    ranks=ranks)
        run_dir = os.path.join(args.work, label)
        match = STOPPED.search(output)
        lines = error_lines(output)
        if not (match and len(lines) == 1 and status != 0 and "PETSC ERROR" not in output):
            print("  %s: status %d, output:\n%s" % (label, status, output[-3000:]))
            checks.at_least(label + ": stopped with the message", 0, 1)
            continue
        print("  %s: %s" % (label, lines[0][len("tsunagi: error: "):][:160]))
        checks.at_least(label + ": names " + quantity, 1 if match.group(1).startswith(quantity) else 0, 1)
        checks.at_least(label + ": names the " + kind, 1 if match.group(3).startswith("at " + kind) else 0, 1)
        checkpoint = match.group(6)
        newest = sorted(glob.glob(os.path.join(run_dir, "checkpoint_*.h5")))[-1:]
        checks.at_least(label + ": the named checkpoint is the newest and reads back",
                        1 if newest == [checkpoint] and readable(checkpoint) else 0, 1)
        outputs = glob.glob(os.path.join(run_dir, "*.h5"))
        checks.at_least(label + ": every output file reads back", sum(map(readable, outputs)), len(outputs))
        left = glob.glob(os.path.join(run_dir, "*.tmp")) + glob.glob(os.path.join(run_dir, "summary.json"))
        checks.less(label + ": temporary files and summary.json left", len(left), 1)
        found.append(match.group(1, 2, 3, 4, 5))
    if len(found) == 2:
        same = found[0] == found[1]
        if not same:
            print("  %s: 1 rank %s, 2 ranks %s" % (name, found[0], found[1]))
        checks.at_least(name + ": same quantity, value, place, time and step on 1 and 2 ranks", 1 if same else 0, 1)


def main():
    args = common.parse_arguments(__doc__)
    started = time.monotonic()
    checks = common.Checks()
    refused_cases(args, checks)
    signal_case(args, checks)
    blowup_case(args, checks, "gas_blowup", CAVITY_BLOWUP, "the gas velocity", "face")
    blowup_case(args, checks, "heat_blowup", FROZEN_BED, "the particle temperature", "particle")
    return checks.finish("Bad input and a state that is not finite", started)


if __name__ == "__main__":
    common.main_wrapper(main)
