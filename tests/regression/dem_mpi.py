#!/usr/bin/env python3
"""The same dense particle scene on 1, 2 and 3 MPI ranks gives the same trajectories.

1288 frictional Hertz-Mindlin spheres (d = 2 mm, E = 5 MPa) start in nearly touching
columns that fill the lower two thirds of a 30 x 36 x 18 mm box, each with a random
velocity of up to 1.5 m/s per component (so they collide at once and keep colliding),
under gravity, periodic along x and walled elsewhere. 200 steps of dt = 5e-6 s (1 ms: particles move up to 1.5 mm), output
every step, run on
- 1 rank;
- 2 ranks cut across the periodic axis (-dem_processors 2,1,1): ghosts through the cut and
  through the periodic faces go to the same neighbour with different shifts;
- 3 ranks stacked along y (-dem_processors 1,3,1): the top rank starts with no particles.
- and 1 rank with the contact forces computed one contact at a time (-dem_pair_kernel
  scalar) instead of by the batched, vectorized kernel the other runs use.
Checks, at every one of the 201 outputs: the particle count; positions (relative to d) and
velocities and spins (relative to their largest magnitude) of each particle (matched by id)
against the 1-rank run within 1e-10. Also that particles did change rank in both
directions (upwards and downwards, and across the periodic faces), that the empty rank
started empty, and that a box too thin for the blocks asked for is refused with a message.

The tolerance: the runs differ only in the order floating-point sums are taken (contacts
of a particle are visited in another order; the batched kernel sums a row's forces apart
and its compiled arithmetic fuses other multiply-adds), about 1e-16 per step; in this chaotic
packing a difference grows about tenfold every 2000 steps (measured over 10000 steps,
benchmarks/README.md), so after 200 steps it is ~1e-14 and 1e-10 leaves a wide margin,
while a lost or double-counted contact force would show at the 1e-3 level at once.
"""
import json
import os
import subprocess
import time

import h5py
import numpy as np

import common

D = 0.002
BOX = (0.03, 0.036, 0.018)
STEPS, DT = 200, 5e-6


def write_bed(path):
    """Columns of spheres 1.02 d apart; odd columns raised by half a spacing, so that there
    are levels 0.51 mm either side of the rank cut at y = 12 mm and one 0.27 mm under the cut
    at y = 24 mm (nothing above it: the top rank starts empty); odd z layers shifted by half
    a spacing in x, so that there are particles 0.42 mm below and 0.6 mm above the cut at
    x = 15 mm. x from 0.3 mm: the first column straddles the periodic faces."""
    rng = np.random.default_rng(4)
    a = D * 1.02
    rows = []
    for i in range(int((BOX[0] - D) / a) + 1):
        for j in range(12):
            y = 0.00129 + j * a + (i % 2) * 0.5 * a
            if y > 0.0238:
                continue
            for k in range(int(BOX[2] / a)):
                rows.append((0.0003 + i * a + (k % 2) * 0.5 * a, y, (k + 0.5) * a, 0.5 * D, *rng.uniform(-1.5, 1.5, 3)))
    with open(path, "w") as f:
        f.write("x,y,z,r,vx,vy,vz\n")
        for r in rows:
            f.write(",".join("%.17g" % c for c in r) + "\n")
    return len(rows)


