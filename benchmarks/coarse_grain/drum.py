#!/usr/bin/python3
"""Coarse graining in a rotating drum (issue 9): dynamic angle of repose and surface speed
against the coarse-graining factor l, and what each l saves.

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/coarse_grain/drum.py --tsunagi build/app/tsunagi \\
      --work /tmp/cg_drum [--out DIR] [--factors 1,2,3,4] [--end-time 3] [--average-from 1] [--ranks 2]

The drum of examples/rotating_drum.opts (R = 48 mm, 3 rad/s, beads of 1.6-2.4 mm, rho 2500,
E 5 MPa, e 0.5, mu 0.5, rolling resistance 0.05), made 40 mm long and periodic along its axis
(no lids, so that coarse particles of l = 4, 8 mm across, do not feel the ends), filled at
random to a solid fraction of 0.3 in the 65 mm square inscribed in it (about 29 % of the drum
once settled). For each l the beads are l times larger (-dem_coarse_grain l, the same mass of
solid in l^-3 as many); l = 1 is the reference. Per run, from --average-from to the end (an output every 0.05 s):
- the dynamic angle of repose: the tilt of the bed's principal axis in the x-y plane;
- the surface speed: the mean speed of the top 10 % of the bed's solid volume, by height
  above the principal axis through the bed's centroid (a layer of fixed volume, whatever the
  beads' size);
- the CPU time (user + system of the run and its ranks, os.wait4).
Writes drum.csv, drum.md (error against l = 1 and speed-up) and drum.png; and
drum_profile.csv and drum_profile.png, the mean speed against depth below the surface at the
bed's centre (bins of one original diameter), which shows where in the flowing layer the
coarse beds differ.
"""
import json
import math
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import benchlib  # noqa: E402
import plotlib  # noqa: E402


def run(args, name, options):
    folder = os.path.join(args.work, name)
    command = ["mpiexec", "-n", str(args.ranks), "--oversubscribe", args.tsunagi] + options
    return folder, benchlib.timed_run(command, folder)


def options(l, end_time, seed=1):
    """The drum scene at coarse-graining factor l (the same solid mass for every l)."""
    return ["-options_file", os.path.join(ROOT, "examples", "rotating_drum.opts"),
            "-dem_domain", "0,0,0,0.1,0.1,0.04", "-dem_periodic", "z",
            "-dem_wall_cylinders", "0.05,0.05,0,0,0,1,0.048,0.04,1,3",
            # Random packing at a solid fraction in the square inscribed in the drum:
            # the same mass of solid for every l (a lattice's count is rounded per axis).
            "-dem_source", "random", "-dem_solid_fraction", "0.3", "-dem_seed", str(seed),
            "-dem_source_region", "0.0175,0.0175,0,0.0825,0.0825,0.04",
            "-dem_size_parameters", "%r,%r" % (0.0016 * l, 0.0024 * l), "-dem_coarse_grain", repr(l),
            "-end_time", repr(end_time), "-output_every", "0.05"]


def frames(folder, average_from):
    """Per particle output from average_from on: (velocities, radii, offsets d from the bed's
    centroid in the x-y plane, the unit principal axis of the bed's section, pointing +x)."""
    for path in sorted(f for f in os.listdir(folder) if f.startswith("particles_") and f.endswith(".h5")):
        with h5py.File(os.path.join(folder, path), "r") as h:
            if float(np.ravel(h.attrs["time"])[0]) < average_from:
                continue
            x = np.array(h["position"])[:, :2]
            v = np.array(h["velocity"])
            r = np.array(h["radius"]).ravel()
        volume = r ** 3
        d = x - (x * volume[:, None]).sum(axis=0) / volume.sum()
        values, vectors = np.linalg.eigh((d * volume[:, None]).T @ d)
        axis = vectors[:, np.argmax(values)]
        yield v, r, d, (-axis if axis[0] < 0 else axis)


def series(folder, average_from):
    """Per particle output from average_from on: (angle of repose in degrees, surface speed)."""
    angles, speeds = [], []
    for v, r, d, axis in frames(folder, average_from):
        volume = r ** 3
        angles.append(math.degrees(math.atan2(axis[1], axis[0])))
        height = d @ np.array([-axis[1], axis[0]])  # above the principal axis
        order = np.argsort(-height)
        top = order[np.cumsum(volume[order]) <= 0.1 * volume.sum()]
        speeds.append(float((np.linalg.norm(v[top], axis=1) * volume[top]).sum() / volume[top].sum()))
    return np.array(angles), np.array(speeds)


