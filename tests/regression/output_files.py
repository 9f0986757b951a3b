#!/usr/bin/env python3
"""The output folder is what it claims to be.

- Every HDF5 dataset the XDMF index refers to exists with the shape the index states, the
  mesh dimensions are the cell counts + 1, and each time in the index equals the `time`
  attribute of its file (2D and 3D runs).
- monitor.csv has one row per output time; summary.json says completed.
- case.opts is the fully resolved case: running it again reproduces monitor.csv exactly (a
  gas scene, and a particle scene with an option that is off unless given).
- `tsunagi -help` lists the options with defaults and units and exits 0 without running.
"""
import os
import subprocess
import time

import numpy as np

import common


def check_xdmf(run_dir, cells, checks, label):
    problems = common.xdmf_problems(run_dir, "fields.xmf")
    times = []
    for t, grids in common.xdmf_times(os.path.join(run_dir, "fields.xmf")):
        times.append(t)
        topology = [int(v) for v in grids[0].find("Topology").get("Dimensions").split()]
        if topology != [c + 1 for c in reversed(cells)]:
            problems.append("topology %s for cells %s" % (topology, cells))
    for p in problems:
        print("  %s: %s" % (label, p))
    checks.less("%s: XDMF/HDF5 mismatches" % label, len(problems), 0.5)
    monitor = common.read_csv(os.path.join(run_dir, "monitor.csv"))
    checks.less("%s: output times vs monitor rows differ" % label,
                float(np.max(np.abs(np.array(times) - monitor["time"]))) if len(times) == len(monitor["time"]) else 1.0,
                1e-12)
    return times


def main():
    args = common.parse_arguments(__doc__)
    started = time.monotonic()
    checks = common.Checks()

    run2d = common.run_tsunagi(args.tsunagi, args.work, "cavity2d", [
        ("-fluid_grid", "24,16"), ("-fluid_extent", "1.5,1"), ("-fluid_density", "1"),
        ("-fluid_viscosity", "0.01"), ("-fluid_bc_yhi", "moving"), ("-fluid_bc_yhi_velocity", "1,0,0"),
        ("-end_time", "0.5"), ("-output_every", "0.125"),
        ("-probe_line", "mid,0.75,0,0,0.75,1,0,11")])
    times = check_xdmf(run2d, (24, 16), checks, "2D")
    checks.less("2D: number of outputs - 5", abs(len(times) - 5), 0.5)

    run3d = common.run_tsunagi(args.tsunagi, args.work, "duct3d", [
        ("-fluid_grid", "6,5,4"), ("-fluid_extent", "1,1,1"), ("-fluid_density", "1"),
        ("-fluid_viscosity", "0.1"), ("-fluid_bc_xlo", "inlet"), ("-fluid_bc_xlo_velocity", "1,0,0"),
        ("-fluid_bc_xhi", "outlet"), ("-end_time", "0.2"), ("-output_every", "0.1")])
    check_xdmf(run3d, (6, 5, 4), checks, "3D")

    # The resolved case reproduces the run.
    again = common.run_tsunagi(args.tsunagi, args.work, "cavity2d_again",
                               [("-options_file", os.path.join(run2d, "case.opts"))])
    first = open(os.path.join(run2d, "monitor.csv")).read()
    second = open(os.path.join(again, "monitor.csv")).read()
    checks.less("re-run of case.opts: monitor.csv differs", 0 if first == second else 1, 0.5)
    probe_first = open(os.path.join(run2d, "probe_mid.csv")).read()
    probe_second = open(os.path.join(again, "probe_mid.csv")).read()
    checks.less("re-run of case.opts: probe differs", 0 if probe_first == probe_second else 1, 0.5)

    # An option whose absence means "off" is echoed as not set: re-running a particle scene's
    # case.opts leaves the walls without a temperature (a default echoed as a value would
    # make them conduct and cool the hot particles on the floor).
    hot = common.run_tsunagi(args.tsunagi, args.work, "hot_particles", [
        ("-particles", None), ("-heat", None), ("-dem_domain", "0,0,0,0.02,0.02,0.02"),
        ("-dem_initial_temperature", "350"), ("-end_time", "0.2"), ("-output_every", "0.1")])
    hot_again = common.run_tsunagi(args.tsunagi, args.work, "hot_particles_again",
                                   [("-options_file", os.path.join(hot, "case.opts"))])
    first = open(os.path.join(hot, "monitor.csv")).read()
    second = open(os.path.join(hot_again, "monitor.csv")).read()
    checks.less("re-run of a particle scene's case.opts: monitor.csv differs", 0 if first == second else 1, 0.5)
    # Two options of which one is given (the liquid of the bridges): the other stays not set.
    wet = common.run_tsunagi(args.tsunagi, args.work, "wet_particles", [
        ("-particles", None), ("-dem_domain", "0,0,0,0.02,0.02,0.02"), ("-dem_cohesion", "liquid_bridge"),
        ("-dem_bridge_volume", "1e-12"), ("-end_time", "0.05"), ("-output_every", "0.05")])
    wet_again = common.run_tsunagi(args.tsunagi, args.work, "wet_particles_again",
                                   [("-options_file", os.path.join(wet, "case.opts"))])
    same = open(os.path.join(wet, "monitor.csv")).read() == open(os.path.join(wet_again, "monitor.csv")).read()
    checks.less("re-run of a liquid-bridge scene's case.opts: monitor.csv differs", 0 if same else 1, 0.5)

    # PETSc's YAML options files work, nested prefixes included, and -log_view shows the
    # solver's stages.
    yaml_path = os.path.join(args.work, "case.yaml")
    with open(yaml_path, "w") as f:
        f.write("fluid_grid: 16,12\nfluid_density: 1\nfluid_viscosity: 0.01\n"
                "fluid_bc_yhi: moving\nfluid_bc_yhi_velocity: 1,0,0\nend_time: 0.2\n"
                "fluid:\n  pressure:\n    ksp_type: cg\n")
    yaml_dir = os.path.join(args.work, "yaml")
    result = subprocess.run([args.tsunagi, "-options_file_yaml", yaml_path, "-output_dir", yaml_dir,
                             "-quiet", "-log_view"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, timeout=60)
    resolved = open(os.path.join(yaml_dir, "case.opts")).read() if result.returncode == 0 else ""
    checks.less("YAML case: exit status", result.returncode, 0.5)
    checks.less("YAML case: values and nested solver option in case.opts (0 = yes)",
                0 if ("-fluid_grid 16,12" in resolved and "-fluid_pressure_ksp_type cg" in resolved) else 1, 0.5)
    stages = all(name in result.stdout for name in ("Fluid advection", "Fluid diffusion", "Fluid pressure", "Fluid step"))
    checks.less("-log_view shows the advection, diffusion, pressure and step stages (0 = yes)", 0 if stages else 1, 0.5)

    result = subprocess.run([args.tsunagi, "-help", "-output_dir", os.path.join(args.work, "help")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    listed = "-fluid_viscosity <1.8e-05> [Pa s]" in result.stdout and "-fluid_pressure_ksp_type" in result.stdout
    checks.less("-help exit status", result.returncode, 0.5)
    checks.less("-help lists options with defaults, units, solver options (0 = yes)", 0 if listed else 1, 0.5)
    checks.less("-help ran nothing (0 = no output folder)",
                1 if os.path.exists(os.path.join(args.work, "help")) else 0, 0.5)
    return checks.finish("Output files and the resolved case", started)


if __name__ == "__main__":
    common.main_wrapper(main)
