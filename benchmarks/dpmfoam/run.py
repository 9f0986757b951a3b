#!/usr/bin/python3
"""Tsunagi side by side with OpenFOAM's DPMFoam: one matched case, both codes alternated.

  /usr/bin/python3 benchmarks/dpmfoam/run.py --work /tmp/dpmfoam_jet [--case jet --pairs 5]
  /usr/bin/python3 benchmarks/dpmfoam/run.py --work /tmp/dpmfoam_3d --case bubbling_3d --pairs 3

Cases (CASES): `jet`, the jet bed of examples/tsuji1993_jet.opts (quasi-2D, 2400 spheres);
`bubbling_3d`, the 3D bubbling bed of benchmarks/tradeoff/bubbling_bed_3d.opts (20,100 spheres).
1. A settled bed: this code runs the case's scene with the gas off for --settle-time and
   writes the particles to WORK/bed.csv (kept: delete it to settle anew).
2. The Tsunagi case is the case's options file here (jet_bed.opts, bubbling_bed_3d.opts)
   reading that bed. One untimed run gives its mean gas step and its DEM steps; the DPMFoam
   case (openfoam_case.py: the same grid, gas, inlet, particles, Hertz contact with Tsuji
   damping of the same restitution, friction, drag law and void-fraction bound) takes that as
   its fixed step, and one untimed DPMFoam run sets the collision resolution that gives the
   same number of DEM steps (README.md: how, and every remaining difference).
3. --pairs pairs, each a Tsunagi run then a DPMFoam run on one core (os.wait4: wall and CPU
   time of the whole process). The table gives the medians with their range and the median of
   the pair ratios, and what each code computed (the mean pressure drop between the case's two
   heights over the second half of the run, the particles left).
Writes dpmfoam_CASE.md, .csv and .png to --out (default: this folder).
"""
import argparse
import glob
import json
import os
import shutil
import statistics
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import openfoam_case  # noqa: E402
from benchlib import timed, write_tables  # noqa: E402

# Per case: the Tsunagi scene the settled bed comes from and the options that settle it (the
# gas off), the matched options file, the default times, and the numbers of the scene that the
# DPMFoam case is written from (openfoam_case.py).
CASES = {
    "jet": dict(
        scene="examples/tsuji1993_jet.opts", settle=["-fluid_bc_ylo_jet_velocity", "0,0,0"],
        options="jet_bed.opts", end_time=0.2, settle_time=0.6,
        numbers=dict(width=0.15, height=0.9, depth=0.004, nx=15, ny=90, jet_centre=0.075, jet_width=0.01,
                     jet_velocity=40.0, rho_g=1.2, mu_g=1.8e-5, rho_p=2700.0, diameter=0.004, young=5e6,
                     poisson=0.3, restitution=0.9, friction=0.3, void_fraction_min=0.3, gravity=-9.81,
                     probe_heights=(0.005, 0.5))),
    "bubbling_3d": dict(
        scene="benchmarks/tradeoff/bubbling_bed_3d.opts", settle=["-fluid_bc_ylo_velocity", "0,0,0"],
        options="bubbling_bed_3d.opts", end_time=0.004, settle_time=0.3,
        numbers=dict(width=0.04, height=0.16, depth=0.04, nx=9, ny=36, nz=9, inlet_velocity=1.66,
                     rho_g=1.2, mu_g=1.8e-5, rho_p=2500.0, diameter=0.0015, young=5e7, poisson=0.3,
                     restitution=0.9, friction=0.3, void_fraction_min=0.3, gravity=-9.81,
                     probe_heights=(0.0022, 0.15))),
}
MONITOR_EVERY = 0.002


def settle(args):
    bed = os.path.join(args.work, "bed.csv")
    if os.path.exists(bed):
        return bed
    import h5py
    out = os.path.join(args.work, "settle")
    timed([args.tsunagi, "-options_file", os.path.join(ROOT, args.setup["scene"])] + args.setup["settle"] +
          ["-end_time", str(args.settle_time),
           "-output_every", str(args.settle_time), "-output_dir", out, "-quiet"], out + ".log")
    with h5py.File(sorted(glob.glob(os.path.join(out, "particles_[0-9]*.h5")))[-1], "r") as f:
        rows = np.column_stack([np.array(f["position"]), np.array(f["radius"])])
    np.savetxt(bed, rows, fmt="%.12g", delimiter=",", header="x,y,z,r", comments="")
    return bed