def speed_profile(folder, average_from, bin_width=0.002, band=0.01, bins=15):
    """Mean particle speed against depth below the free surface, in bins of bin_width (m; the
    original bead diameter), over the outputs from average_from: particles within `band` (m)
    of the bed's centroid along its principal axis, the surface the highest of them (by the
    top of the sphere), each particle's depth that of its centre. Returns (depths, speeds)."""
    sums, counts = np.zeros(bins), np.zeros(bins)
    for v, r, d, axis in frames(folder, average_from):
        along, height = d @ axis, d @ np.array([-axis[1], axis[0]])
        near = np.abs(along) < band
        depth = (height[near] + r[near]).max() - height[near]
        k = np.floor(depth / bin_width).astype(int)
        keep = k < bins
        np.add.at(sums, k[keep], np.linalg.norm(v[near][keep], axis=1))
        np.add.at(counts, k[keep], 1)
    with np.errstate(invalid="ignore"):
        return (np.arange(bins) + 0.5) * bin_width, sums / counts


def measures(folder, average_from):
    angles, speeds = series(folder, average_from)
    return float(np.mean(angles)), float(np.std(angles)), float(np.mean(speeds)), float(np.std(speeds)), len(angles)


def main():
    parser = benchlib.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("--factors", default="1,2,3,4")
    parser.add_argument("--end-time", type=float, default=3.0)
    parser.add_argument("--average-from", type=float, default=1.0)
    parser.add_argument("--ranks", type=int, default=2)
    args = parser.parse_args()
    args.tsunagi = os.path.abspath(args.tsunagi)
    args.work = os.path.abspath(args.work)
    out = os.path.abspath(args.out or args.work)
    os.makedirs(out, exist_ok=True)
    factors = [float(f) for f in args.factors.split(",")]
    rows = []
    for l in factors:
        folder, cpu = run(args, "l_%g" % l, options(l, args.end_time))
        angle, angle_sd, speed, speed_sd, samples = measures(folder, args.average_from)
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)["particles"]
        rows.append(dict(l=l, particles=summary["count"], originals=summary["original_particles"], angle=angle,
                         angle_sd=angle_sd, speed=speed, speed_sd=speed_sd, cpu=cpu, samples=samples))
        print("  l = %g: %d particles (%.0f originals), angle %.2f +- %.2f deg, surface speed %.4f +- %.4f m/s, "
              "%.1f s CPU" % (l, summary["count"], summary["original_particles"], angle, angle_sd, speed, speed_sd,
                              cpu))
    reference = rows[0]
    header = ["l", "particles", "angle_deg", "angle_sd", "angle_error_pct", "surface_speed_m_per_s", "speed_sd",
              "speed_error_pct", "cpu_s", "speedup"]
    table = []
    for r in rows:
        table.append(["%g" % r["l"], "%d" % r["particles"], "%.2f" % r["angle"], "%.2f" % r["angle_sd"],
                      "%+.1f" % (100 * (r["angle"] / reference["angle"] - 1)), "%.4f" % r["speed"],
                      "%.4f" % r["speed_sd"], "%+.1f" % (100 * (r["speed"] / reference["speed"] - 1)),
                      "%.1f" % r["cpu"], "%.1f" % (reference["cpu"] / r["cpu"])])
    benchlib.write_tables(out, "drum", header, table)
    spec = {"title": "Rotating drum, coarse-grained: error against l = 1 and speed-up", "xlabel": "speed-up (CPU)",
            "ylabel": "error against l = 1 (%)", "xscale": "log", "yscale": "linear",
            "series": [{"label": "angle of repose", "x": [reference["cpu"] / r["cpu"] for r in rows],
                        "y": [100 * (r["angle"] / reference["angle"] - 1) for r in rows], "style": "o-"},
                       {"label": "surface speed", "x": [reference["cpu"] / r["cpu"] for r in rows],
                        "y": [100 * (r["speed"] / reference["speed"] - 1) for r in rows], "style": "s-"}]}
    print("plot: %s" % plotlib.draw_figure(spec, os.path.join(out, "drum.png")))
    # The flowing layer against depth, in original bead diameters: the surface speed above
    # is a layer of fixed volume; this shows where in the depth the coarse beds differ.
    profiles = [(l, speed_profile(os.path.join(args.work, "l_%g" % l), args.average_from)) for l in factors]
    spec = {"title": "Rotating drum: speed against depth below the surface (centre of the bed)",
            "xlabel": "depth below the surface (m; bins of one original bead diameter)", "ylabel": "mean speed (m/s)",
            "xscale": "linear", "yscale": "linear",
            "series": [{"label": "l = %g" % l, "x": list(depth), "y": [None if math.isnan(u) else u for u in speed],
                        "style": "o-"} for l, (depth, speed) in profiles]}
    print("plot: %s" % plotlib.draw_figure(spec, os.path.join(out, "drum_profile.png")))
    with open(os.path.join(out, "drum_profile.csv"), "w") as f:
        f.write("depth_m," + ",".join("speed_l%g_m_per_s" % l for l in factors) + "\n")
        for b, depth in enumerate(profiles[0][1][0]):
            f.write("%.4f," % depth + ",".join("%.5f" % p[1][1][b] for p in profiles) + "\n")
    print("table: %s" % os.path.join(out, "drum.md"))


if __name__ == "__main__":
    main()
