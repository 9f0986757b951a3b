#!/usr/bin/env python3
"""Bad input is refused before any work: a clear message, a non-zero exit status, and no
output that could pass for a completed run (no summary.json; for input errors not even
the output folder).

Each case names the options and a phrase the message must contain; the run must exit with
a status (not die of a signal), print no PETSc error trace and leave no output folder.
Numbers beyond any physical range (src/core/options.h's Bound helpers), expressions that are
not finite or out of range where and when they are used, and particle files with values out
of range are refused by name, value and range.
Last, -dt_guard false: the time step above the contact limit that a case refuses is run
(with one warning), and when it makes the run diverge, the run stops as diverged; and
spheres on springs too soft to carry them, sunk past their own diameter, stop the run as
diverged too, with a message that names the overlap and what to stiffen.
"""
import os
import shutil
import subprocess
import time

import common

CASES = [
    ("negative viscosity", ["-fluid_viscosity", "-1e-3"], "-fluid_viscosity = -0.001 is out of range"),
    ("zero cells", ["-fluid_grid", "0,16"], "-fluid_grid = 0 is out of range"),
    ("too few values", ["-fluid_grid", "16"], "-fluid_grid takes between 2 and 3"),
    ("unknown option", ["-fluid_viscosty", "0.1"], "did you mean -fluid_viscosity?"),
    ("option of an unused model", ["-fluid_bc_xlo_pressure", "5"], "-fluid_bc_xlo_pressure"),
    ("misspelt solver option", ["-fluid_pressure_ksp_typo", "cg"], "-fluid_pressure_ksp_typo"),
    ("unknown limiter", ["-fluid_advection_limiter", "vanlear"], "use one of: vanleer"),
    ("malformed probe: count", ["-probe_line", "a,0,0,0,1,1,0"], "groups of 8"),
    ("malformed probe: number", ["-probe_line", "a,0,0,0,1,1,0,many"], "point count 'many'"),
    ("malformed probe: outside", ["-probe_line", "a,0,0,0,2,1,0,5"], "outside the box"),
    ("missing options file", ["-options_file", "/nonexistent/case.opts"], "cannot read the options file"),
    ("periodic on one side", ["-fluid_bc_xlo", "periodic"], "Inconsistent boundary types"),
    ("inlet without outlet", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xlo_velocity", "1,0,0"],
     "inlet but no outlet"),
    ("moving wall with a normal velocity", ["-fluid_bc_yhi", "moving", "-fluid_bc_yhi_velocity", "0,1,0"],
     "moves in its own plane"),
    ("bad profile expression", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet",
                                "-fluid_bc_xlo_profile", "6*y*(1-q)"], "unknown name 'q'"),
    ("bad jet profile expression", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet",
                                    "-fluid_bc_xlo_jet_velocity", "1,0,0", "-fluid_bc_xlo_jet_centre", "0.5",
                                    "-fluid_bc_xlo_jet_width", "0.1", "-fluid_bc_xlo_jet_profile", "tanh(t-)"],
     "-fluid_bc_xlo_jet_profile:"),
    ("time step above the CFL limit", ["-fluid_bc_yhi", "moving", "-fluid_bc_yhi_velocity", "1,0,0",
                                       "-dt", "1"], "above the CFL limit"),
    ("cfl out of range", ["-fluid_cfl", "1.5"], "-fluid_cfl = 1.5 is out of range"),
    ("cfl of 4.9e-324", ["-fluid_cfl", "4.9e-324"], "-fluid_cfl = 4.94066e-324 is out of range: it must be in [0.001, 1]"),
    ("gas density of 4.9e-324", ["-fluid_density", "4.9e-324"], "it must be in [1e-06, 100000] kg/m^3"),
    # An option without its value would otherwise run its default in silence (PETSc reads a bare
    # number option as not given), even over an earlier value of the same option.
    ("bare number after a value", ["-fluid_viscosity", "0.01", "-fluid_viscosity"],
     "-fluid_viscosity is given without a value"),
    ("empty integer", ["-max_steps", ""], "-max_steps is given without a value"),
    ("bare list", ["-fluid_extent", "-fluid_cfl", "0.5"], "-fluid_extent is given without a value"),
    ("bare choice", ["-fluid_advection_limiter"], "give it one of: "),
    # PETSc reads "Infinity" and "nan" as numbers: every real option refuses them.
    ("infinite viscosity", ["-fluid_viscosity", "Infinity"], "-fluid_viscosity = inf is not a finite number"),
    ("particles: infinite density", ["-particles", "-dem_density", "Infinity"], "-dem_density = inf is not a finite"),
    ("particles: NaN in a list", ["-particles", "-gravity", "0,nan,0"], "-gravity = nan is not a finite"),
    # Intervals the run's times cannot resolve would never move the next output time on.
    ("monitor interval below the time resolution", ["-monitor_every", "1e-18"], "-monitor_every = 1e-18 s would take"),
    ("infinite checkpoint interval", ["-checkpoint_every", "Infinity"], "-checkpoint_every = inf is not a finite"),
    ("denormal time step", ["-dt", "4.9e-324"], "-dt = 4.94066e-324 s would take"),
    # Particle scenes. {work} is the scratch folder, where FILES below are written first.
    ("particles: restitution above 1", ["-particles", "-dem_restitution", "1.2"],
     "-dem_restitution = 1.2 is out of range"),
    ("particles: negative radius in a file", ["-particles", "-dem_source", "file", "-dem_source_file",
                                              "{work}/negative.csv"], "radius"),
    ("particles: overlapping initial file", ["-particles", "-dem_source", "file", "-dem_source_file",
                                             "{work}/overlap.csv"], "overlap"),
    ("particles: particle outside the box", ["-particles", "-dem_source", "file", "-dem_source_file",
                                             "{work}/outside.csv"], "box"),
    ("particles: time step above the contact limit", ["-particles", "-dt", "1e-3"], "contact-time limit"),
    ("particles with gas: a particle box of its own", ["-particles", "-fluid", "-dem_domain", "0,0,0,1,1,1"],
     "leave -dem_domain out"),
    ("particles with gas: 2D without a depth", ["-particles", "-fluid"], "-coupling_depth"),
    ("particles: unknown contact law", ["-particles", "-dem_contact_normal", "hooke"], "use one of: linear"),
    ("particles: mismatched damping", ["-particles", "-dem_contact_damping", "linear_dashpot"], "hertz"),
    ("particles: dafm with Hertz contacts", ["-particles", "-dem_cohesion", "constant", "-dem_adhesion_force", "1e-3",
                                             "-dem_stiffness_scale", "0.01", "-dem_cohesion_scaling", "dafm"],
     "with -dem_contact_normal hertz use rps"),
    ("particles: cohesion scaling without cohesion", ["-particles", "-dem_cohesion_scaling", "rps"],
     "-dem_cohesion_scaling"),
    ("particles: stiffness scale above 1", ["-particles", "-dem_stiffness_scale", "2"],
     "-dem_stiffness_scale = 2 is out of range"),
    ("particles: stiffness scale 0", ["-particles", "-dem_stiffness_scale", "0"],
     "-dem_stiffness_scale = 0 is out of range"),
    ("particles: negative Hamaker constant", ["-particles", "-dem_cohesion", "vdw", "-dem_hamaker", "-1e-20"],
     "-dem_hamaker = -1e-20 is out of range"),
    ("particles: contact angle 180 degrees", ["-particles", "-dem_cohesion", "liquid_bridge", "-dem_bridge_volume",
                                              "1e-12", "-dem_contact_angle", "180"],
     "-dem_contact_angle = 180 is out of range: it must be in [0, 180)"),
    ("particles: negative contact angle", ["-particles", "-dem_cohesion", "liquid_bridge", "-dem_bridge_volume",
                                           "1e-12", "-dem_contact_angle", "-10"], "-dem_contact_angle = -10"),
    ("particles: bridge volume beyond the pendular state", ["-particles", "-dem_cohesion", "liquid_bridge",
                                                            "-dem_bridge_volume", "1e-9"],
     "cannot form a pendular bridge"),
    ("particles: zero bridge volume", ["-particles", "-dem_cohesion", "liquid_bridge", "-dem_bridge_volume", "0"],
     "-dem_bridge_volume = 0 is out of range"),
    ("particles: liquid content too high for pendular bridges", ["-particles", "-dem_cohesion", "liquid_bridge",
                                                                 "-dem_liquid_content", "0.5"],
     "they are not pendular"),
    ("particles: bridges without liquid", ["-particles", "-dem_cohesion", "liquid_bridge"],
     "give either -dem_bridge_volume"),
    ("particles: bridge volume and liquid content both", ["-particles", "-dem_cohesion", "liquid_bridge",
                                                          "-dem_bridge_volume", "1e-12", "-dem_liquid_content",
                                                          "0.01"], "not both"),
    ("particles: power-law flow index at 1/3", ["-particles", "-dem_cohesion", "liquid_bridge", "-dem_bridge_volume",
                                                "1e-12", "-dem_lubrication", "power_law", "-dem_liquid_consistency",
                                                "1", "-dem_liquid_flow_index", "0.3"], "must be in (1/3, 2]"),
    ("particles: shear without periodic x and y", ["-particles", "-dem_shear_rate", "10"],
     "make both periodic (-dem_periodic x,y"),
    ("particles: stress in a box with walls", ["-particles", "-dem_stress"], "needs a fully periodic box"),
    ("particles: coarse-graining factor below 1", ["-particles", "-dem_coarse_grain", "0.5"],
     "-dem_coarse_grain"),
    ("particles: linear springs with two coarse-graining factors", ["-particles", "-dem_contact_normal", "linear",
                                                                    "-dem_coarse_grain", "1,2", "-dem_density",
                                                                    "2500,2500"], "give one l for all"),
    ("particles with gas: coarse grains larger than the gas cells", ["-particles", "-fluid", "-coupling_depth",
                                                                     "0.05", "-dem_coarse_grain", "8",
                                                                     "-dem_size_parameters", "0.05",
                                                                     "-fluid_grid", "64,64"],
     "-dem_coarse_grain l"),
    ("particles: time step above the lubrication limit", ["-particles", "-dem_cohesion", "liquid_bridge",
                                                          "-dem_bridge_volume", "1e-12", "-dem_liquid_viscosity",
                                                          "10", "-dt", "1e-6"], "above the lubrication limit"),
    ("particles: material lists of different lengths", ["-particles", "-dem_young", "1e6,2e6,3e6",
                                                        "-dem_density", "1000,2000"], "one value per species"),
    ("particles: undefined species in a file", ["-particles", "-dem_source", "file", "-dem_source_file",
                                                "{work}/species.csv"], "species 2, but 1 species are defined"),
    ("particles: particle inside a box wall", ["-particles", "-dem_source", "lattice", "-dem_wall_boxes",
                                               "0.02,0.02,0.02,0.06,0.06,0.06"], "overlaps box wall"),
    ("particles: more contacts than history slots", ["-particles", "-dem_source", "file", "-dem_source_file",
                                                     "{work}/crowded.csv", "-dem_source_overlap", "0.02",
                                                     "-dem_history_slots", "1"], "raise -dem_history_slots"),
    ("particles: tangential law with a linear spring", ["-particles", "-dem_contact_normal", "linear",
                                                        "-dem_contact_tangential", "mindlin"], "needs"),
    ("particles: linear tangential spring with Hertz", ["-particles", "-dem_contact_tangential", "linear"],
     "use tangential: mindlin"),
    ("particles: friction without a tangential law", ["-particles", "-dem_contact_normal", "linear",
                                                      "-dem_friction", "0.3"], "add -dem_contact_tangential linear"),
    ("particles: a dashpot on the micro-slip law", ["-particles", "-dem_contact_tangential", "mindlin_deresiewicz",
                                                    "-dem_tangential_restitution", "0.5"], "-dem_tangential_restitution"),
    ("particles: an odd number of micro-slip springs", ["-particles", "-dem_contact_tangential", "mindlin_deresiewicz",
                                                        "-dem_tangential_slots", "7"], "must be even"),
    ("particles: a coarse-grained linear spring of two factors",
     ["-particles", "-dem_contact_normal", "linear", "-dem_coarse_grain", "1,2", "-dem_young", "1e6,1e6",
      "-dem_density", "2500,2500", "-dem_poisson", "0.3,0.3", "-dem_source_species", "0.5,0.5"],
     "no similarity rule"),
    ("heat option without -heat", ["-fluid_conductivity", "0.03"], "-fluid_conductivity"),
    ("heat: thermal option on an inlet", ["-heat", "-fluid_bc_xlo", "inlet", "-fluid_bc_xlo_velocity", "1,0,0",
                                          "-fluid_bc_xhi", "outlet", "-fluid_bc_xlo_thermal", "flux"],
     "-fluid_bc_xlo_thermal"),
    ("heat: particle heat capacity without -heat", ["-particles", "-dem_heat_capacity", "800"], "-dem_heat_capacity"),
    ("ideal gas without -heat", ["-fluid_equation_of_state", "ideal_gas"], "ideal_gas needs -heat"),
    ("ideal gas: a constant density given", ["-heat", "-fluid_equation_of_state", "ideal_gas", "-fluid_density", "1.2"],
     "-fluid_density"),
    ("ideal gas: with -mass", ["-heat", "-mass", "-fluid_equation_of_state", "ideal_gas"], "does not carry the vapour"),
    ("molar mass with the constant density", ["-heat", "-fluid_molar_mass", "0.028"], "-fluid_molar_mass"),
    # Physical ranges (src/core/options.h, Bound::length() ...): a value beyond any material or
    # apparatus is a typing or unit mistake, refused before it can hang or crash a run.
    ("particles: skin of 1e300 m", ["-particles", "-dem_skin", "1e300"],
     "-dem_skin = 1e+300 is out of range: it must be in [0, 10000] m"),
    ("particles: skin wider than a particle", ["-particles", "-dem_skin", "1"],
     "-dem_skin = 1 m is more than the largest particle diameter, 0.002 m: give at most 0.002 m"),
    ("huge viscosity", ["-fluid_viscosity", "1e30"], "-fluid_viscosity = 1e+30 is out of range: it must be in [0, 1000] Pa s"),
    ("density beyond any material", ["-fluid_density", "1e40"],
     "-fluid_density = 1e+40 is out of range: it must be in [1e-06, 100000] kg/m^3"),
    ("box of 1e300 m", ["-fluid_extent", "1e300,1e300"], "-fluid_extent = 1e+300 is out of range: it must be in [1e-09, 10000] m"),
    ("cells 1e4 times longer than wide", ["-fluid_extent", "1,0.0001"], "an aspect ratio of 1e+04: it must be at most 1000"),
    ("more cells than a run can index", ["-fluid_grid", "100000,100000"], "gives 1e+10 gas cells, more than the 1e+09"),
    ("cells along an axis beyond the cap", ["-fluid_grid", "200000,2"], "-fluid_grid = 200000 is out of range: it must be in [1, 100000]"),
    ("inlet faster than 1e4 m/s", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet", "-fluid_bc_xlo_velocity", "2e4,0,0"],
     "-fluid_bc_xlo_velocity = 20000 is out of range: it must be in [-10000, 10000] m/s"),
    ("particles: density of 4.9e-324", ["-particles", "-dem_density", "4.9e-324"],
     "-dem_density = 4.94066e-324 is out of range: it must be in [1, 1e+08] kg/m^3"),
    ("heat: gas heat capacity of 4.9e-324", ["-heat", "-fluid_heat_capacity", "4.9e-324"],
     "-fluid_heat_capacity = 4.94066e-324 is out of range: it must be in [10, 100000] J/(kg K)"),
    ("heat: particle heat capacity of 1e-6", ["-particles", "-heat", "-dem_heat_capacity", "1e-6"],
     "-dem_heat_capacity = 1e-06 is out of range: it must be in [0.001, 1e+09] J/(kg K)"),
    ("heat: gas temperature of 1e5 K", ["-heat", "-fluid_initial_temperature", "1e5"],
     "-fluid_initial_temperature = 100000 is out of range: it must be in (0, 10000] K"),
    ("particles: friction of 1e5", ["-particles", "-dem_friction", "1e5"],
     "-dem_friction = 100000 is out of range: it must be in [0, 10000]"),
    ("particles: rolling friction of 20", ["-particles", "-dem_contact_rolling", "constant", "-dem_rolling_friction", "20"],
     "-dem_rolling_friction = 20 is out of range: it must be in [0, 10]"),
    ("particles: Young's modulus above diamond's", ["-particles", "-dem_young", "1e14"],
     "-dem_young = 1e+14 is out of range: it must be in [1, 1e+13] Pa"),
    ("particles: Young's modulus of 4.9e-324", ["-particles", "-dem_young", "4.9e-324"],
     "-dem_young = 4.94066e-324 is out of range: it must be in [1, 1e+13] Pa"),
    ("particles: random packing of fraction 4.9e-324",
     ["-particles", "-dem_source", "random", "-dem_solid_fraction", "4.9e-324"], "is less than half a particle"),
    ("coupled: an inviscid gas with drag", ["-particles", "-fluid", "-coupling_depth", "0.01", "-fluid_viscosity", "-0"],
     "-fluid_viscosity 0: the gas-particle drag (-coupling_drag ergun_wen_yu) needs the gas viscosity, at least 1e-7"),
    ("coupled: a gas viscosity of 4.9e-324", ["-particles", "-fluid", "-coupling_depth", "0.01", "-fluid_viscosity",
                                             "4.9e-324"], "-fluid_viscosity 4.94066e-324: the gas-particle drag"),
    ("particles: density of 1e10 kg/m^3", ["-particles", "-dem_density", "1e10"],
     "-dem_density = 1e+10 is out of range: it must be in [1, 1e+08] kg/m^3"),
    ("particles: gravity of 1e5 g", ["-particles", "-gravity", "0,-1e6,0"], "-gravity = -1e+06 is out of range"),
    # Expressions are evaluated where and when they are used, at set-up.
    ("initial velocity expression NaN", ["-fluid_initial_v", "sqrt(-1)"],
     "-fluid_initial_v 'sqrt(-1)' is NaN at x=(0.015625,0) m, t=0 s"),
    ("inlet profile t/0", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet", "-fluid_bc_xlo_velocity", "1,0,0",
                           "-fluid_bc_xlo_profile", "t/0"], "-fluid_bc_xlo_profile 't/0' is NaN at x=(0,0.015625) m, t=0 s"),
    ("inlet profile too fast at the end", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet", "-fluid_bc_xlo_velocity",
                                           "1,0,0", "-fluid_bc_xlo_profile", "1+1e7*t"],
     "-fluid_bc_xlo_profile '1+1e7*t' gives an inlet speed of 100001 m/s at x=(0,0.015625) m, t=0.01 s, out of range: "
     "it must be in [0, 10000] m/s"),
    ("jet profile NaN", ["-fluid_bc_xlo", "inlet", "-fluid_bc_xhi", "outlet", "-fluid_bc_xlo_jet_velocity", "1,0,0",
                         "-fluid_bc_xlo_jet_centre", "0.5", "-fluid_bc_xlo_jet_width", "0.1",
                         "-fluid_bc_xlo_jet_profile", "log(t-1)"], "-fluid_bc_xlo_jet_profile 'log(t-1)' is NaN at x=(0,"),
    ("heat: patch temperature below 0 K late in the run", ["-heat", "-heat_patch1_wall", "ylo",
                                                          "-heat_patch1_temperature", "300-1e5*t"],
     "-heat_patch1_temperature '300-1e5*t' gives a temperature of -700 K at t=0.01 s, out of range: it must be in "
     "(0, 10000] K"),
    ("heat: particle temperature of 2e4 K", ["-particles", "-heat", "-dem_initial_temperature", "2e4"],
     "-dem_initial_temperature '2e4' gives a temperature of 20000 K at x=("),
    ("particles: size distribution of 1e300 m", ["-particles", "-dem_size_parameters", "1e300"],
     "-dem_size_parameters = 1e+300 is out of range: it must be in [0, 20000] m"),
    # Particle files: every column finite and in range, the line named.
    ("particles: file velocity 1e300", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/fast.csv"],
     "fast.csv', line 2: velocity (vx, vy, vz) = (1e+300, 0, 0) m/s, of magnitude 1e+300 m/s, is out of range: it "
     "must be <= 10000 m/s"),
    ("particles: file spin 1e300", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/spin.csv"],
     "spin.csv', line 2: angular velocity (wx, wy, wz) = (0, 1e+300, 0) rad/s, of magnitude 1e+300 rad/s, is out of "
     "range: its surface speed |w| r must be <= 10000 m/s"),
    ("particles: file 1e-12 m particle", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/tiny.csv"],
     "tiny.csv', line 3: radius r = 1e-12 m is out of range: it must be in [1e-09, 10000] m"),
    ("particles: file radii 2000 apart", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/ratio.csv"],
     "the radius 0.002 m (line 2) is 2e+03 times the radius 1e-06 m (line 3): the largest radius may be at most 100 "
     "times the smallest"),
    ("particles: file position 1e300", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/far.csv"],
     "far.csv', line 2: column 'x': 1e+300 m is out of range: it must be in [-10000, 10000] m"),
    ("particles: file row short of a column", ["-particles", "-dem_source", "file", "-dem_source_file",
                                               "{work}/short.csv"], "short.csv', line 2: has 3 fields, but the header names 4 columns"),
    ("particles: file with a word for a number", ["-particles", "-dem_source", "file", "-dem_source_file",
                                                  "{work}/word.csv"], "word.csv', line 2: column 'y': 'abc' is not a finite number"),
    ("particles: empty file", ["-particles", "-dem_source", "file", "-dem_source_file", "{work}/empty.csv"],
     "empty.csv' has no header line"),
]