def load(run, index):
    with h5py.File(os.path.join(run, "particles_%06d.h5" % index), "r") as f:
        ids = np.array(f["id"]).astype(np.int64)
        order = np.argsort(ids)
        return {k: np.array(f[k])[order] for k in ("position", "velocity", "angular_velocity", "rank")}


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    os.makedirs(args.work, exist_ok=True)
    bed = os.path.join(args.work, "bed.csv")
    n = write_bed(bed)
    options = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", bed),
               ("-dem_domain", "0,0,0,%r,%r,%r" % BOX), ("-dem_periodic", "x"),
               ("-dem_young", "5e6"), ("-dem_poisson", "0.45"), ("-dem_restitution", "0.9"),
               ("-dem_friction", "0.3"), ("-dt", repr(DT)), ("-end_time", repr(STEPS * DT)),
               ("-output_every", repr(DT))]
    runs = {
        "1 rank": common.run_tsunagi(args.tsunagi, args.work, "np1", options, timeout=300),
        "2 ranks (2,1,1)": common.run_tsunagi(args.tsunagi, args.work, "np2",
                                              options + [("-dem_processors", "2,1,1")], 300, ranks=2),
        "3 ranks (1,3,1)": common.run_tsunagi(args.tsunagi, args.work, "np3",
                                              options + [("-dem_processors", "1,3,1")], 300, ranks=3),
        "1 rank, scalar pair kernel": common.run_tsunagi(args.tsunagi, args.work, "np1_scalar",
                                                         options + [("-dem_pair_kernel", "scalar")], timeout=300),
    }
    checks = common.Checks()
    for name, run in runs.items():  # each ran the kernel it was meant to
        with open(os.path.join(run, "summary.json")) as f:
            kernel = json.load(f)["particles"]["pair_kernel"]
        expected = "scalar" if "scalar" in name else "batched"
        checks.at_least("%s: ran the %s pair kernel (summary.json: %s)" % (name, expected, kernel),
                        float(kernel == expected), 1)
    reference = [load(runs["1 rank"], s) for s in range(STEPS + 1)]
    for name, run in runs.items():
        monitor = common.read_csv(os.path.join(run, "monitor.csv"))
        counts = np.array(monitor["particles"])
        checks.less("%s: outputs with a particle count other than %d (of %d)" % (name, n, len(counts)),
                    float(np.sum(counts != n) + abs(len(counts) - (STEPS + 1))), 0.5)
        if name == "1 rank":
            continue
        worst = {"position": 0.0, "velocity": 0.0, "angular_velocity": 0.0}
        up = down = wrapped = 0
        previous = None
        for s in range(STEPS + 1):
            state = load(run, s)
            ref = reference[s]
            if len(state["position"]) != n:
                worst["position"] = np.inf
                break
            dx = np.abs(state["position"] - ref["position"])
            dx[:, 0] = np.minimum(dx[:, 0], BOX[0] - dx[:, 0])  # periodic x: the nearer image
            worst["position"] = max(worst["position"], dx.max() / D)
            for k in ("velocity", "angular_velocity"):
                # At the start nothing spins: the difference then counts as it is (0/0 was a
                # NaN, which max() passed over).
                worst[k] = max(worst[k], np.abs(state[k] - ref[k]).max() / max(np.abs(ref[k]).max(), 1e-300))
            if previous is not None:
                up += int(np.sum(state["rank"] > previous["rank"]))
                down += int(np.sum(state["rank"] < previous["rank"]))
                wrapped += int(np.sum(np.abs(state["position"][:, 0] - previous["position"][:, 0]) > BOX[0] / 2))
            else:
                start_counts = np.bincount(state["rank"].astype(int), minlength=3)
            previous = state
        for k, v in worst.items():
            checks.less("%s: max %s difference over %d steps (relative)" % (name, k, STEPS), v, 1e-10)
        if name.startswith("1"):
            continue
        checks.at_least("%s: particles moving to a higher rank" % name, up, 1)
        checks.at_least("%s: particles moving to a lower rank" % name, down, 1)
        if name.startswith("2"):
            checks.at_least("%s: particles crossing the periodic faces" % name, wrapped, 1)
        else:
            checks.less("%s: particles on the top rank at the start" % name, float(start_counts[2]), 0.5)
            print("  3 ranks: particles per rank at the start %s" % start_counts.tolist())

    # A layout whose blocks are thinner than the ghost width (2 d + skin = 2.2 mm) is refused.
    command = ["mpiexec", "-n", "3", "--oversubscribe", args.tsunagi, "-particles",
               "-dem_domain", "0,0,0,0.03,0.036,0.005", "-dem_processors", "1,1,3", "-max_steps", "1",
               "-output_dir", os.path.join(args.work, "refused"), "-quiet"]
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    refused = result.returncode != 0 and "less than the ghost width" in result.stdout
    if not refused:
        print(result.stdout[-2000:])
    checks.at_least("blocks thinner than the ghost width refused with a message", float(refused), 1)
    return checks.finish("Particle trajectories on 1, 2 and 3 ranks (%d particles)" % n, started)


if __name__ == "__main__":
    common.main_wrapper(main)
