#!/usr/bin/python3
"""Pictures of a coupled bed run: particle snapshots and the pressure-drop time series.

  /usr/bin/python3 tools/plot_bed.py OUTPUT_DIR [--snapshots 8] [--skip 0.2]

Reads OUTPUT_DIR/particles_NNNNNN.h5 (written every -output_every) and monitor.csv, and
writes
  OUTPUT_DIR/snapshots.png      up to --snapshots frames spread over the run, particles as
                                circles of their radius, coloured by speed (as Tsuji et al.
                                1993, Fig. 10, draw the bed);
  OUTPUT_DIR/pressure_drop.png  the monitored pressure drop (-monitor_pressure_drop) against
                                time, and its amplitude spectrum after --skip seconds;
and prints the mean pressure drop, its standard deviation and dominant frequency after
--skip seconds (the start-up), also into OUTPUT_DIR/bed_statistics.json.
The plane of the particles is x-y (a quasi-2D bed) or, for a 3D run, the x-y projection.
"""
import argparse
import glob
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def read_monitor(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(v) for v in line.split(",")] for line in f if line.strip()]
    data = np.array(rows)
    return {name: data[:, c] for c, name in enumerate(header)}


def statistics(time, drop, skip):
    keep = time >= skip
    t, p = time[keep], drop[keep]
    result = {"from_time_s": skip, "samples": int(len(p))}
    if len(p) < 4:
        return result, None, None
    result["mean_pressure_drop_pa"] = float(np.mean(p))
    result["std_pressure_drop_pa"] = float(np.std(p))
    dt = float(np.median(np.diff(t)))
    spectrum = np.abs(np.fft.rfft(p - np.mean(p)))
    frequency = np.fft.rfftfreq(len(p), dt)
    if len(spectrum) > 1:
        peak = 1 + int(np.argmax(spectrum[1:]))
        result["dominant_frequency_hz"] = float(frequency[peak])
        result["frequency_resolution_hz"] = float(frequency[1])
    return result, frequency, spectrum


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    parser.add_argument("--snapshots", type=int, default=8)
    parser.add_argument("--skip", type=float, default=0.2, help="start-up time left out of the statistics (s)")
    args = parser.parse_args()
    d = args.output_dir
    files = sorted(glob.glob(os.path.join(d, "particles_*.h5")))
    if not files:
        sys.exit("no particles_*.h5 in %s" % d)
    frames = [files[int(round(q))] for q in np.linspace(0, len(files) - 1, min(args.snapshots, len(files)))]
    extent = None
    case = os.path.join(d, "case.opts")
    if os.path.isfile(case):
        with open(case) as f:
            for line in f:
                words = line.split()
                if len(words) == 2 and words[0] == "-fluid_extent":
                    extent = [float(v) for v in words[1].split(",")]
    fig, axes = plt.subplots(1, len(frames), figsize=(1.6 * len(frames), 6.5), squeeze=False)
    for ax, path in zip(axes[0], frames):
        with h5py.File(path, "r") as h:
            x = np.array(h["position"])
            r = np.array(h["radius"])
            v = np.array(h["velocity"])
            t = float(np.array(h.attrs["time"]).ravel()[0])
        speed = np.linalg.norm(v, axis=1)
        circles = PatchCollection([Circle((a, b), c) for a, b, c in zip(x[:, 0], x[:, 1], r)], cmap="viridis")
        circles.set_array(speed)
        circles.set_clim(0, max(1e-12, float(np.percentile(speed, 99))) if len(speed) else 1)
        ax.add_collection(circles)
        if extent:
            ax.set_xlim(0, extent[0])
            ax.set_ylim(0, extent[1])
        else:
            ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_title("%.2f s" % t, fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Particles coloured by speed (%s)" % os.path.basename(os.path.normpath(d)))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "snapshots.png"), dpi=120)
    plt.close(fig)

    monitor = read_monitor(os.path.join(d, "monitor.csv"))
    stats = {}
    if "pressure_drop" in monitor:
        time, drop = monitor["time"], monitor["pressure_drop"]
        stats, frequency, spectrum = statistics(time, drop, args.skip)
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6))
        a1.plot(time, drop, lw=1)
        a1.set_xlabel("time (s)")
        a1.set_ylabel("pressure drop (Pa)")
        a1.axvline(args.skip, color="grey", lw=0.5)
        if frequency is not None:
            shown = (frequency > 0) & (frequency <= 50)
            a2.plot(frequency[shown], spectrum[shown], lw=1)
            a2.set_xlabel("frequency (Hz)")
            a2.set_ylabel("amplitude")
            if "dominant_frequency_hz" in stats:
                a2.set_title("dominant %.2f Hz (resolution %.2f Hz)" % (stats["dominant_frequency_hz"],
                                                                        stats["frequency_resolution_hz"]))
        fig.tight_layout()
        fig.savefig(os.path.join(d, "pressure_drop.png"), dpi=120)
        plt.close(fig)
    with open(os.path.join(d, "bed_statistics.json"), "w") as f:
        json.dump(stats, f, indent=1)
    print("wrote %s, %s" % (os.path.join(d, "snapshots.png"), os.path.join(d, "pressure_drop.png")))
    for k, v in stats.items():
        print("  %s: %s" % (k, v))


if __name__ == "__main__":
    main()