def tsunagi_command(args, bed, out):
    return [args.tsunagi, "-options_file", os.path.join(HERE, args.setup["options"]), "-dem_source_file", bed,
            "-end_time", str(args.end_time), "-output_dir", out, "-quiet"]


def tsunagi_result(out):
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    rows = np.genfromtxt(os.path.join(out, "monitor.csv"), delimiter=",", names=True)
    return dict(gas_steps=summary["coupled"]["gas_steps"], dem_steps=summary["coupled"]["dem_steps"],
                particles=int(rows["particles"][-1]), time=rows["time"], drop=rows["pressure_drop"])


def openfoam_template(args, bed, dt, resolution_steps):
    """The DPMFoam case with its mesh in WORK/NAME; returns the folder and its numbers."""
    c = dict(args.setup["numbers"], end_time=args.end_time, dt=dt, probe_every=max(1, round(MONITOR_EVERY / dt)),
             resolution_steps=resolution_steps)
    folder = os.path.join(args.work, "openfoam_%.6g" % resolution_steps)
    shutil.rmtree(folder, ignore_errors=True)
    positions = np.loadtxt(bed, delimiter=",", skiprows=1, ndmin=2)[:, :3]
    openfoam_case.write_case(folder, c, positions)
    timed(["blockMesh", "-case", folder], folder + ".blockMesh.log")
    return folder, c


def matched_resolution(args, bed, dt, dem_steps):
    """DPMFoam's collisionResolutionSteps that gives it this code's number of DEM steps.

    DPMFoam splits each gas step into ceil(x) DEM steps, x = dt / (its Hertz collision time at
    the fastest particle's speed / collisionResolutionSteps), so x is proportional to the
    resolution steps. One run at a trial value gives the ceil(x) of every step (its log's
    "move-collide subCycles"); x is taken as ceil(x) - 1/2 and the resolution scaled so
    that the mean x is the target count minus 1/2."""
    trial = 20.0
    folder, c = openfoam_template(args, bed, dt, trial)
    timed(["DPMFoam", "-case", folder], os.path.join(folder, "log.txt"))
    cycles = openfoam_result(folder, c)["subcycles"]
    target = dem_steps / len(cycles)
    return trial * (target - 0.5) / (statistics.mean(cycles) - 0.5)


def openfoam_result(folder, c):
    probes = np.loadtxt(glob.glob(os.path.join(folder, "postProcessing", "pressure", "*", "p"))[0],
                        comments="#", ndmin=2)
    n = c["nx"] * max(c.get("nz", 0), 1)
    low = probes[:, 1:1 + n].mean(axis=1)
    high = probes[:, 1 + n:1 + 2 * n].mean(axis=1)
    log = open(os.path.join(folder, "log.txt")).read()
    parcels = [int(line.split()[-1]) for line in log.splitlines() if "Current number of parcels" in line]
    cycles = [int(line.split()[0]) for line in log.splitlines() if line.strip().endswith("move-collide subCycles")]
    return dict(time=probes[:, 0], drop=c["rho_g"] * (low - high), particles=parcels[-1] if parcels else -1,
                gas_steps=log.count("\nTime = "), dem_steps=sum(cycles), subcycles=cycles,
                cloud="2-D" if "Solving 2-D cloud" in log else "3-D" if "Solving 3-D cloud" in log else "?")


def second_half_mean(series):
    t, y = series["time"], series["drop"]
    return float(np.mean(y[t >= 0.5 * t[-1]]))


