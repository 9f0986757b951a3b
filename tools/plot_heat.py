#!/usr/bin/python3
"""Heating (and drying) curves of a run with -heat: temperatures against time.

  /usr/bin/python3 tools/plot_heat.py OUTPUT_DIR

Reads OUTPUT_DIR/monitor.csv and writes OUTPUT_DIR/heating.png: the mass-weighted mean
particle temperature (particle_mean_temperature) and the flow-weighted temperature of the
gas leaving through the outlets (gas_outlet_temperature) against time, with the inlet gas
temperatures of the case (-fluid_bc_<side>_temperature of the inlets, from case.opts) as
lines; with moisture in the run (particle_mean_moisture) a second panel shows it. Prints the
first and last values.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402


def inlet_temperatures(output_dir):
    """{side: K} of the inlets' -fluid_bc_<side>_temperature in the resolved case."""
    options = plotlib.read_case_options(output_dir)
    out = {}
    for side in ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi"):
        if options.get("-fluid_bc_" + side) == "inlet" and "-fluid_bc_%s_temperature" % side in options:
            out[side] = float(options["-fluid_bc_%s_temperature" % side])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", help="output folder of a run with -heat")
    args = parser.parse_args()
    monitor = os.path.join(args.output, "monitor.csv")
    if not os.path.isfile(monitor):
        sys.exit("plot_heat: no %s" % monitor)
    m = plotlib.read_csv(monitor)
    if "particle_mean_temperature" not in m and "gas_mean_temperature" not in m:
        sys.exit("plot_heat: %s has no temperature columns (was the run made with -heat?)" % monitor)
    moisture = "particle_mean_moisture" in m
    fig, axes = plt.subplots(2 if moisture else 1, 1, figsize=(6, 6.5 if moisture else 4), sharex=True, squeeze=False)
    ax = axes[0][0]
    t = m["time"]
    for column, label in (("particle_mean_temperature", "particles (mass-weighted mean)"),
                          ("gas_outlet_temperature", "gas leaving (flow-weighted)")):
        if column in m:
            ax.plot(t, m[column], lw=1.0, label=label)
            print("  %s: %.3f K at t = %.3g s, %.3f K at t = %.3g s" % (column, m[column][0], t[0], m[column][-1], t[-1]))
    for side, value in inlet_temperatures(args.output).items():
        ax.axhline(value, color="grey", lw=0.8, ls="--", label="inlet gas (%s)" % side)
    ax.set_ylabel("temperature (K)")
    ax.legend(fontsize=8)
    if moisture:
        axes[1][0].plot(t, m["particle_mean_moisture"], lw=1.0, color="C2")
        axes[1][0].set_ylabel("moisture (kg water / kg dry solid)")
        print("  particle_mean_moisture: %.5g at t = %.3g s, %.5g at t = %.3g s"
              % (m["particle_mean_moisture"][0], t[0], m["particle_mean_moisture"][-1], t[-1]))
    axes[-1][0].set_xlabel("time (s)")
    print("  plot: %s" % plotlib.save(fig, os.path.join(args.output, "heating.png")))


if __name__ == "__main__":
    main()
