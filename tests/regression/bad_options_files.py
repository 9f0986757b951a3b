#!/usr/bin/env python3
"""Options files PETSc cannot read are refused before it reads them: one line
"tsunagi: error: ..." from the first rank only, a non-zero exit status (not a signal), and no
PETSc traceback. A file that includes itself used to overflow the stack; a folder, a
byte-order mark, UTF-16, binary bytes, YAML nested too deep or multiplied by its aliases
ended in a traceback from inside PetscInitialize.

A list option (probes, walls) given twice in one layer, two files or twice on the command
line, is refused: the second would drop the first's items.

Then what must keep working: a file that includes another (no cycle), an option given twice
(the later value used, with one note saying so), the command line's probe line replacing a
file's (the usual override, with a note), and six of the examples for one step.
"""
import os
import random
import time

import common

# Name -> content of the files the cases read ({w}: the scratch folder).
FILES = {
    "self.opts": "-options_file {w}/self.opts\n",
    "a.opts": "-max_steps 1\n-options_file {w}/b.opts\n",
    "b.opts": "-options_file {w}/a.opts\n",
    "bom.opts": "\ufeff-fluid_viscosity 0.01\n",
    "nested.opts": "-fluid_viscosity 0.01\n-options_file {w}/inner.opts\n",
    "inner.opts": "-max_steps 1  # included from nested.opts\n",
    "viscosity.opts": "-fluid_viscosity 0.01\n-max_steps 1\n",
    "probe.opts": "-probe_line a,0,0.5,0,1,0.5,0,5\n-max_steps 1\n",
    "probes.opts": "-probe_line a,0,0.5,0,1,0.5,0,5\n-probe_line b,0.5,0,0,0.5,1,0,5\n",
    "deep.yaml": "".join("  " * k + "level%d:\n" % k for k in range(30)) + "  " * 30 + "x: 1\n",
    # Each level a mapping of nine aliases of the one before: 9^9 options for PETSc to set.
    "laughs.yaml": "l0: &l0 {x: lol}\n" + "".join(
        "l%d: &l%d {%s}\n" % (k, k, ", ".join("%s: *l%d" % (c, k - 1) for c in "abcdefghi")) for k in range(1, 10)),
    "loop_a.yaml": "$$more: !include {w}/loop_b.yaml\n",
    "loop_b.yaml": "$$more: !include {w}/loop_a.yaml\n",
    "steps.yaml": "max_steps: 1\nfluid:\n  viscosity: 0.01\n",
}
BINARY = {
    "utf16.opts": "-fluid_viscosity 0.01\n".encode("utf-16"),        # with its byte-order mark
    "utf16le.opts": "-fluid_viscosity 0.01\n".encode("utf-16-le"),   # without
    "garbage.opts": random.Random(2026).randbytes(512),
}

# (name, options, the message fragment, ranks)
REFUSED = [
    ("file including itself", ["-options_file", "{w}/self.opts"],
     "options files include each other: {w}/self.opts \u2192 {w}/self.opts", None),
    ("two files including each other", ["-options_file", "{w}/a.opts"],
     "options files include each other: {w}/a.opts \u2192 {w}/b.opts \u2192 {w}/a.opts", None),
    ("a folder", ["-options_file", "{w}"], "options file '{w}' given to -options_file is a folder", None),
    ("UTF-8 byte-order mark", ["-options_file", "{w}/bom.opts"], "remove the byte-order mark", None),
    ("UTF-16", ["-options_file", "{w}/utf16.opts"], "utf16.opts' is UTF-16 text", None),
    ("UTF-16 without a byte-order mark", ["-options_file", "{w}/utf16le.opts"],
     "is not plain text: it has a NUL byte at line 1, byte offset 1", None),
    ("binary garbage", ["-options_file", "{w}/garbage.opts"], "garbage.opts' is not ", None),  # plain text or UTF-8
    ("YAML nested 30 deep", ["-options_file_yaml", "{w}/deep.yaml"], "nests more than 16 levels deep", None),
    ("YAML billion laughs", ["-options_file_yaml", "{w}/laughs.yaml"], "billion laughs", None),
    ("YAML files including each other", ["-options_file_yaml", "{w}/loop_a.yaml"],
     "include each other: {w}/loop_a.yaml \u2192 {w}/loop_b.yaml \u2192 {w}/loop_a.yaml", None),
    ("two probe lines in a file", ["-options_file", "{w}/probes.opts"],
     "-probe_line is given twice in the options files ({w}/probes.opts line 1, then {w}/probes.opts line 2)", None),
    ("two probe lines on the command line", ["-probe_line", "a,0,0.5,0,1,0.5,0,5", "-probe_line", "b,0.5,0,0,0.5,1,0,5"],
     "-probe_line is given twice on the command line", None),
    ("2 ranks: file including itself", ["-options_file", "{w}/self.opts"],
     "options files include each other: {w}/self.opts \u2192 {w}/self.opts", 2),
    ("2 ranks: binary garbage", ["-options_file", "{w}/garbage.opts"], "garbage.opts' is not ", 2),
]

