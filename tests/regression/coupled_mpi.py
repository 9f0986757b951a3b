#!/usr/bin/env python3
"""The coupled scene on 1, 2 and 3 ranks: the same particles and gas to round-off.

The Tsuji et al. (1993) jet bed of examples/tsuji1993_jet.opts (2400 spheres falling onto
the bottom while the 40 m/s jet starts) for 0.01 s, about 100 gas steps and 500 DEM steps,
on 1 rank, on 2 ranks side by side (-fluid_processors 2,1: the bed is cut down the middle,
particles cross both ways, contacts and the drag stencils straddle the cut) and on 3 ranks
stacked (1,3: the cut at y = 0.3 m runs through the top of the falling lattice, the top rank
has no particles). The pressure solver runs to rtol 1e-13 so that its tolerance does not
mask the comparison (at the default 1e-8 the runs differ by about 1e-8, the tolerance).
Checks, against the 1-rank run, by particle id: positions within 1e-12 m (2.5e-10 of a
diameter), velocities within 1e-10 m/s (the jet is 40 m/s), the gas pressure within 1e-10
of its largest value, the same number of gas steps, and no particle lost.
The solid fields of the output on every rank count (solid_fraction, solid_velocity: the
particles projected with the -coupling_projection kernel): sum V_cell solid_fraction is the
particles' volume and sum V_cell solid_fraction solid_velocity their sum V_p v_p, each
within 1e-12 relative (the projection conserves them; the cells are 10 x 10 x 4 mm).
"""
import os
import time

import h5py
import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "examples", "tsuji1993_jet.opts")


CELL_VOLUME = 0.01 * 0.01 * 0.004


def load(run):
    with h5py.File(os.path.join(run, "particles_000001.h5"), "r") as f:
        order = np.argsort(np.array(f["id"]))
        particles = {k: np.array(f[k])[order] for k in ("id", "position", "velocity", "radius")}
    with h5py.File(os.path.join(run, "fields_000001.h5"), "r") as f:
        pressure = np.array(f["pressure"])
        particles["solid_fraction"] = np.array(f["solid_fraction"])
        particles["solid_velocity"] = np.array(f["solid_velocity"])
    return particles, pressure


def check_solid_fields(name, particles, checks):
    volume = 4.0 / 3.0 * np.pi * particles["radius"] ** 3
    solid = CELL_VOLUME * particles["solid_fraction"]
    checks.less("%s: |sum V_cell solid_fraction / sum V_p - 1|" % name, abs(solid.sum() / volume.sum() - 1), 1e-12)
    for d, axis in enumerate("xy"):
        expected = np.sum(volume * particles["velocity"][:, d])
        scale = np.sum(volume * np.abs(particles["velocity"][:, d]))
        measured = np.sum(solid * particles["solid_velocity"][..., d])
        checks.less("%s: |sum V_solid u_s%s - sum V_p v_p%s| / sum V_p |v_p%s|" % (name, axis, axis, axis),
                    abs(measured - expected) / scale, 1e-12)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    options = [("-options_file", os.path.abspath(EXAMPLE)), ("-end_time", "0.01"), ("-output_every", "0.01"),
               ("-fluid_pressure_ksp_rtol", "1e-13")]
    runs = {
        "1 rank": common.run_tsunagi(args.tsunagi, args.work, "np1", options, 300),
        "2 ranks (2,1)": common.run_tsunagi(args.tsunagi, args.work, "np2",
                                            options + [("-fluid_processors", "2,1")], 300, ranks=2),
        "3 ranks (1,3)": common.run_tsunagi(args.tsunagi, args.work, "np3",
                                            options + [("-fluid_processors", "1,3")], 300, ranks=3),
    }
    reference, p_reference = load(runs["1 rank"])
    check_solid_fields("1 rank", reference, checks)
    steps = {name: common.read_csv(os.path.join(run, "monitor.csv"))["step"][-1] for name, run in runs.items()}
    for name in ("2 ranks (2,1)", "3 ranks (1,3)"):
        particles, pressure = load(runs[name])
        check_solid_fields(name, particles, checks)
        checks.less("%s: particles (2400)" % name, abs(len(particles["id"]) - 2400), 0.5)
        if len(particles["id"]) != len(reference["id"]) or np.any(particles["id"] != reference["id"]):
            checks.less("%s: the same particle ids" % name, 1, 0)
            continue
        checks.less("%s: max |x - x_1rank| (m)" % name,
                    np.abs(particles["position"] - reference["position"]).max(), 1e-12)
        checks.less("%s: max |v - v_1rank| (m/s)" % name,
                    np.abs(particles["velocity"] - reference["velocity"]).max(), 1e-10)
        checks.less("%s: max |p - p_1rank| / max |p|" % name,
                    np.abs(pressure - p_reference).max() / np.abs(p_reference).max(), 1e-10)
        checks.less("%s: gas steps differ from 1 rank's" % name, abs(steps[name] - steps["1 rank"]), 0.5)
    with h5py.File(os.path.join(runs["2 ranks (2,1)"], "particles_000001.h5"), "r") as f:
        counts = np.bincount(np.array(f["rank"]).astype(int), minlength=2)
    checks.at_least("2 ranks: particles on the smaller side", float(counts.min()), 500)
    return checks.finish("Coupled jet bed on 1, 2 and 3 ranks", started)


if __name__ == "__main__":
    common.main_wrapper(main)
