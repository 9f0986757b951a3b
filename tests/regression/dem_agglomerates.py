#!/usr/bin/env python3
"""Agglomerates and coordination numbers (issue 8) on 1, 2 and 3 ranks.

A box 60 x 20 x 20 mm, periodic in x, cut into 1, 2 and 3 blocks along x, holds particles
that touch by 1e-3 of their radius in known groups:
  A  a ring of 30 spheres along x, open between spheres 14 and 15 and closed through the
     periodic face (every block, and the periodic images, in one agglomerate);
  B  three spheres, one of them larger, across the block boundary at x = 20 mm;
  C  two spheres near x = 45 mm;
  and three spheres alone, one of them 11 um from C (near, not touching).
Checks, at the first output: each particle's agglomerate label is the smallest id of its
group, its agglomerate_share the group's volume over all particles' (1e-12), the monitor's
count of agglomerates of two or more particles (3) and the largest share (A's), and the
contact counts (2 in the ring but 1 at its gap, 1 in C, 1-2 in B, 0 alone) -- the same on every rank count.
"""
import math
import os
import time

import h5py
import numpy as np

import common

R = 1e-3
TOUCH = 2 * R * (1 - 5e-4)  # centre distance of touching equal spheres (overlap 1e-3 R)


def layout():
    """[(x, y, z, r, group)] in file order (ids 0, 1, ...)."""
    rows = []
    # A: 30 * 2 mm = the box length; radius 1.0005 mm overlaps 1e-3 R. The second half is
    # moved on by 1.1 um: spheres 14 and 15 do not touch (a 0.1 um gap), so the ring is one
    # agglomerate only through the periodic face.
    for k in range(30):
        rows.append((0.001 + 0.002 * k + (1.1e-6 if k >= 15 else 0.0), 0.015, 0.01, 1.0005e-3, "A"))
    big = 1.5e-3
    rows.append((0.0185, 0.005, 0.01, R, "B"))
    rows.append((0.0185 + R + big - 1e-6, 0.005, 0.01, big, "B"))
    rows.append((0.0185 + R + big - 1e-6, 0.005 + big + R - 1e-6, 0.01, R, "B"))
    rows.append((0.045, 0.005, 0.01, R, "C"))
    rows.append((0.045 + TOUCH, 0.005, 0.01, R, "C"))
    rows.append((0.045 + 2 * TOUCH + 1e-5 + 2e-6, 0.005, 0.01, R, "near C"))  # an 11 um gap
    rows.append((0.032, 0.005, 0.015, R, "alone"))
    rows.append((0.008, 0.006, 0.006, R, "alone 2"))
    return rows


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    rows = layout()
    path = os.path.join(args.work, "groups.csv")
    common.write_particle_file(path, [row[:4] for row in rows])
    groups = {}
    for i, row in enumerate(rows):
        groups.setdefault(row[4], []).append(i)
    volume = np.array([4 / 3 * math.pi * r[3] ** 3 for r in rows])
    expected_label = np.zeros(len(rows))
    expected_share = np.zeros(len(rows))
    for members in groups.values():
        expected_label[members] = min(members)
        expected_share[members] = volume[members].sum() / volume.sum()
    largest = max(volume[m].sum() for m in groups.values()) / volume.sum()
    contacts_expected = {"C": 1, "near C": 0, "alone": 0, "alone 2": 0}
    for ranks in (1, 2, 3):
        run = common.run_tsunagi(args.tsunagi, args.work, "groups_%d" % ranks, [
            ("-particles", None), ("-dem_source", "file"), ("-dem_source_file", path),
            ("-dem_source_overlap", "0.01"), ("-dem_domain", "0,0,0,0.06,0.02,0.02"), ("-dem_periodic", "x"),
            ("-dem_processors", "%d,1,1" % ranks), ("-gravity", "0,0,0"), ("-dem_agglomerates", None),
            ("-max_steps", "1"), ("-quiet", None)], ranks=ranks)
        first = common.field_files(run, "particles")[0]
        with h5py.File(first, "r") as f:
            ids = np.array(f["id"]).ravel().astype(int)
            order = np.argsort(ids)
            label = np.array(f["agglomerate"]).ravel()[order]
            share = np.array(f["agglomerate_share"]).ravel()[order]
            contacts = np.array(f["contacts"]).ravel()[order]
        wrong = int(np.sum(label != expected_label))
        checks.less("%d rank(s): particles with another agglomerate label than their group's smallest id" % ranks,
                    wrong, 0.5)
        checks.less("%d rank(s): max |agglomerate share - group volume / all| / share" % ranks,
                    float(np.abs(share / expected_share - 1).max()), 1e-12)
        bad_contacts = 0
        ring = [k for k in groups["A"] if k not in (14, 15)]
        bad_contacts += int(np.sum(contacts[ring] != 2))
        for name, members in groups.items():
            if name in contacts_expected:
                bad_contacts += int(np.sum(contacts[members] != contacts_expected[name]))
        # B: the large sphere touches both small ones.
        b = groups["B"]
        bad_contacts += int(contacts[b[1]] != 2) + int(contacts[b[0]] != 1) + int(contacts[b[2]] != 1)
        bad_contacts += int(contacts[14] != 1) + int(contacts[15] != 1)  # the ring's gap
        checks.less("%d rank(s): particles with a wrong contact count" % ranks, bad_contacts, 0.5)
        monitor = common.read_csv(os.path.join(run, "monitor.csv"))
        checks.less("%d rank(s): |agglomerates of 2 or more - 3|" % ranks, abs(monitor["agglomerates"][0] - 3), 0.5)
        checks.less("%d rank(s): |largest agglomerate share / ring's - 1|" % ranks,
                    abs(monitor["largest_agglomerate_share"][0] / largest - 1), 1e-12)
    return checks.finish("Agglomerates and coordination numbers", started)


if __name__ == "__main__":
    common.main_wrapper(main)
