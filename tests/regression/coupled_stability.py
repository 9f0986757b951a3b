#!/usr/bin/env python3
"""Stiff drag: 50 um particles with semi-implicit and explicit coupling; a void fraction bound.

1. A suspension of 50 um spheres (rho_p = 2500 kg/m3, random, solid fraction 0.3) in air in
   a fully periodic box of 0.5 x 1 x 0.5 mm (4 x 8 x 4 gas cells of 2.5 diameters), falling
   under gravity from rest. The drag is stiff for the gas: alpha = dt beta / (eps rho_g) is
   about 2.6 at the gas step used (beta ~ 1.4e5 kg/(m3 s) from Ergun at eps = 0.7; the
   particles. own relaxation time rho_p d^2 eps / (150 (1 - eps) mu) ~ 5 ms is long). The
   Stokes number of a particle against the gas cell's flow time is far below 1.
   - semi-implicit (the default: gas implicit, particles the exact reaction) and implicit
     (particles implicit too) run 600 gas steps at that fixed step and stay bounded:
     every particle slower than free fall would make it (g t), the gas likewise;
     the total momentum of gas and particles grows only by gravity less buoyancy, (M_p -
     rho_g V_p) g t: within 1e-10 semi-implicit (measured 1e-14: the drag and pressure
     impulses are exchanged exactly and the gas momentum eps u is conserved, fluid/advection.h),
     within 1e-2 implicit (the particles feel the drag with their velocity of each DEM step,
     the gas with that of the gas step's start: not conservative by design);
   - the same semi-implicit case on 2 ranks with a force of 5 m/s2 upward on the gas
     (-fluid_body_force, standing in for an imposed pressure gradient that only the gas
     feels): the total momentum grows by (M_p - rho_g V_p) g t - rho_g V_gas f t, within 1e-10;
   - the semi-implicit case with -coupling_interval 0 (the DEM steps per gas step chosen from
     the DEM contact limit at every step; the DEM refuses a step above its limit, so finishing
     shows the choice safe): momentum as above within 1e-10, and no more DEM steps per gas
     step than the fixed case's 12, which are within the limit (measured 11; summary.json);
   - the semi-implicit case with model B (-coupling_model B: the gas takes -grad p, the
     particles the drag / eps and no pressure gradient): momentum as above, within 1e-10;
   - explicit at the same step is refused at its first step (the drag limit is known once the
     drag has been evaluated), with a message that names the limit and -coupling_scheme
     semi_implicit.
   - a gas step of 6 ms, longer than the particles' drag relaxation time m_p/beta_p (about
     4 ms): semi-implicit (the particles' drag held over the step) is refused at its first
     step with the limit named; implicit runs it, bounded.
2. The jet bed of examples/tsuji1993_jet.opts for 0.2 s with the void fraction bounded at
   0.55, above the packed bed's: the bound acts (bounded cells counted in monitor.csv) and
   the run goes on to the end with finite values.
3. The periodic suspension of 1. (a box without an outlet) with the bound at 0.72, above
   its mean void fraction 0.7: the bound acts in most cells, yet the gas volume of the box
   stays balanced (the continuity takes d(eps)/dt from the unbounded solid volume), and the
   run goes to the end with finite values.
"""
import json
import math
import os
import time

import numpy as np

