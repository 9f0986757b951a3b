#!/usr/bin/env python3
"""Both pair kernels give the same trajectories for every contact-model combination.

The scene of dem_mpi.py (1288 spheres, d = 2 mm, thrown at each other in a box periodic
along x, 200 steps of 5e-6 s) is run once with -dem_pair_kernel batched and once with
scalar for each combination of normal law, damping and tangential law below. Checks, per
combination: that each run used the kernel it asked for (summary.json; combinations the
batched kernel does not take fall back to the scalar one, and are listed as such); positions
(relative to d), velocities and spins (relative to their largest magnitude) of every particle
at the end within 1e-10 of the other kernel's. The tolerance is dem_mpi.py's: the kernels
differ only in the order of floating-point sums (about 1e-16 per step, ~1e-14 after 200
steps in this chaotic packing), while a force computed differently shows at 1e-3.
"""
import json
import os
import time

import h5py
import numpy as np

import common
import dem_mpi

# (label, options, whether the batched kernel takes it)
COMBINATIONS = [
    ("hertz, tsuji, frictionless", [("-dem_contact_tangential", "none")], True),
    ("hertz, tsuji, mindlin", [("-dem_friction", "0.3")], True),
    ("hertz, tsuji, mindlin + dashpot", [("-dem_friction", "0.3"), ("-dem_tangential_restitution", "0.5")], True),
    ("hertz, tsuji, mindlin_total", [("-dem_contact_tangential", "mindlin_total"), ("-dem_friction", "0.3")], True),
    ("hertz, tsuji, mindlin_total + dashpot", [("-dem_contact_tangential", "mindlin_total"), ("-dem_friction", "0.3"),
                                               ("-dem_tangential_restitution", "0.5")], True),
    ("hertz, tsuji, mindlin_deresiewicz", [("-dem_contact_tangential", "mindlin_deresiewicz"),
                                           ("-dem_friction", "0.3")], False),
    ("hertz, tsuji, mindlin, constant rolling", [("-dem_friction", "0.3"), ("-dem_contact_rolling", "constant")], False),
    ("hertz, tsuji, mindlin, epsd rolling", [("-dem_friction", "0.3"), ("-dem_contact_rolling", "epsd")], False),
    ("jkr, tsuji, mindlin", [("-dem_contact_normal", "jkr"), ("-dem_adhesion_work", "0.5"),
                             ("-dem_friction", "0.3")], True),
    ("dmt, tsuji, mindlin_total", [("-dem_contact_normal", "dmt"), ("-dem_adhesion_work", "0.5"),
                                   ("-dem_contact_tangential", "mindlin_total"), ("-dem_friction", "0.3")], True),
    ("jkr, tsuji, frictionless", [("-dem_contact_normal", "jkr"), ("-dem_adhesion_work", "0.5"),
                                  ("-dem_contact_tangential", "none")], False),
    ("linear, linear_dashpot, frictionless", [("-dem_contact_normal", "linear"), ("-dem_contact_damping", "linear_dashpot"),
                                              ("-dem_stiffness", "2000")], True),
    ("linear, linear_dashpot, linear + dashpot", [("-dem_contact_normal", "linear"),
                                                  ("-dem_contact_damping", "linear_dashpot"), ("-dem_stiffness", "2000"),
                                                  ("-dem_contact_tangential", "linear"), ("-dem_friction", "0.3"),
                                                  ("-dem_tangential_restitution", "0.5")], True),
]


def final_state(run):
    files = sorted(f for f in os.listdir(run) if f.startswith("particles_") and f.endswith(".h5"))
    with h5py.File(os.path.join(run, files[-1]), "r") as f:
        order = np.argsort(np.array(f["id"]))
        return {k: np.array(f[k])[order] for k in ("position", "velocity", "angular_velocity")}


def kernel_of(run):
    with open(os.path.join(run, "summary.json")) as f:
        return json.load(f)["particles"]["pair_kernel"]


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    os.makedirs(args.work, exist_ok=True)
    bed = os.path.join(args.work, "bed.csv")
    dem_mpi.write_bed(bed)
    base = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", bed),
            ("-dem_domain", "0,0,0,%r,%r,%r" % dem_mpi.BOX), ("-dem_periodic", "x"),
            ("-dem_young", "5e6"), ("-dem_poisson", "0.45"), ("-dem_restitution", "0.9"),
            ("-dt", repr(dem_mpi.DT)), ("-end_time", repr(dem_mpi.STEPS * dem_mpi.DT))]
    checks = common.Checks()
    for k, (label, options, batched) in enumerate(COMBINATIONS):
        states, kernels = {}, {}
        for kernel in ("batched", "scalar"):
            run = common.run_tsunagi(args.tsunagi, args.work, "c%d_%s" % (k, kernel),
                                     base + options + [("-dem_pair_kernel", kernel)], timeout=300)
            states[kernel], kernels[kernel] = final_state(run), kernel_of(run)
        expected = "batched" if batched else "scalar"
        checks.at_least("%s: -dem_pair_kernel batched ran the %s kernel (summary.json: %s)"
                        % (label, expected, kernels["batched"]), float(kernels["batched"] == expected), 1)
        a, b = states["batched"], states["scalar"]
        dx = np.abs(a["position"] - b["position"])
        dx[:, 0] = np.minimum(dx[:, 0], dem_mpi.BOX[0] - dx[:, 0])
        worst = dx.max() / dem_mpi.D
        for q in ("velocity", "angular_velocity"):
            worst = max(worst, np.abs(a[q] - b[q]).max() / max(np.abs(b[q]).max(), 1e-300))
        checks.less("%s: batched against scalar, max relative difference at the end" % label, float(worst), 1e-10)
    return checks.finish("Pair kernels agree for every contact-model combination", started)


if __name__ == "__main__":
    common.main_wrapper(main)
