#!/usr/bin/python3
"""Particle snapshots coloured by a chosen field, from a run's particles_NNNNNN.h5 files.

  /usr/bin/python3 tools/plot_particles.py OUTPUT_DIR [--field speed] [--frames 4]
      [--plane xy] [--slice HALF_WIDTH [--slice-at POSITION]] [--clim LO,HI] [--output PNG]

Each particle is drawn as a circle of its radius in the chosen plane (default x-y, the plane of
a 2D or quasi-2D scene), coloured by --field: any particle dataset (temperature, radius,
species, id, moisture, ...; a vector one, such as velocity or fluid_force, as its magnitude),
NAME_x / NAME_y / NAME_z for one component of a vector, or speed (|velocity|, the default).
A 3D scene is shown as a projection onto the plane: every particle, those nearer the viewer
(larger third coordinate) drawn over the others; with --slice, only the particles whose centres
lie within HALF_WIDTH (m) of the plane at --slice-at (default: the middle of the box along the
third axis) are drawn, a section through the bed. The frames are spread evenly over the run's
outputs (--frames N) or named (--files particles_000010.h5,...). The axes span the scene's box
from case.opts (-fluid_extent, or -dem_domain for a DEM-only run). One colour scale serves all
frames (the 1st to 99th percentile of the field over them unless --clim is given).
Writes OUTPUT_DIR/particles_<field>.png (or --output).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output_dir", help="a run's output folder")
    parser.add_argument("--field", default="speed", help="the colour: a particle dataset, NAME_x/_y/_z, or speed")
    parser.add_argument("--frames", type=int, default=4, help="how many outputs, spread over the run (default 4)")
    parser.add_argument("--files", default=None, help="comma-separated particle files of OUTPUT_DIR instead")
    parser.add_argument("--plane", choices=("xy", "xz", "yz"), default="xy", help="the plane drawn (default xy)")
    parser.add_argument("--slice", type=float, default=None, dest="half_width",
                        help="draw only the particles within this distance (m) of the plane at --slice-at")
    parser.add_argument("--slice-at", type=float, default=None,
                        help="position of the slice along the third axis (m; default the middle of the box)")
    parser.add_argument("--clim", default=None, help="colour range LO,HI")
    parser.add_argument("--cmap", default="viridis", help="matplotlib colour map (default viridis)")
    parser.add_argument("--output", default=None, help="PNG to write (default OUTPUT_DIR/particles_<field>.png)")
    return parser.parse_args()


def main():
    args = parse_arguments()
    if args.files:
        files = [os.path.join(args.output_dir, name) for name in args.files.split(",")]
    else:
        files = plotlib.spread(plotlib.particle_files(args.output_dir), max(1, args.frames))
    a, b = plotlib.AXES[args.plane[0]], plotlib.AXES[args.plane[1]]
    depth = 3 - a - b
    box = plotlib.scene_box(args.output_dir)
    at = args.slice_at
    if args.half_width is not None and at is None:
        at = (0.5 * (box[0][depth] + box[1][depth]) if box else
              float(np.median(plotlib.read_particles(files[0])["position"].reshape(-1, 3)[:, depth])))
    frames = []
    for path in files:
        p = plotlib.read_particles(path)
        x = p["position"].reshape(-1, 3)
        values = plotlib.particle_field(p, args.field)
        keep = np.ones(len(x), dtype=bool)
        if args.half_width is not None:
            keep = np.abs(x[:, depth] - at) <= args.half_width
        order = np.argsort(x[keep, depth])  # the nearest drawn last
        frames.append((p["time"], x[keep][order], p["radius"][keep][order], values[keep][order]))
    if args.clim:
        clim = tuple(float(v) for v in args.clim.split(","))
    else:
        every = np.concatenate([f[3] for f in frames]) if frames else np.zeros(0)
        clim = tuple(np.percentile(every, (1, 99))) if len(every) else (0.0, 1.0)
    if box is not None:
        width, height = box[1][a] - box[0][a], box[1][b] - box[0][b]
    else:
        everywhere = np.concatenate([f[1] for f in frames])
        width, height = np.ptp(everywhere[:, a]) or 1.0, np.ptp(everywhere[:, b]) or 1.0
    aspect = height / width
    panel_height = min(6.5, max(2.5, 2.6 * aspect))
    panel_width = min(4.5, max(1.2, panel_height / aspect))
    fig, axes = plt.subplots(1, len(frames), figsize=(panel_width * len(frames) + 1.5, panel_height + 1.3),
                             squeeze=False, layout="constrained")
    for ax, (t, x, radius, values) in zip(axes[0], frames):
        circles = plotlib.draw_particles(ax, x[:, a], x[:, b], radius, values, args.cmap, clim)
        if box is not None:
            ax.set_xlim(box[0][a], box[1][a])
            ax.set_ylim(box[0][b], box[1][b])
        else:
            ax.autoscale_view()
        ax.set_title("t = %.4g s (%d)" % (t, len(x)), fontsize=9)
        ax.set_xlabel("%s (m)" % args.plane[0], fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0][0].set_ylabel("%s (m)" % args.plane[1], fontsize=8)
    fig.colorbar(circles, ax=list(axes[0]), shrink=0.8, label=args.field)
    if args.half_width is not None:
        how = "slice |%s - %.4g m| <= %g m" % ("xyz"[depth], at, args.half_width)
    else:
        how = "projection along %s" % "xyz"[depth]
    fig.suptitle("Particles coloured by %s, %s plane (%s): %s" % (args.field, args.plane, how,
                                                                  os.path.basename(os.path.normpath(args.output_dir))),
                 fontsize=10)
    out = args.output or os.path.join(args.output_dir, "particles_%s.png" % args.field)
    fig.savefig(out, dpi=120, bbox_inches="tight")  # equal-aspect panels leave margins
    plt.close(fig)
    print(out)


if __name__ == "__main__":
    main()