FILES = {
    "negative.csv": "x,y,z,r\n0.05,0.05,0.05,-0.001\n",
    "overlap.csv": "x,y,z,r\n0.05,0.05,0.05,0.002\n0.052,0.05,0.05,0.002\n",
    "outside.csv": "x,y,z,r\n0.05,0.05,0.05,0.002\n0.05,0.5,0.05,0.002\n",
    "species.csv": "x,y,z,r,species\n0.05,0.05,0.05,0.002,2\n",
    "crowded.csv": "x,y,z,r\n0.05,0.05,0.05,0.002\n0.05398,0.05,0.05,0.002\n0.05,0.05398,0.05,0.002\n",
    "fast.csv": "x,y,z,r,vx,vy,vz\n0.05,0.05,0.05,0.002,1e300,0,0\n",
    "spin.csv": "x,y,z,r,wx,wy,wz\n0.05,0.05,0.05,0.002,0,1e300,0\n",
    "tiny.csv": "x,y,z,r\n0.05,0.05,0.05,0.002\n0.02,0.02,0.02,1e-12\n",
    "ratio.csv": "x,y,z,r\n0.05,0.05,0.05,0.002\n0.02,0.02,0.02,1e-6\n",
    "far.csv": "x,y,z,r\n1e300,0.05,0.05,0.002\n",
    "short.csv": "x,y,z,r\n0.05,0.05,0.05\n",
    "word.csv": "x,y,z,r\n0.05,abc,0.05,0.002\n",
    "empty.csv": "",
}


