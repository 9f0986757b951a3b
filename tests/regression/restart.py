"""Checkpoint/restart: a restarted run continues bit-for-bit, and a killed one restarts.

For each scene (the Tsuji 1993 jet bed: gas, particles with friction history, implicit
viscous term; the drying bed: heat, vapour, moisture, contact conduction, periodic axes;
the heated bed and a closed heated box with the low-Mach ideal gas (-fluid_equation_of_state
ideal_gas);
the lid-driven cavity with LES; a pure granular bed with rolling resistance; a bed in a turning
STL drum) three runs:
  straight:  N steps;
  first:     N/2 steps with a checkpoint at N/2;
  restarted: -restart from the first run's folder to N steps, in that folder.
The restarted run's last field and particle outputs must equal the straight run's in every
value, bit for bit, and its monitor.csv must be the straight run's, byte for byte (the
first run's rows up to the checkpoint, then the restarted run's). The jet bed also on
2 ranks, and its 2-rank checkpoint restarted on 1 rank (then the particles are summed in
another order: agreement to a round-off tolerance, see below). Each restart also carries
the run's cost: the checkpoint holds the CPU and wall seconds spent to reach it, and the
restarted run's summary.json adds them to its own (cumulative_cpu_time_s), while its gas
steps, DEM steps and bounded cell-steps are its own: the two parts' add up to the straight
run's (the drying bed has a void-fraction bound of 0.6, so that cells are bounded).

Crash: the jet bed with a checkpoint every 20 steps is killed (SIGKILL) while it writes one
(its .tmp file exists); the newest complete checkpoint must restart and reach the straight
run's state bit-for-bit, and the unfinished .tmp must not be taken for a checkpoint.

Refusals: a missing checkpoint, a folder without one, and a checkpoint of another grid.
"""
import glob
import math
import json
import os
import signal
import subprocess
import time

import h5py
import numpy as np

import common
import dem_mesh_walls
import low_mach
import low_mach_bed

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples")


def last_output(run_dir, kind):
    return common.field_files(run_dir, kind)[-1]


def read_datasets(path):
    with h5py.File(path, "r") as f:
        data = {k: np.array(f[k]) for k in f.keys()}
        data["time"] = np.array(np.ravel(f.attrs["time"]))
    return data


def differing_values(dir_a, dir_b, skip=()):
    """How many values of the last fields and particles outputs differ (bit for bit), with
    the datasets compared; a missing dataset or another shape counts as all values."""
    count, compared = 0, 0
    for kind in ("fields", "particles"):
        try:
            a = read_datasets(last_output(dir_a, kind))
        except common.TsunagiFailed:
            continue
        b = read_datasets(last_output(dir_b, kind))
        for name in sorted(set(a) | set(b)):
            if name in skip:
                continue
            x, y = a.get(name), b.get(name)
            compared += 1
            if x is None or y is None or x.shape != y.shape:
                count += max(getattr(x, "size", 0), getattr(y, "size", 0), 1)
                continue
            # Equal values (a NaN in both places counts as equal; it would fail elsewhere).
            both_nan = np.isnan(x) & np.isnan(y) if x.dtype.kind == "f" else False
            count += int(np.sum(~((x == y) | both_nan)))
    return count, compared


def same_text(path_a, path_b):
    with open(path_a, "rb") as a, open(path_b, "rb") as b:
        return a.read() == b.read()