def summary(values):
    return "%.2f (%.2f-%.2f)" % (statistics.median(values), min(values), max(values))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tsunagi", default=os.path.join(ROOT, "build", "app", "tsunagi"))
    parser.add_argument("--work", required=True)
    parser.add_argument("--out", default=HERE)
    parser.add_argument("--case", choices=sorted(CASES), default="jet")
    parser.add_argument("--end-time", type=float, default=0, help="simulated time (default: the case's)")
    parser.add_argument("--settle-time", type=float, default=0, help="settling time (default: the case's)")
    parser.add_argument("--pairs", type=int, default=5, help="timed pairs (0: only set the case up)")
    parser.add_argument("--resolution-steps", type=float, default=0,
                        help="DPMFoam's collisionResolutionSteps (default: matched by a trial run)")
    args = parser.parse_args()
    args.setup = CASES[args.case]
    args.end_time = args.end_time or args.setup["end_time"]
    args.settle_time = args.settle_time or args.setup["settle_time"]
    # Debian's OpenFOAM finds its etc/ from this (its bashrc would set it).
    os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    if shutil.which("DPMFoam") is None:
        raise SystemExit("DPMFoam not found: apt-get install openfoam (Debian 12: OpenFOAM v1912)")
    os.makedirs(args.work, exist_ok=True)
    bed = settle(args)
    probe = os.path.join(args.work, "tsunagi_probe")
    timed(tsunagi_command(args, bed, probe), probe + ".log")
    first = tsunagi_result(probe)
    dt = args.end_time / first["gas_steps"]
    resolution = args.resolution_steps or matched_resolution(args, bed, dt, first["dem_steps"])
    template, c = openfoam_template(args, bed, dt, resolution)
    if args.pairs == 0:
        print("gas step %.6g s, DPMFoam collisionResolutionSteps %.6g (no pairs run)" % (dt, resolution))
        return

    times = {"tsunagi": [], "dpmfoam": []}
    results = {}
    for k in range(args.pairs):
        out = os.path.join(args.work, "tsunagi_%d" % k)
        shutil.rmtree(out, ignore_errors=True)
        times["tsunagi"].append(timed(tsunagi_command(args, bed, out), out + ".log"))
        results["tsunagi"] = tsunagi_result(out)
        case = os.path.join(args.work, "dpmfoam_%d" % k)
        shutil.rmtree(case, ignore_errors=True)
        shutil.copytree(template, case)
        times["dpmfoam"].append(timed(["DPMFoam", "-case", case], os.path.join(case, "log.txt")))
        results["dpmfoam"] = openfoam_result(case, c)
        print("pair %d: Tsunagi %.1f s, DPMFoam %.1f s" % (k, times["tsunagi"][-1][0], times["dpmfoam"][-1][0]),
              flush=True)
    write_report(args, c, times, results)


def write_report(args, c, times, results):
    ratios = [d[0] / t[0] for t, d in zip(times["tsunagi"], times["dpmfoam"])]
    cpu_ratios = [d[1] / t[1] for t, d in zip(times["tsunagi"], times["dpmfoam"])]
    header = ["code", "wall s, median (min-max)", "CPU s, median (min-max)", "gas steps", "DEM steps",
              "pressure drop, 2nd half (Pa)", "particles at the end"]
    t, d = results["tsunagi"], results["dpmfoam"]
    rows = [["Tsunagi", summary([w for w, _ in times["tsunagi"]]), summary([u for _, u in times["tsunagi"]]),
             str(t["gas_steps"]), str(t["dem_steps"]), "%.0f" % second_half_mean(t), str(t["particles"])],
            ["DPMFoam", summary([w for w, _ in times["dpmfoam"]]), summary([u for _, u in times["dpmfoam"]]),
             str(d["gas_steps"]), str(d["dem_steps"]),
             "%.0f" % second_half_mean(d), str(d["particles"])]]
    notes = ("\nDPMFoam / Tsunagi, the median of the %d pair ratios: wall %s, CPU %s.\n"
             "The %s case, %.3g s from the settled bed, one core each; fixed gas step %.4g s in DPMFoam "
             "(Tsunagi's mean), collisionResolutionSteps %.3g; DPMFoam solved a %s cloud.\n"
             % (len(ratios), summary(ratios), summary(cpu_ratios), args.case, args.end_time, c["dt"],
                c["resolution_steps"], d["cloud"]))
    write_tables(args.out, "dpmfoam_" + args.case, header, rows, notes)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    left.plot(t["time"], t["drop"], label="Tsunagi")
    left.plot(d["time"], d["drop"], label="DPMFoam v1912", alpha=0.8)
    left.set_xlabel("time (s)")
    left.set_ylabel("pressure drop %.3g-%.3g m (Pa)" % c["probe_heights"])
    left.legend()
    for i, name in enumerate(("tsunagi", "dpmfoam")):
        right.plot([i] * len(times[name]), [w for w, _ in times[name]], "o")
    right.set_xticks([0, 1], ["Tsunagi", "DPMFoam v1912"])
    right.set_ylabel("wall time of a run (s)")
    right.set_title("DPMFoam / Tsunagi: %.1f (median of %d pairs)" % (statistics.median(ratios), len(ratios)))
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "dpmfoam_%s.png" % args.case), dpi=110)
    print(open(os.path.join(args.out, "dpmfoam_%s.md" % args.case)).read())


if __name__ == "__main__":
    main()
