#!/usr/bin/env python3
"""Findings of the fuzzers (tests/fuzz/) that no other bad-input script covers, kept as cases.

Particle files (-dem_source file) as people save them by mistake, each run for one step:
1. a spreadsheet's "CSV UTF-8" (a byte-order mark before the header) runs, with its particle;
2. a UTF-16 file is refused, naming the NUL bytes and UTF-16, exactly one error line;
3. a control byte in a field is refused with the byte written as \\xNN (it would otherwise
   reach the terminal raw), exactly one error line.
"""
import os
import time

import common

SCENE = [("-particles", None), ("-dem_domain", "0,0,0,0.01,0.01,0.01"), ("-dem_source", "file"),
         ("-dem_density", "2500"), ("-dem_young", "5e6"), ("-end_time", "1"), ("-max_steps", "1")]
TEXT = "x,y,z,r\n0.005,0.004,0.006,0.001\n"
REFUSED = [
    ("utf16.csv", TEXT.encode("utf-16"), ("line 1", "NUL byte", "UTF-16")),
    ("control.csv", b"x,y,z,r\n0.005,\x1b[31m,0.005,0.001\n", ("line 2", "'\\x1b[31m' is not a finite number")),
]


def main():
    args = common.parse_arguments(__doc__)
    started = time.monotonic()
    checks = common.Checks()
    path = os.path.join(args.work, "file_bom.csv")
    with open(path, "wb") as f:
        f.write(b"\xef\xbb\xbf" + TEXT.encode())
    run = common.run_tsunagi(args.tsunagi, args.work, "bom", SCENE + [("-dem_source_file", path)])
    particles = common.last_particles(run)
    checks.less("byte-order mark: particles read besides 1", abs(len(particles["radius"]) - 1), 0.5)
    checks.less("byte-order mark: |y - 0.004| (m)", abs(particles["position"][0][1] - 0.004), 1e-4)
    for name, data, phrases in REFUSED:
        path = os.path.join(args.work, "file_" + name)
        with open(path, "wb") as f:
            f.write(data)
        rc, output = common.run_tsunagi_refused(args.tsunagi, args.work, name, SCENE + [("-dem_source_file", path)])
        errors = [line for line in output.splitlines() if line.startswith("tsunagi: error:")]
        ok = rc != 0 and len(errors) == 1 and all(p in errors[0] for p in phrases)
        print("  %-12s exit %d: %s" % (name, rc, errors[0][:140] if errors else output[-400:]))
        checks.less("%s refused with one message naming %s (0 = as expected)" % (name, ", ".join(phrases)),
                    0 if ok else 1, 0.5)
    return checks.finish("Fuzz findings stay fixed", started)


if __name__ == "__main__":
    common.main_wrapper(main)
