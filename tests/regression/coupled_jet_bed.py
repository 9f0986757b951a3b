#!/usr/bin/env python3
"""The Tsuji et al. (1993) jet bed, short: its mean pressure drop against a reference.

examples/tsuji1993_jet.opts for 0.6 s on 2 ranks (the bed cut down the middle). The
lattice of 2400 spheres falls onto the bottom, the 40 m/s jet opens a channel and the first
bubbles rise. Checks on the pressure drop between y = 5 mm and 0.5 m, averaged over
0.3-0.6 s from monitor rows every 2 ms:
  - it lies between 0.5 and 1.0 of the bed's weight per area W/A = N m g / (0.15 m x
    4 mm) = 3551 Pa (the gas carries much of the bed; part rests on the bottom beside the
    jet, so not all: the full example's 0.5-3 s mean is 0.73 W/A);
  - it is within 10 % of the reference 2126 Pa (0.599 W/A: this test's run at the commit
    that added it, 2026-12-14, 2 ranks). The flow is chaotic, so anything that changes
    round-off (another build, rank count, solver tolerance) moves the mean: an earlier
    version of the coupling, whose particle pressure force differed at round-off level
    and beyond, gave 2148 Pa (1 % off); 10 % leaves room for that spread and catches a
    change of the physics;
  - the solid volume on the grid equals the particles' volume to round-off (1e-12), no
    particle is lost, and the gas pressure solver never needed more than 50 iterations.
"""
import json
import math
import os
import time

import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "examples", "tsuji1993_jet.opts")
REFERENCE_DROP = 2126.0  # Pa, see the docstring
N, D, RHO_P, G = 2400, 0.004, 2700.0, 9.81


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    run = common.run_tsunagi(args.tsunagi, args.work, "jet", [
        ("-options_file", os.path.abspath(EXAMPLE)), ("-end_time", "0.6"), ("-output_every", "0.1"),
        ("-fluid_processors", "2,1")], timeout=900, ranks=2)
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    keep = m["time"] >= 0.3
    mean = float(np.mean(m["pressure_drop"][keep]))
    weight = N * RHO_P * math.pi / 6 * D ** 3 * G / (0.15 * D)
    print("  mean pressure drop 0.3-0.6 s: %.1f Pa = %.3f W/A (%d samples); W/A = %.1f Pa"
          % (mean, mean / weight, int(np.count_nonzero(keep)), weight))
    checks.at_least("mean pressure drop / (W/A), at least", mean / weight, 0.5)
    checks.less("mean pressure drop / (W/A), at most", mean / weight, 1.0)
    checks.less("|mean pressure drop / reference - 1|", abs(mean / REFERENCE_DROP - 1), 0.1)
    checks.less("particles lost", abs(m["particles"][-1] - N), 0.5)
    solid = N * math.pi / 6 * D ** 3
    with open(os.path.join(run, "summary.json")) as f:
        on_grid = json.load(f)["coupled"]["solid_volume_on_grid"]
    checks.less("|solid volume on the grid / particles' volume - 1|", abs(on_grid / solid - 1), 1e-12)
    checks.less("largest pressure iterations", float(m["pressure_iterations"].max()), 50.5)
    return checks.finish("Jet bed, short", started)


if __name__ == "__main__":
    common.main_wrapper(main)