# (name, options, a line the output must hold ("" for none), ranks)
ACCEPTED = [
    ("a file including another", ["-options_file", "{w}/nested.opts"], "", None),
    ("a YAML file", ["-options_file_yaml", "{w}/steps.yaml"], "", None),
    ("an option given twice", ["-options_file", "{w}/viscosity.opts", "-fluid_viscosity", "1e-3"],
     "tsunagi: note: -fluid_viscosity given twice: 0.01 ({w}/viscosity.opts line 1) then 1e-3 (command line); "
     "using 1e-3", None),
    ("the command line's probe line over a file's", ["-options_file", "{w}/probe.opts", "-probe_line",
                                                      "b,0.5,0,0,0.5,1,0,5"],
     "tsunagi: note: -probe_line given twice: a,0,0.5,0,1,0.5,0,5 ({w}/probe.opts line 1) then b,0.5,0,0,0.5,1,0,5 "
     "(command line); using b,0.5,0,0,0.5,1,0,5", None),
    ("2 ranks: an option given twice", ["-options_file", "{w}/viscosity.opts", "-fluid_viscosity", "1e-3"],
     "tsunagi: note: -fluid_viscosity given twice", 2),
    ("example cavity.opts", ["-options_file", "{examples}/cavity.opts", "-max_steps", "1"], "", None),
    ("example rotating_drum.opts", ["-options_file", "{examples}/rotating_drum.opts", "-max_steps", "1"], "", None),
    ("example cylinder_re20.opts", ["-options_file", "{examples}/cylinder_re20.opts", "-max_steps", "1"], "", None),
    ("example jet_bed_tube.opts", ["-options_file", "{examples}/jet_bed_tube.opts", "-max_steps", "1"], "", None),
    ("example plate_drag.opts", ["-options_file", "{examples}/plate_drag.opts", "-max_steps", "1"], "", None),
    ("example silo_discharge.opts", ["-options_file", "{examples}/silo_discharge.opts", "-dem_wall_mesh1_file",
                                     "{examples}/silo.stl", "-max_steps", "1"], "", None),
]


def write_files(work):
    for name, text in FILES.items():
        with open(os.path.join(work, name), "w", encoding="utf-8") as f:
            f.write(text.replace("{w}", work))
    for name, data in BINARY.items():
        with open(os.path.join(work, name), "wb") as f:
            f.write(data)


def run(args, name, options, ranks):
    """(exit status, output) of one run in its own folder under the scratch folder."""
    examples = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples")
    options = [o.replace("{w}", args.work).replace("{examples}", os.path.normpath(examples)) for o in options]
    pairs = [(o, None) for o in options]  # the words as they are, in order
    folder = "runs/" + name.replace(" ", "_").replace(":", "")
    status, out = common.run_tsunagi_refused(args.tsunagi, args.work, folder, pairs, timeout=120, ranks=ranks)
    print("  %-36s exit %3d: %s" % (name, status, (out.strip().splitlines() or [""])[0][:120]))
    return status, out


def main():
    args = common.parse_arguments(__doc__)
    started = time.monotonic()
    checks = common.Checks()
    write_files(args.work)
    for name, options, fragment, ranks in REFUSED:
        status, out = run(args, name, options, ranks)
        fragment = fragment.replace("{w}", args.work)
        errors = [line for line in out.splitlines() if line.startswith("tsunagi: error: ")]
        # A signal shows as a negative status, or through mpiexec as 128 + the signal.
        ok = 0 < status < 128 and len(errors) == 1 and fragment in errors[0] and "PETSC ERROR" not in out
        if not ok:
            print("    expected one error line with %r, exit 1..127, no PETSc traceback; output:\n%s" % (fragment, out))
        checks.less(name + " (0 = refused as expected)", 0 if ok else 1, 0.5)
    for name, options, line, ranks in ACCEPTED:
        status, out = run(args, name, options, ranks)
        line = line.replace("{w}", args.work)
        notes = [l for l in out.splitlines() if l.startswith("tsunagi: note: ")]
        ok = status == 0 and "PETSC ERROR" not in out and (not line or (len(notes) == 1 and notes[0].startswith(line)))
        if not ok:
            print("    expected exit 0%s; output:\n%s" % (" and the one line %r" % line if line else "", out))
        checks.less(name + " (0 = ran as expected)", 0 if ok else 1, 0.5)
    return checks.finish("Options files PETSc cannot read are refused with one clear line", started)


if __name__ == "__main__":
    common.main_wrapper(main)