def guard_off(args, checks):
    """-dt_guard false (for stability studies): the fixed -dt above the contact limit that the
    case above refuses is run, with one warning naming the limit, and a run it makes diverge
    still stops with the diverged message and no summary.json."""
    base = [args.tsunagi, "-quiet", "-particles", "-dt", "1e-3", "-dt_guard", "false"]
    out = os.path.join(args.work, "dt_guard_false")
    shutil.rmtree(out, ignore_errors=True)
    result = subprocess.run(base + ["-end_time", "0.01", "-max_steps", "3", "-output_dir", out],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    message = result.stderr + result.stdout
    warnings = [line for line in message.splitlines() if "-dt_guard false" in line]
    ok = (result.returncode == 0 and os.path.exists(os.path.join(out, "summary.json")) and len(warnings) == 1
          and "contact-time limit" in warnings[0])
    if not ok:
        print("-dt_guard false, 3 steps: exit %d\n%s" % (result.returncode, message))
    else:
        print("  %-36s exit 0: %s" % ("-dt_guard false: 3 steps", warnings[0][:110]))
    checks.less("-dt_guard false: a -dt above the contact limit runs, one warning (0 = as expected)",
                0 if ok else 1, 0.5)
    out = os.path.join(args.work, "dt_guard_false_diverges")
    stops_as_diverged(checks, "-dt_guard false: diverges",
                      "-dt_guard false: the run it makes diverge stops as diverged (0 = as expected)",
                      base + ["-end_time", "0.05", "-output_dir", out], out)


def stops_as_diverged(checks, label, check_name, command, out, phrases=(), kept=()):
    """Runs `command` (writing to `out`, emptied first), which must stop as diverged: a
    non-zero exit, "diverged" and every one of `phrases` in its message, the files `kept`
    (names in `out`) there and no summary.json."""
    shutil.rmtree(out, ignore_errors=True)
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    message = result.stderr + result.stdout
    ok = (result.returncode != 0 and "diverged" in message and all(p in message for p in phrases) and
          all(os.path.exists(os.path.join(out, k)) for k in kept) and
          not os.path.exists(os.path.join(out, "summary.json")))
    if not ok:
        print("%s: exit %d\n%s" % (label, result.returncode, message))
    else:
        print("  %-36s exit %d: %s" % (label, result.returncode,
                                       [m for m in message.splitlines() if "diverged" in m][0][:160]))
    checks.less(check_name, 0 if ok else 1, 0.5)


def interpenetration(args, checks):
    """Spheres on springs too soft to carry them (linear, k = 0.01 N/m: the weight alone
    presses them several radii deep) sink through the floor and each other: the run stops
    as diverged, naming the overlap and what to stiffen, with its first output intact and no
    summary.json."""
    out = os.path.join(args.work, "interpenetration")
    stops_as_diverged(checks, "soft spheres sinking into the floor",
                      "spheres sunk past their own diameter stop the run as diverged (0 = as expected)",
                      [args.tsunagi, "-quiet", "-particles", "-dem_contact_normal", "linear", "-dem_stiffness", "0.01",
                       "-end_time", "2", "-output_dir", out], out,
                      phrases=("of the smaller radius", "-dem_stiffness"), kept=("particles_000000.h5",))


def main():
    args = common.parse_arguments(__doc__)
    started = time.monotonic()
    checks = common.Checks()
    for file_name, text in FILES.items():
        with open(os.path.join(args.work, file_name), "w") as f:
            f.write(text)
    for name, options, phrase in CASES:
        options = [o.replace("{work}", args.work) for o in options]
        out = os.path.join(args.work, name.replace(" ", "_").replace(":", "").replace("(", "").replace(")", ""))
        shutil.rmtree(out, ignore_errors=True)
        command = [args.tsunagi, "-quiet", "-end_time", "0.01", "-output_dir", out] + options
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                timeout=60)
        message = result.stderr + result.stdout
        # A refusal exits with a status (> 0, not a signal) and tsunagi's own message, not PETSc's.
        ok = (result.returncode > 0 and phrase in message and "PETSC ERROR" not in message and
              not os.path.exists(os.path.join(out, "summary.json")) and not os.path.exists(out))
        if not ok:
            print("case '%s': exit %d, output folder %s\n  command: %s\n  output:\n%s" % (
                name, result.returncode, "exists" if os.path.exists(out) else "absent",
                " ".join(command), message))
        else:
            print("  %-36s exit %d: %s" % (name, result.returncode, message.strip().splitlines()[0][:110]))
        checks.less(name + " (0 = refused as expected)", 0 if ok else 1, 0.5)
    guard_off(args, checks)
    interpenetration(args, checks)
    return checks.finish("Bad input is refused with a clear message", started)


if __name__ == "__main__":
    common.main_wrapper(main)
