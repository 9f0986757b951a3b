#!/usr/bin/python3
"""Time series of a run's monitor.csv: chosen columns against time (or another column).

  /usr/bin/python3 tools/plot_monitor.py OUTPUT_DIR|monitor.csv [--columns a,b,...] [--x time]
      [--log a,b,...] [--same-axes] [--list] [--output PNG]

One panel per column (--columns; default every column but the x column and step), or all on
one axis with --same-axes; the columns named in --log on a logarithmic axis (|value|). --list
prints the columns with their first and last values and draws nothing. A monitor row is written every
-monitor_every (default: every output); its columns depend on the scene (gas: kinetic_energy,
max_divergence, cfl, pressure_iterations, ...; particles: particles, particle_kinetic_energy,
contacts, max_overlap, wall_impulse_*; coupled: pressure_drop with -monitor_pressure_drop,
bounded_cells, ...; heat: particle_mean_temperature, gas_outlet_temperature, ...).
Writes OUTPUT_DIR/monitor.png (or --output).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("monitor", help="a run's output folder, or its monitor.csv")
    parser.add_argument("--columns", default=None, help="comma-separated columns to draw (default: all)")
    parser.add_argument("--x", default="time", help="the column along the horizontal axis (default time)")
    parser.add_argument("--log", default="", help="comma-separated columns drawn on a log axis (as |value|)")
    parser.add_argument("--same-axes", action="store_true", help="every column on one axis")
    parser.add_argument("--list", action="store_true", help="print the columns and stop")
    parser.add_argument("--output", default=None, help="PNG to write (default: monitor.png beside monitor.csv)")
    args = parser.parse_args()
    path = os.path.join(args.monitor, "monitor.csv") if os.path.isdir(args.monitor) else args.monitor
    table = plotlib.read_csv(path)
    if args.list:
        for name, values in table.items():
            print("  %-32s %d rows, %.6g ... %.6g" % (name, len(values), values[0], values[-1]))
        return
    names = args.columns.split(",") if args.columns else [c for c in table if c not in (args.x, "step")]
    x, *series = plotlib.columns(table, [args.x] + names, path)
    logs = set(filter(None, args.log.split(",")))
    count = 1 if args.same_axes else len(names)
    across = 1 if count == 1 else min(3, count)
    down = math.ceil(count / across)
    fig, axes = plt.subplots(down, across, figsize=(4.2 * across, 2.6 * down + 0.6), squeeze=False, sharex=True)
    for k, (name, y) in enumerate(zip(names, series)):
        ax = axes.flat[0 if args.same_axes else k]
        if name in logs:
            ax.semilogy(x, np.abs(y), lw=1.0, label=name)
        else:
            ax.plot(x, y, lw=1.0, label=name)
        if not args.same_axes:
            ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    if args.same_axes:
        axes.flat[0].legend(fontsize=8)
    for ax in list(axes.flat)[count:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(args.x, fontsize=8)
    fig.suptitle(path, fontsize=9)
    out = args.output or os.path.join(os.path.dirname(os.path.abspath(path)), "monitor.png")
    print(plotlib.save(fig, out))


if __name__ == "__main__":
    main()
