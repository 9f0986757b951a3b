#!/usr/bin/python3
"""Coarse graining across the three benchmark cases of issue 9, in one table and one plot:
the error of each measure against l = 1 and the CPU speed-up, per factor l.

  /usr/bin/python3 benchmarks/coarse_grain/summary.py [--out benchmarks/coarse_grain]

Reads the tables the case scripts wrote (nothing is rerun):
- benchmarks/coarse_grain/drum.csv (drum.py): dynamic angle of repose, surface speed;
- benchmarks/coarse_grain/silo.csv and silo_slot*.csv (silo.py, other slots): discharge
  rate, and whether the silo clogged;
- benchmarks/tradeoff/bed/tradeoff_coarse_grain.csv (benchmarks/tradeoff/run.sh, knob
  coarse_grain): mean and standard deviation of the pressure drop, bed height, dominant
  frequency of the pressure drop, against that harness's l = 1 reference.
Writes summary.csv, summary.md and summary.png (|error| against speed-up, one line per
measure). A measure is "within 5 %" when |error| <= 5 %; a clogged silo is no discharge rate.
"""
import argparse
import csv
import glob
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import benchlib  # noqa: E402
import plotlib  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def measures():
    """Rows (case, measure, l, error in %, speed-up, note), l = 1 excluded."""
    rows = []
    for r in read(os.path.join(HERE, "drum.csv")):
        l = float(r["l"])
        if l == 1:
            continue
        speedup = float(r["speedup"])
        rows.append(("drum", "angle of repose", l, float(r["angle_error_pct"]), speedup, ""))
        rows.append(("drum", "surface speed", l, float(r["speed_error_pct"]), speedup, ""))
    for path in sorted(glob.glob(os.path.join(HERE, "silo*.csv"))):
        stem = os.path.basename(path)[:-len(".csv")]
        case = "silo" if stem == "silo" else "silo, " + stem[len("silo_slot"):] + " slot"
        for r in read(path):
            l = float(r["l"])
            if l == 1:
                continue
            clogged = r["clogged_at"] != "no"
            note = "slot %s bead diameters%s" % (r["slot_in_diameters"], ", clogged at %s out" % r["clogged_at"]
                                                   if clogged else "")
            rows.append((case, "discharge rate", l, float(r["W_error_pct"]), float(r["speedup"]), note))
    bed = os.path.join(ROOT, "benchmarks", "tradeoff", "bed", "tradeoff_coarse_grain.csv")
    names = [("dp_mean_error", "mean pressure drop"), ("dp_std_error", "std of pressure drop"),
             ("bed_height_error", "bed height"), ("dp_frequency_error", "pressure-drop frequency")]
    for r in read(bed):
        if r["knob"] != "coarse_grain" or r["status"] != "ok":
            continue  # the reference, the seed run, and combinations with other knobs
        l = float(r["value"])
        for column, name in names:
            rows.append(("bubbling bed", name, l, 100 * float(r[column]), float(r["speed_up"]), ""))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=HERE)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = measures()
    header = ["case", "measure", "l", "error_pct", "speedup_cpu", "within_5pct", "note"]
    table = [[c, m, "%g" % l, "%+.1f" % e, "%.1f" % s, "yes" if abs(e) <= 5 else "no", n]
             for c, m, l, e, s, n in rows]
    factors = sorted({l for _, _, l, _, _, _ in rows})
    lines = ["", "Per l, the measures within 5 % of l = 1:", ""]
    for l in factors:
        good = ["%s: %s" % (c, m) for c, m, f, e, _, _ in rows if f == l and abs(e) <= 5]
        lines.append("- l = %g: %s" % (l, "; ".join(good) if good else "none"))
    lines += ["", "The pressure-drop frequency is the peak of a spectrum of the recorded window: it moves in",
              "steps of 1/T (0.5 Hz for the bed's 2 s, 14 % of its 3.5 Hz), so its 0 and +14 % are one bin",
              "apart. A clogged silo's rate is that of the flow before the arch."]
    benchlib.write_tables(args.out, "summary", header, table, notes="\n".join(lines) + "\n")
    series = []
    styles = {"drum": "o-", "bubbling bed": "^-"}
    for case, measure in dict.fromkeys((c, m) for c, m, _, _, _, _ in rows):
        points = sorted((s, abs(e)) for c, m, _, e, s, _ in rows if (c, m) == (case, measure))
        series.append({"label": "%s: %s" % (case, measure), "x": [p[0] for p in points],
                       "y": [max(p[1], 0.05) for p in points], "style": styles.get(case, "s-")})
    speedups = [s for _, _, _, _, s, _ in rows]
    series.append({"label": "5 %", "x": [min(speedups), max(speedups)], "y": [5, 5], "style": "k--"})
    spec = {"title": "Coarse graining (l = 2, 3, 4): |error| against l = 1 and CPU speed-up",
            "xlabel": "speed-up (CPU)", "ylabel": "|error| against l = 1 (%, floor 0.05)", "xscale": "log",
            "yscale": "log", "series": series}
    print("plot: %s" % plotlib.draw_figure(spec, os.path.join(args.out, "summary.png")))
    print("table: %s" % os.path.join(args.out, "summary.md"))


if __name__ == "__main__":
    main()
