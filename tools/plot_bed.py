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
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402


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
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output_dir", help="output folder of a coupled run")
    parser.add_argument("--snapshots", type=int, default=8, help="frames spread over the run (default 8)")
    parser.add_argument("--skip", type=float, default=0.2, help="start-up time left out of the statistics (s)")
    args = parser.parse_args()
    d = args.output_dir
    frames = plotlib.spread(plotlib.particle_files(d), args.snapshots)
    box = plotlib.scene_box(d)
    fig, axes = plt.subplots(1, len(frames), figsize=(1.6 * len(frames), 6.5), squeeze=False)
    for ax, path in zip(axes[0], frames):
        p = plotlib.read_particles(path)
        speed = plotlib.particle_field(p, "speed")
        x = p["position"]
        plotlib.draw_particles(ax, x[:, 0], x[:, 1], p["radius"], speed,
                               clim=(0, max(1e-12, float(np.percentile(speed, 99))) if len(speed) else 1))
        if box:
            ax.set_xlim(box[0][0], box[1][0])
            ax.set_ylim(box[0][1], box[1][1])
        else:
            ax.autoscale_view()
        ax.set_title("%.2f s" % p["time"], fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Particles coloured by speed (%s)" % os.path.basename(os.path.normpath(d)))
    plotlib.save(fig, os.path.join(d, "snapshots.png"))

    monitor = plotlib.read_csv(os.path.join(d, "monitor.csv"))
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
        plotlib.save(fig, os.path.join(d, "pressure_drop.png"))
    with open(os.path.join(d, "bed_statistics.json"), "w") as f:
        json.dump(stats, f, indent=1)
    print("wrote %s, %s" % (os.path.join(d, "snapshots.png"), os.path.join(d, "pressure_drop.png")))
    for k, v in stats.items():
        print("  %s: %s" % (k, v))


if __name__ == "__main__":
    main()
