#!/usr/bin/env python3
"""The output of 2 ranks equals that of 1 rank, and the contact counts are right.

Two coupled cases, each run on 1 rank and on 2 ranks cut down the middle:
- a held bed from a file: a 4 x 4 x 4 lattice of 10 mm spheres 9.5 mm apart (every
  neighbour pair overlaps 0.5 mm), its bottom layer 0.5 mm into the floor, one column
  across the periodic z faces and the cut at x = 40 mm between two lattice layers, plus one
  sphere touching the x = 0 wall and one touching nothing, in air flowing up at 0.05 m/s;
  outputs at t = 0 and after 5 gas steps;
- the jet bed of examples/tsuji1993_jet.opts (2400 falling spheres, 2D gas) for 0.002 s,
  about 20 gas and 100 DEM steps, outputs at t = 0, 0.001 and 0.002 s.
Checks:
- the particle files are in id order, and `contacts` is, for every sphere of the held bed
  and on both rank counts, the number of spheres and walls it overlaps (computed here from
  the positions, across the periodic faces and the cut);
- every dataset of every particle and field file of the 2-rank run against the 1-rank run
  (not `rank`, the owner of each particle, the one dataset that is meant to differ):
  * particles at t = 0 equal bit for bit: they are the input, copied and reordered;
  * gas fields at t = 0 within 1e-12 of the dataset's largest value: the solid fraction
    sums the particles' shares of a cell in an order that depends on the ranks (round-off,
    1e-16), and the initial projection is an iterative solve (rtol 1e-13 here);
  * every dataset after some steps within 1e-10 of its largest value: the pressure solves
    to rtol 1e-13, and a few steps of the coupled update carry its differences (4e-15 and
    9e-14 measured) into the velocities and positions (coupled_mpi.py: the same 1e-10 for
    0.01 s of the jet bed; the margin is for other compilers and MPI reductions).
"""
import glob
import os
import time

import h5py
import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")

L = 0.08        # box, m
R = 0.005       # sphere radius, m
SPACING = 0.0095


def bed_particles():
    """(x, y, z) of the held bed; z of one column crosses the periodic faces."""
    points = []
    for i in range(4):
        for j in range(4):
            for k in range(4):
                z = (0.0735 + k * SPACING) % L
                points.append((0.0200 + i * SPACING, R - 0.0005 + j * SPACING, z))
    points.append((R - 0.0002, 0.060, 0.040))  # touches the x = 0 wall only
    points.append((0.060, 0.060, 0.060))       # touches nothing
    return np.array(points)


def expected_contacts(points):
    """Overlapping spheres (minimum image along z) and walls (x and y faces) per sphere."""
    d = points[:, None, :] - points[None, :, :]
    d[..., 2] -= L * np.round(d[..., 2] / L)
    distance = np.sqrt((d ** 2).sum(axis=2))
    pairs = (distance < 2 * R).sum(axis=1) - 1  # not itself
    walls = sum((points[:, a] < R).astype(int) + (points[:, a] > L - R).astype(int) for a in (0, 1))
    return pairs + walls


def compare(run1, run2, name, checks):
    """Every dataset of every output file of run2 against run1's."""
    files = sorted(os.path.basename(p) for p in glob.glob(os.path.join(run1, "*_0*.h5")))
    if files != sorted(os.path.basename(p) for p in glob.glob(os.path.join(run2, "*_0*.h5"))):
        checks.less("%s: the same output files on 1 and 2 ranks (0 = yes)" % name, 1, 0.5)
        return
    worst = {"particles at t = 0": 0.0, "fields at t = 0": 0.0, "after steps": 0.0}
    for file_name in files:
        with h5py.File(os.path.join(run1, file_name), "r") as a, h5py.File(os.path.join(run2, file_name), "r") as b:
            first = float(np.ravel(a.attrs["time"])[0]) == 0.0
            kind = ("particles at t = 0" if file_name.startswith("particles") else "fields at t = 0") \
                if first else "after steps"
            if set(a.keys()) != set(b.keys()):
                checks.less("%s: %s: the same datasets (0 = yes)" % (name, file_name), 1, 0.5)
                continue
            for dataset in a.keys():
                if dataset == "rank":
                    continue
                x, y = np.array(a[dataset]), np.array(b[dataset])
                if x.shape != y.shape:
                    worst[kind] = np.inf
                    print("  %s %s:%s shapes %s and %s" % (name, file_name, dataset, x.shape, y.shape))
                    continue
                scale = max(np.abs(x).max(), 1e-300)
                worst[kind] = max(worst[kind], np.abs(x - y).max() / scale)
    checks.less("%s: particles at t = 0, max |2 ranks - 1 rank| / max |1 rank|" % name,
                worst["particles at t = 0"], 1e-300)  # bit for bit
    checks.less("%s: fields at t = 0, max |2 ranks - 1 rank| / max |1 rank|" % name, worst["fields at t = 0"], 1e-12)
    checks.less("%s: every dataset after the steps, max |2 ranks - 1 rank| / max |1 rank|" % name,
                worst["after steps"], 1e-10)