def read_summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def check_cost(checks, name, straight, first, checkpoint, restarted):
    """The run's cost carried across the restart: the checkpoint holds the CPU and wall
    seconds (all ranks) spent to reach it, and the restarted run's cumulative figures are
    its own plus those; a run without a restart reports its own."""
    with h5py.File(checkpoint, "r") as f:
        stored = np.array(f["run/cost"])  # the count, then the CPU and wall seconds
    cpu, wall = float(stored[1]), float(stored[2])
    print("  %s: cost at the checkpoint %.3f CPU s, %.3f wall s; first run %.3f CPU s; restarted run %.3f CPU s, "
          "cumulative %.3f" % (name, cpu, wall, first["cpu_time_s"], restarted["cpu_time_s"],
                              restarted["cumulative_cpu_time_s"]))
    checks.less(name + ": straight run, |cumulative CPU - own CPU| (s)",
                abs(straight["cumulative_cpu_time_s"] - straight["cpu_time_s"]), 1e-12)
    checks.at_least(name + ": checkpoint's CPU seconds within (0, the first run's]",
                    float(0 < cpu <= first["cpu_time_s"] and 0 < wall <= first["cumulative_wall_time_s"]), 1)
    checks.less(name + ": restarted run, |cumulative CPU - own - checkpoint's| (s)",
                abs(restarted["cumulative_cpu_time_s"] - restarted["cpu_time_s"] - cpu), 1e-9 * (1 + cpu))
    checks.less(name + ": restarted run, |cumulative wall - own loop's - checkpoint's| (s)",
                abs(restarted["cumulative_wall_time_s"] - restarted["wall_time_s"] - wall), 0.05 + 0.01 * wall)


def restart_case(args, checks, name, options, steps, ranks=None, datasets=8, contacts_elsewhere=False):
    """Straight run of `steps` against half, checkpoint, restart, half. With
    contacts_elsewhere, the checkpoint is also restarted into another folder before the
    restart in place (contacts_after_restart_elsewhere)."""
    half = steps // 2
    straight = common.run_tsunagi(args.tsunagi, args.work, name + "_straight",
                                  options + [("-max_steps", steps)], ranks=ranks)
    first = common.run_tsunagi(args.tsunagi, args.work, name + "_restarted",
                               options + [("-max_steps", half), ("-checkpoint_every_steps", half)], ranks=ranks)
    checkpoint = os.path.join(first, "checkpoint_%09d.h5" % half)
    if not checks.at_least(name + ": checkpoint written at step %d" % half, float(os.path.isfile(checkpoint)), 1):
        return straight, first
    if contacts_elsewhere:  # while the first run's last output is that of the checkpoint's step
        contacts_after_restart_elsewhere(args, checks, name, options, first, half, ranks)
    first_summary = read_summary(first)
    common.run_tsunagi(args.tsunagi, args.work, name + "_restarted",
                       options + [("-max_steps", steps), ("-restart", first)], ranks=ranks, fresh=False)
    restarted_summary = read_summary(first)
    check_cost(checks, name, read_summary(straight), first_summary, checkpoint, restarted_summary)
    if "coupled" in first_summary:
        # Each part reports its own gas and DEM steps and bounded cell-steps: the two parts add
        # up to the straight run.
        whole = read_summary(straight)["coupled"]
        for count in ("gas_steps", "dem_steps", "bounded_cell_steps"):
            parts = first_summary["coupled"][count] + restarted_summary["coupled"][count]
            checks.less("%s: %s of the two parts - the straight run's" % (name, count), abs(parts - whole[count]), 0.5)
    differ, compared = differing_values(straight, first)
    checks.at_least(name + ": datasets compared", compared, datasets)
    checks.less(name + ": values that differ from the straight run", differ, 1)
    checks.at_least(name + ": monitor.csv identical", float(same_text(os.path.join(straight, "monitor.csv"),
                                                                       os.path.join(first, "monitor.csv"))), 1)
    # The XDMF indices list every output, the ones before the checkpoint too.
    indices = sorted(os.path.basename(p) for p in glob.glob(os.path.join(straight, "*.xmf")))
    same = [same_text(os.path.join(straight, x), os.path.join(first, x)) for x in indices]
    checks.at_least(name + ": XDMF indices identical (%s)" % ", ".join(indices), float(bool(same) and all(same)), 1)
    return straight, first