import common

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "..", "examples", "tsuji1993_jet.opts")
D, RHO_P, RHO_G, G = 50e-6, 2500.0, 1.2, 9.81


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    h = 2.5 * D
    box = [4 * h, 8 * h, 4 * h]
    dt, steps = 1.6e-5, 600
    options = [("-particles", None), ("-fluid", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
               ("-dem_size_parameters", repr(D)), ("-dem_density", repr(RHO_P)), ("-dem_young", "1e5"),
               ("-gravity", "0,-9.81,0"),
               ("-fluid_grid", "4,8,4"), ("-fluid_extent", common.csv_list(box)),
               ("-fluid_density", repr(RHO_G)), ("-fluid_viscosity", "1.8e-5"),
               ("-coupling_interval", "12"), ("-dt", repr(dt)), ("-end_time", repr(steps * dt)),
               ("-output_every", repr(steps * dt / 4)), ("-monitor_every", repr(steps * dt / 20))]
    for side in ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi"):
        options.append(("-fluid_bc_" + side, "periodic"))
    gas_force = 5.0
    cases = (("semi_implicit", "semi_implicit", 1e-10, [], None),
             ("implicit", "implicit", 1e-2, [], None),
             ("semi_implicit_2ranks_gas_force", "semi_implicit", 1e-10,
              [("-fluid_body_force", "0,%r,0" % gas_force)], 2),
             ("semi_implicit_model_B", "semi_implicit", 1e-10, [("-coupling_model", "B")], None),
             ("semi_implicit_interval_auto", "semi_implicit", 1e-10, [("-coupling_interval", "0")], None))
    for name, scheme, tolerance, extra, ranks in cases:
        run = common.run_tsunagi(args.tsunagi, args.work, name, options + [("-coupling_scheme", scheme)] + extra,
                                 timeout=300, ranks=ranks)
        monitor = common.read_csv(os.path.join(run, "monitor.csv"))
        t = monitor["time"][-1]
        n = monitor["particles"][-1]
        mass = n * RHO_P * math.pi / 6 * D ** 3
        solid_volume = n * math.pi / 6 * D ** 3
        expected = (mass - RHO_G * solid_volume) * G * t
        if name.endswith("gas_force"):
            expected -= RHO_G * (box[0] * box[1] * box[2] - solid_volume) * gas_force * t
        momentum = monitor["particle_momentum_y"][-1] + monitor["gas_momentum_y"][-1]
        checks.less("%s: |total momentum / ((M_p - rho_g V_p) g t%s) - 1|"
                    % (name, " - rho_g V_gas f t" if name.endswith("gas_force") else ""),
                    abs(-momentum / expected - 1), tolerance)
        if name.endswith("interval_auto"):
            with open(os.path.join(run, "summary.json")) as f:
                coupled = json.load(f)["coupled"]
            # The fixed-interval case takes 12 steps of dt/12, within the contact limit: the
            # chosen count can be no larger.
            checks.less("%s: DEM steps per gas step (at most the fixed case's 12)" % name,
                        coupled["dem_steps_per_gas_step"], 12.0 + 1e-12)
            checks.at_least("%s: DEM steps per gas step" % name, coupled["dem_steps_per_gas_step"], 1.0)
            print("  %s: %.3f DEM steps per gas step" % (name, coupled["dem_steps_per_gas_step"]))
        if extra:
            continue
        # Kinetic energies bounded by free fall from rest over t (v <= g t for every body).
        bound = 0.5 * mass * (G * t) ** 2
        finite = bool(np.all(np.isfinite(monitor["particle_kinetic_energy"])))
        checks.less("%s: particle kinetic energy / free-fall bound" % scheme,
                    monitor["particle_kinetic_energy"][-1] / bound if finite else float("nan"), 1.0)
        gas_mass = RHO_G * box[0] * box[1] * box[2] * (1 - 0.3)
        checks.less("%s: gas kinetic energy / its free-fall bound" % scheme,
                    monitor["gas_kinetic_energy"][-1] / (0.5 * gas_mass * (G * t) ** 2), 1.0)

    def refused(name, run_options, words, timeout):
        """Runs a case the code must refuse; true if it exits non-zero naming all `words`."""
        status, text = common.run_tsunagi_refused(args.tsunagi, args.work, name, run_options, timeout)
        ok = status != 0 and all(w in text for w in words)
        if not ok:
            print(text[-2000:])
        return ok

    # Explicit at the same step: refused up front.
    checks.less("explicit at the same step: refused, naming the limit and -coupling_scheme semi_implicit",
                0 if refused("explicit", options + [("-coupling_scheme", "explicit")], ("semi_implicit", "Use -dt"),
                             120) else 1, 0.5)

    # A gas step longer than the particles' drag relaxation time (about 4 ms): the held drag
    # of the default scheme is refused at the first step it would apply (naming the limit),
    # the implicit scheme runs it.
    long_step = [(o, v) for o, v in options if o not in ("-coupling_interval", "-dt", "-end_time", "-output_every",
                                                         "-monitor_every")]
    long_step += [("-fluid_viscous", "implicit"), ("-coupling_interval", "4600"), ("-dt", "6e-3"),
                  ("-end_time", "0.012"), ("-output_every", "0.012")]
    checks.less("semi-implicit, step 1.5 relaxation times: refused, naming the drag relaxation limit",
                0 if refused("long_step", long_step, ("drag relaxation", "Use -dt"), 300) else 1, 0.5)
    run = common.run_tsunagi(args.tsunagi, args.work, "long_step_implicit",
                             long_step + [("-coupling_scheme", "implicit")], timeout=300)
    m = common.read_csv(os.path.join(run, "monitor.csv"))
    checks.less("implicit, step 1.5 relaxation times: particle kinetic energy / free-fall bound",
                m["particle_kinetic_energy"][-1] / (0.5 * m["particles"][-1] * RHO_P * math.pi / 6 * D ** 3
                                                    * (G * m["time"][-1]) ** 2), 1.0)

    # A bed packed beyond the bound.
    bed = common.run_tsunagi(args.tsunagi, args.work, "bounded", [
        ("-options_file", os.path.abspath(EXAMPLE)), ("-end_time", "0.2"), ("-output_every", "0.1"),
        ("-monitor_every", "0.01"), ("-coupling_void_fraction_min", "0.55")], timeout=300)
    m = common.read_csv(os.path.join(bed, "monitor.csv"))
    checks.at_least("bounded bed: cells at the bound (most in one row)", float(m["bounded_cells"].max()), 1)
    checks.less("bounded bed: reached the end time (s short of 0.2)", 0.2 - m["time"][-1], 1e-9)
    checks.less("bounded bed: all monitored values finite (non-finite count)",
                float(sum(np.count_nonzero(~np.isfinite(v)) for v in m.values())), 0.5)

    # A box without an outlet, most of it at the bound.
    closed = common.run_tsunagi(args.tsunagi, args.work, "bounded_closed_box",
                                options + [("-coupling_void_fraction_min", "0.72")], timeout=300)
    m = common.read_csv(os.path.join(closed, "monitor.csv"))
    checks.at_least("closed box: cells at the bound (of 128)", float(m["bounded_cells"].max()), 30)
    checks.less("closed box: reached the end time (s short)", steps * dt - m["time"][-1], 1e-12)
    checks.less("closed box: all monitored values finite (non-finite count)",
                float(sum(np.count_nonzero(~np.isfinite(v)) for v in m.values())), 0.5)
    checks.less("closed box: max |div(eps u) + deps/dt| (1/s)", float(m["max_divergence"].max()), 1e-3)
    return checks.finish("Stiff drag and the void fraction bound", started)


if __name__ == "__main__":
    common.main_wrapper(main)
