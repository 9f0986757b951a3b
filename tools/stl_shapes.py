#!/usr/bin/env python3
"""Writes the STL meshes of the examples (and any like them) from a few numbers.

  silo PATH R H r_o [segments]  a flat-bottomed cylindrical silo about the z axis: the mantle
                                of radius R from z = 0 to H and the bottom plate at z = 0 with
                                a round orifice of radius r_o in its middle (m; binary STL)

The shapes are triangulated with `segments` (default 96) facets around the axis. Run with
/usr/bin/python3; only the standard library is used.
"""
import math
import struct
import sys


def write_binary_stl(path, triangles):
    with open(path, "wb") as f:
        f.write(b"tsunagi tools/stl_shapes.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            f.write(struct.pack("<12fH", 0, 0, 0, *[c for v in t for c in v], 0))


def silo(radius, height, orifice, segments):
    ring = [(math.cos(2 * math.pi * k / segments), math.sin(2 * math.pi * k / segments)) for k in range(segments)]
    triangles = []
    for k in range(segments):
        (c0, s0), (c1, s1) = ring[k], ring[(k + 1) % segments]
        a, b = (radius * c0, radius * s0, 0.0), (radius * c1, radius * s1, 0.0)
        c, d = (radius * c1, radius * s1, height), (radius * c0, radius * s0, height)
        triangles += [(a, b, c), (a, c, d)]  # the mantle
        e, f = (orifice * c0, orifice * s0, 0.0), (orifice * c1, orifice * s1, 0.0)
        triangles += [(e, f, b), (e, b, a)]  # the bottom's ring between the orifice and the mantle
    return triangles


def main():
    if len(sys.argv) < 6 or sys.argv[1] != "silo":
        sys.exit(__doc__)
    path, radius, height, orifice = sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
    segments = int(sys.argv[6]) if len(sys.argv) > 6 else 96
    if not (0 < orifice < radius and height > 0 and segments >= 8):
        sys.exit("stl_shapes.py silo: give 0 < r_o < R, H > 0 and at least 8 segments")
    triangles = silo(radius, height, orifice, segments)
    write_binary_stl(path, triangles)
    print("wrote %s: %d triangles" % (path, len(triangles)))


if __name__ == "__main__":
    main()
