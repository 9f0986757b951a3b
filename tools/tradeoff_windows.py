#!/usr/bin/python3
"""Bed height of runs over windows of their time: is a bed at steady state over the window
that tools/tradeoff.py averages?

  /usr/bin/python3 tools/tradeoff_windows.py RUN_DIR [RUN_DIR ...] [--windows 1-3,3-5,5-7,3-7]
      [--vertical 1] [--markdown]

For each run folder (a tsunagi output folder with particle outputs), the mean over the
particle outputs in each window [a, b] (s) of the bed height as tools/tradeoff.py measures
it (tradeoff.bed_heights: the height below which 95 % of the particles' centres lie, plus
their mean radius, above the bottom of the box). A bed whose height moves from one window
to the next is not yet at steady state over the earlier ones (benchmarks/README.md: the
bubbling bed rises until about 3 s). Prints a table (Markdown with --markdown).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tradeoff  # noqa: E402


def parse_windows(text):
    windows = []
    for item in text.split(","):
        a, b = (float(v) for v in item.split("-"))
        if not b > a:
            raise SystemExit("window %s: its end must be after its start" % item)
        windows.append((a, b))
    return windows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="run folders")
    parser.add_argument("--windows", default="1-3,3-5,5-7,3-7", help="comma-separated a-b windows (s)")
    parser.add_argument("--vertical", type=int, default=1,
                        help="vertical axis of a 3D case (0, 1, 2; default 1, as tools/tradeoff.py; 2D: y)")
    parser.add_argument("--markdown", action="store_true", help="a Markdown table")
    args = parser.parse_args()
    windows = parse_windows(args.windows)
    names = ["%g-%g s" % w for w in windows]
    if args.markdown:
        print("| run | " + " | ".join(names) + " |")
        print("|---|" + "---|" * len(names))
    else:
        print("%-50s " % "run" + " ".join("%10s" % n for n in names))
    for run in args.runs:
        series = np.array(tradeoff.bed_heights(run, args.vertical)).reshape(-1, 2)
        cells = []
        for a, b in windows:
            inside = (series[:, 0] >= a - 1e-9) & (series[:, 0] <= b + 1e-9)
            cells.append("%.4f" % series[inside, 1].mean() if inside.any() else "n/a")
        label = os.path.basename(os.path.normpath(run))
        if args.markdown:
            print("| %s | %s |" % (label, " | ".join(cells)))
        else:
            print("%-50s " % label + " ".join("%10s" % c for c in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