def contacts_after_restart_elsewhere(args, checks, name, options, first, step, ranks=None):
    """The run `first` stopped at `step` with a checkpoint there (its last output, at that
    step, counts the contacts of that step's force evaluation), restarted into a new folder
    and stopped there: the new folder's output at the restart time must count each
    particle's contacts as the first one did, though a restart evaluates no force (the
    forces come with the checkpoint; before 2026-12-20 the counts were set-up's)."""
    elsewhere = common.run_tsunagi(args.tsunagi, args.work, name + "_elsewhere",
                                   options + [("-max_steps", step),
                                              ("-restart", os.path.join(first, "checkpoint_%09d.h5" % step))],
                                   ranks=ranks)
    original = by_id(last_output(first, "particles"))
    restarted = by_id(os.path.join(elsewhere, "particles_000000.h5"))
    same_size = len(original["contacts"]) == len(restarted["contacts"])
    differ = int(np.sum(original["contacts"] != restarted["contacts"])) if same_size else len(original["contacts"])
    print("  %s: %d contacts counted at the restart time (%d in the checkpointed run's last output)"
          % (name, int(restarted["contacts"].sum()), int(original["contacts"].sum())))
    checks.at_least(name + ": contacts in the checkpointed run's last output", float(original["contacts"].sum()), 1)
    checks.less(name + ": restart elsewhere, particles whose contact count differs at the restart time", differ, 1)


def by_id(path):
    """A particle output's datasets ordered by particle id."""
    d = read_datasets(path)
    order = np.argsort(d["id"].ravel())
    return {k: v[order] for k, v in d.items() if k not in ("time", "rank") and len(v) == len(order)}


def crash_case(args, checks, options, straight):
    """Kill the run while it writes a checkpoint, restart from the newest complete one."""
    run_dir, command = common._prepare_run(args.tsunagi, args.work, "jet_crash",
                                           options + [("-max_steps", 200), ("-checkpoint_every_steps", 20)], None)
    killed_during_write = False
    for attempt in range(3):
        process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # Wait for the second checkpoint's .tmp (a complete one exists by then), then kill.
        while process.poll() is None:
            complete = glob.glob(os.path.join(run_dir, "checkpoint_*.h5"))
            partial = glob.glob(os.path.join(run_dir, "checkpoint_*.h5.tmp"))
            if complete and partial:
                process.send_signal(signal.SIGKILL)
                break
            time.sleep(0.0002)
        process.wait()
        killed_during_write = process.returncode == -signal.SIGKILL and \
            bool(glob.glob(os.path.join(run_dir, "checkpoint_*.h5.tmp")))
        if killed_during_write:
            break
    checks.at_least("crash: killed while a checkpoint was being written (its .tmp left)",
                    float(killed_during_write), 1)
    if not killed_during_write:
        return
    complete = sorted(glob.glob(os.path.join(run_dir, "checkpoint_*.h5")))
    readable = 0
    for path in complete:
        with h5py.File(path, "r") as f:
            readable += int("run" in f and "dem" in f and "fluid" in f)
    checks.at_least("crash: complete checkpoints left that h5py reads whole", readable, max(1, len(complete)))
    common.run_tsunagi(args.tsunagi, args.work, "jet_crash", options + [("-max_steps", 200), ("-restart", run_dir)],
                       fresh=False)
    differ, _ = differing_values(straight, run_dir)
    checks.less("crash: values that differ from the straight run after the restart", differ, 1)