def check_particle_order(run, name, checks):
    unordered = 0
    for path in glob.glob(os.path.join(run, "particles_*.h5")):
        with h5py.File(path, "r") as f:
            ids = np.array(f["id"])
        unordered += int(not np.array_equal(ids, np.arange(len(ids))))
    checks.less("%s: particle files not in id order" % name, unordered, 0.5)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()

    points = bed_particles()
    bed_file = os.path.join(args.work, "bed.csv")
    common.write_particle_file(bed_file, [(p[0], p[1], p[2], R) for p in points])
    bed = [("-particles", None), ("-fluid", None), ("-dem_source", "file"), ("-dem_source_file", bed_file),
           ("-dem_hold_particles", "true"), ("-dem_source_overlap", "0.15"), ("-fluid_grid", "8,8,8"), ("-fluid_extent", common.csv_list([L, L, L])),
           ("-fluid_density", "1.2"), ("-fluid_viscosity", "1.8e-5"),
           ("-fluid_bc_zlo", "periodic"), ("-fluid_bc_zhi", "periodic"),
           ("-fluid_bc_ylo", "inlet"), ("-fluid_bc_ylo_velocity", "0,0.05,0"), ("-fluid_bc_yhi", "outlet"),
           ("-dt", "0.002"), ("-end_time", "0.01"), ("-output_every", "0.01"),
           ("-fluid_pressure_ksp_rtol", "1e-13")]
    jet = [("-options_file", os.path.abspath(os.path.join(EXAMPLES, "tsuji1993_jet.opts"))), ("-end_time", "0.002"),
           ("-output_every", "0.001"), ("-fluid_pressure_ksp_rtol", "1e-13")]
    expected = expected_contacts(points)
    for name, options, cut in (("held bed", bed, "2,1,1"), ("jet bed", jet, "2,1")):
        label = name.replace(" ", "_")
        run1 = common.run_tsunagi(args.tsunagi, args.work, label + "_np1", options, 300)
        run2 = common.run_tsunagi(args.tsunagi, args.work, label + "_np2", options + [("-fluid_processors", cut)],
                                  300, ranks=2)
        for run, ranks in ((run1, "1 rank"), (run2, "2 ranks")):
            check_particle_order(run, "%s, %s" % (name, ranks), checks)
            if name != "held bed":
                continue
            with h5py.File(os.path.join(run, "particles_000000.h5"), "r") as f:
                contacts = np.array(f["contacts"])
                owners = np.array(f["rank"])
            wrong = int(np.sum(contacts != expected)) if contacts.shape == expected.shape else len(expected)
            checks.less("%s, %s: spheres whose contact count is not the overlaps (of %d; %d contacts)"
                        % (name, ranks, len(expected), int(expected.sum())), wrong, 0.5)
            if ranks == "2 ranks":
                checks.at_least("%s, 2 ranks: spheres on the smaller side" % name,
                                float(np.bincount(owners.astype(int), minlength=2).min()), 16)
        compare(run1, run2, name, checks)
    return checks.finish("1-rank and 2-rank output", started)


if __name__ == "__main__":
    common.main_wrapper(main)