def refusals(args, checks, options, checkpoint_dir):
    cases = [
        ("missing file", [("-restart", os.path.join(args.work, "no_such_checkpoint.h5"))], "Cannot read the checkpoint"),
        ("folder without checkpoints", [("-restart", args.work)], "holds no complete checkpoint"),
        ("another grid", [("-fluid_grid", "16,90"), ("-restart", checkpoint_dir)], "was written by another case: -fluid_grid is 16,90 here"),
    ]
    for label, extra, expected in cases:
        status, text = common.run_tsunagi_refused(args.tsunagi, args.work, "refused", options + extra)
        checks.at_least("refused (%s): nonzero exit and the message" % label,
                        float(status != 0 and expected in text), 1)


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    jet = [("-options_file", os.path.join(EXAMPLES, "tsuji1993_jet.opts")), ("-output_every", "0.005"),
           ("-monitor_every", "0.001")]
    straight, first = restart_case(args, checks, "jet", jet, 200)
    restart_case(args, checks, "jet_2ranks", jet + [("-fluid_processors", "2,1")], 200, ranks=2)

    # The 2-rank checkpoint on 1 rank: the same particles and contacts, forces summed in
    # another order, so the states drift apart from round-off (1e-16) at the rate of the
    # bed's chaos; over 100 steps (10 ms) measured ~1e-9 relative in the gas and ~1e-8 in
    # the particle velocities; 1e-6 of each field's largest magnitude is allowed (a
    # restart that lost state, e.g. the contact history or the drag, is off by 1e-3 and more).
    two = os.path.join(args.work, "jet_2ranks_straight")
    other = common.run_tsunagi(args.tsunagi, args.work, "jet_2to1",
                               jet + [("-max_steps", 200),
                                      ("-restart", os.path.join(args.work, "jet_2ranks_restarted",
                                                                "checkpoint_%09d.h5" % 100))])
    a, b = read_datasets(last_output(two, "fields")), read_datasets(last_output(other, "fields"))
    worst = max(np.max(np.abs(a[k] - b[k])) / max(np.max(np.abs(a[k])), 1e-300)
                for k in ("velocity", "pressure", "void_fraction"))
    checks.less("2-rank checkpoint on 1 rank: largest gas difference / field magnitude", worst, 1e-6)
    pa, pb = by_id(last_output(two, "particles")), by_id(last_output(other, "particles"))
    worst = max(np.max(np.abs(pa[k] - pb[k])) / max(np.max(np.abs(pa[k])), 1e-300)
                for k in ("position", "velocity"))
    checks.less("2-rank checkpoint on 1 rank: largest particle difference / magnitude", worst, 1e-6)
    # Restarted into another folder: a new series, whose first output is at the restart time.
    problems = common.xdmf_problems(other, "case.xmf")
    for p in problems[:5]:
        print("  case.xmf of the restart elsewhere:", p)
    first_time = float(read_datasets(os.path.join(other, "fields_000000.h5"))["time"][0])
    checkpoint_time = float(read_datasets(os.path.join(two, "fields_000000.h5"))["time"][0])
    checks.less("restart elsewhere: problems in its case.xmf", len(problems), 1)
    checks.at_least("restart elsewhere: its first output is at the restart time (> 0)",
                    float(first_time > checkpoint_time), 1)

    crash_case(args, checks, jet, straight)

    # A lower bound on the void fraction the bed's densest cells pass: the count of bounded
    # cell-steps is then not zero, and restart_case checks that the parts' counts add up.
    drying = [("-options_file", os.path.join(EXAMPLES, "drying_bed.opts")), ("-output_every", "0.002"),
              ("-monitor_every", "0.0005"), ("-coupling_void_fraction_min", "0.6")]
    restart_case(args, checks, "drying", drying, 60)
    # The low-Mach ideal gas: its thermodynamic pressure, density and mass totals carry over.
    heated = [("-options_file", low_mach_bed.ideal_gas_copy(args.work)), ("-output_every", "0.002"),
              ("-monitor_every", "0.0005")]
    restart_case(args, checks, "heated_ideal_gas", heated, 60)
    # A closed box: p_th rises, and the compression heating reads the last step's rise.
    restart_case(args, checks, "closed_ideal_gas", low_mach.options(False, 1.0), 60, datasets=5)
    cavity = [("-options_file", os.path.join(EXAMPLES, "cavity.opts")), ("-les", None), ("-output_every", "0.5")]
    restart_case(args, checks, "cavity_les", cavity, 60, datasets=5)  # velocity, pressure, eps, nu_t, time
    granular = [("-particles", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
                ("-dem_domain", "0,0,0,0.02,0.04,0.02"), ("-dem_periodic", "x,z"),
                ("-dem_size_parameters", "0.002"), ("-dem_density", "2500"), ("-dem_young", "5e6"),
                ("-dem_poisson", "0.45"), ("-dem_restitution", "0.9"), ("-dem_friction", "0.3"),
                ("-dem_contact_rolling", "epsd"), ("-dem_rolling_friction", "0.1"), ("-dem_seed", "3"),
                ("-end_time", "1"), ("-output_every", "0.01")]
    restart_case(args, checks, "granular", granular, 400, contacts_elsewhere=True)
    # Wet: the liquid bridges (their volume in the contact history, kept across gaps) and the
    # particles' liquid continue too, on 2 ranks.
    # A touching lattice: bridges from the start.
    wet = [o for o in granular if o[0] not in ("-dem_solid_fraction", "-dem_source", "-dem_size_parameters")] + [
        ("-dem_source", "lattice"), ("-dem_lattice_gap", "0"), ("-dem_cohesion", "liquid_bridge"),
        ("-dem_liquid_content", "0.02"), ("-dem_liquid_viscosity", "0.01")]
    _, wet_run = restart_case(args, checks, "wet_granular", wet, 400, ranks=2, datasets=11, contacts_elsewhere=True)
    monitor = common.read_csv(os.path.join(wet_run, "monitor.csv"))
    checks.at_least("wet_granular: fewest liquid bridges on a monitor row", float(monitor["liquid_bridges"].min()), 10)

    # Lees-Edwards shear with friction: the images' offset and the springs across the sliding
    # faces continue too.
    sheared = [("-particles", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
               ("-dem_domain", "0,0,0,0.024,0.024,0.024"), ("-dem_periodic", "x,y,z"),
               ("-dem_size_parameters", "0.002"), ("-dem_young", "5e7"), ("-dem_friction", "0.3"),
               ("-dem_restitution", "0.7"), ("-gravity", "0,0,0"), ("-dem_shear_rate", "200"), ("-dem_seed", "5"),
               ("-end_time", "1"), ("-output_every", "0.002")]
    restart_case(args, checks, "sheared", sheared, 1000, ranks=2)
    # A turning STL drum (-dem_wall_mesh1_omega): the mesh's place and its last build's, its
    # impulses and the springs on its triangles continue too.
    drum_mesh = os.path.join(args.work, "restart_drum.stl")
    dem_mesh_walls.write_drum(drum_mesh, (0.025, 0.025), 0.02, 96, -0.005, 0.015)
    drum_bed = os.path.join(args.work, "restart_drum.csv")
    common.write_particle_file(drum_bed, [(0.011 + 0.0022 * i, 0.0075 + 0.0022 * j, 0.0025 + 0.005 * k, 0.001, 0, -1.5, 0)
                                          for i in range(13) for j in range(5) for k in range(2)
                                          if math.hypot(0.011 + 0.0022 * i - 0.025, 0.0075 + 0.0022 * j - 0.025) < 0.018], "x,y,z,r,vx,vy,vz")
    drum = [("-particles", None), ("-dem_source", "file"), ("-dem_source_file", drum_bed),
            ("-dem_domain", "0,0,0,0.05,0.05,0.01"), ("-dem_periodic", "z"), ("-dem_wall_mesh1_file", drum_mesh),
            ("-dem_wall_mesh1_omega", "5"), ("-dem_wall_mesh1_axis_point", "0.025,0.025,0"), ("-dem_young", "1e7"),
            ("-dem_friction", "0.5"), ("-dem_restitution", "0.5"), ("-end_time", "1"), ("-output_every", "0.001")]
    drum_straight, _ = restart_case(args, checks, "turning_mesh_drum", drum, 400, ranks=2)
    monitor = common.read_csv(os.path.join(drum_straight, "monitor.csv"))
    checks.at_least("turning_mesh_drum: the mesh pushed the particles by the checkpoint (mesh1_impulse_y, N s)",
                    float(-monitor["mesh1_impulse_y"][len(monitor["time"]) // 2]), 1e-7)

    refusals(args, checks, jet, first)
    return checks.finish("Checkpoint/restart", started)


if __name__ == "__main__":
    common.main_wrapper(main)
