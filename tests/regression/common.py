"""Shared helpers of the regression scripts: run tsunagi, read its output, report checks.

Only the standard library, numpy and h5py are used, so the scripts run with Debian's
/usr/bin/python3 (the interpreter CMake registers the tests with).
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np


class TsunagiFailed(Exception):
    """A tsunagi run did not complete; the message carries its output for the log."""


def parse_arguments(description, add_arguments=None):
    """The command line every regression script shares, plus the script's own options."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--tsunagi", required=True, help="path of the tsunagi executable")
    parser.add_argument("--work", required=True,
                        help="scratch folder (created); each run gets its own subfolder")
    parser.add_argument("--report", default=None,
                        help="also write the checks and figures to this JSON file (tools/validation.py "
                             "reads it); the exit status is the same")
    if add_arguments:
        add_arguments(parser)
    args = parser.parse_args()
    args.tsunagi = os.path.abspath(args.tsunagi)
    args.work = os.path.abspath(args.work)
    _report["path"] = os.path.abspath(args.report) if args.report else None
    _report["arguments"] = sys.argv[1:]
    if not (os.path.isfile(args.tsunagi) and os.access(args.tsunagi, os.X_OK)):
        # A missing build is a test failure (status 1), not a usage error (argparse's 2).
        print("FAILED: --tsunagi %s is not an executable file" % args.tsunagi)
        sys.exit(1)
    os.makedirs(args.work, exist_ok=True)
    return args


def csv_list(values):
    """A comma-separated option value, with reals written to full precision."""
    return ",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in values)


def option_pairs(text):
    """[(option, value)] of a space-separated "-name value -name value" string (a script's
    --options); an odd count of words is refused."""
    words = text.split()
    if len(words) % 2:
        raise TsunagiFailed("--options %r: give each option with its value" % text)
    return [(words[k], words[k + 1]) for k in range(0, len(words), 2)]


def write_particle_file(path, rows, columns="x,y,z,r"):
    """A particle file for -dem_source file: the header `columns`, then one line per row of
    numbers (written to full precision). Returns the path."""
    with open(path, "w") as f:
        f.write(columns + "\n")
        for row in rows:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return path


def write_head_on_pair(path, radius, box, gap, v):
    """Two equal spheres in the middle of a cubic box of side `box`, a surface gap `gap`
    apart along x, closing at relative speed v (each at v/2)."""
    x0, x1 = 0.5 * box - radius - gap / 2, 0.5 * box + radius + gap / 2
    return write_particle_file(path, [(x0, 0.5 * box, 0.5 * box, radius, 0.5 * v, 0, 0),
                                      (x1, 0.5 * box, 0.5 * box, radius, -0.5 * v, 0, 0)], "x,y,z,r,vx,vy,vz")


# PETSc takes any command-line word that starts with '-' followed by a letter for the name
# of the next option, so an expression such as "-cos(x)" would be silently lost and the
# option left without a value. Numbers like -1.5 are fine.
_LOOKS_LIKE_OPTION = re.compile(r"^-[A-Za-z_]")


def _prepare_run(executable, work, name, options, ranks, fresh=True):
    """The fresh folder work/name (emptied: stale fields_NNNNNN.h5 files of an earlier,
    longer run would otherwise pass for the final state of this one; fresh=False keeps it,
    for a restart that continues there) and the command line, also written to its
    command.txt."""
    run_dir = os.path.join(work, name)
    if fresh and os.path.isdir(run_dir):
        shutil.rmtree(run_dir)
    os.makedirs(run_dir, exist_ok=True)
    # With `ranks`, the run goes through mpiexec (oversubscribed: CI has 2 cores).
    command = ["mpiexec", "-n", str(ranks), "--oversubscribe", executable] if ranks else [executable]
    for option, value in options:
        command.append(option)
        if value is None:
            continue
        value = str(value)
        if _LOOKS_LIKE_OPTION.match(value):
            raise ValueError("value %r of %s would be read by PETSc as an option name; "
                             "write it e.g. as '0%s'" % (value, option, value))
        command.append(value)
    command += ["-output_dir", run_dir, "-quiet"]
    with open(os.path.join(run_dir, "command.txt"), "w") as f:
        f.write(" ".join("'%s'" % c if re.search(r"[\s*()]", c) else c for c in command) + "\n")
    return run_dir, command


def run_tsunagi_refused(executable, work, name, options, timeout=300, ranks=None):
    """Runs tsunagi with `options` (as run_tsunagi, on `ranks` ranks through mpiexec if given) in
    work/name, for a case it must refuse: returns (exit status, stdout + stderr) without judging
    them."""
    _, command = _prepare_run(executable, work, name, options, ranks)
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    return result.returncode, result.stdout + result.stderr


def refused_in_one_line(executable, work, name, options, words, ranks=None):
    """Runs a case tsunagi must refuse (run_tsunagi_refused) and returns whether it was: a
    non-zero exit, exactly one "tsunagi: error:" line that contains `words`, and no PETSc
    trace; the status and the error lines are printed."""
    status, output = run_tsunagi_refused(executable, work, name, options, ranks=ranks)
    lines = [line for line in output.splitlines() if line.startswith("tsunagi: error:")]
    print("  refused (%s): status %d, %s" % (name, status, lines))
    return status != 0 and len(lines) == 1 and words in lines[0] and "PETSC ERROR" not in output


def run_tsunagi(executable, work, name, options, timeout=600, ranks=None, fresh=True):
    """Runs tsunagi with `options` (a list of (option, value) pairs; value None for a flag)
    in the fresh folder work/name (fresh=False: the folder as it is) and returns that folder.
    """
    run_dir, command = _prepare_run(executable, work, name, options, ranks, fresh)

    start = time.monotonic()
    try:
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        raise TsunagiFailed("tsunagi run '%s' did not finish within %g s\nstderr:\n%s"
                            % (name, timeout, e.stderr or ""))
    elapsed = time.monotonic() - start
    if result.returncode != 0:
        raise TsunagiFailed("tsunagi run '%s' exited with status %d\ncommand: %s\nstderr:\n%s"
                            "\nstdout (last lines):\n%s"
                            % (name, result.returncode, " ".join(command), result.stderr,
                               "\n".join(result.stdout.splitlines()[-20:])))
    # summary.json is written last, so its absence means the run stopped early even if
    # the exit status says otherwise.
    summary_path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(summary_path):
        raise TsunagiFailed("tsunagi run '%s' exited 0 but wrote no summary.json\nstderr:\n%s"
                            % (name, result.stderr))
    with open(summary_path) as f:
        summary = json.load(f)
    if summary.get("status") != "completed":
        raise TsunagiFailed("tsunagi run '%s': summary.json status is %r"
                            % (name, summary.get("status")))
    print("  run %-18s %5d steps  %6.2f s wall" % (name, summary.get("steps", -1), elapsed))
    sys.stdout.flush()
    return run_dir


def field_files(run_dir, kind="fields"):
    """The <kind>_NNNNNN.h5 files of a run (kind "fields" or "particles"), in output order."""
    files = glob.glob(os.path.join(run_dir, kind + "_*.h5"))
    files.sort(key=lambda p: int(re.search(kind + r"_(\d+)\.h5$", p).group(1)))
    if not files:
        raise TsunagiFailed("no %s_*.h5 in %s" % (kind, run_dir))
    return files


def last_particles(run_dir, keys=("position", "velocity", "radius", "id")):
    """The fields `keys` of a run's last particle output, in id order (the same on any
    number of ranks)."""
    with h5py.File(field_files(run_dir, "particles")[-1], "r") as f:
        order = np.argsort(np.array(f["id"]))
        return {k: np.array(f[k])[order] for k in keys}


def load_fields(path):
    """velocity (..., 3) at cell centres, pressure and time of one output file, with the
    array axes ordered (z,) y, x as tsunagi writes them (natural ordering)."""
    with h5py.File(path, "r") as f:
        velocity = np.array(f["velocity"], dtype=float)
        pressure = np.array(f["pressure"], dtype=float)
        t = float(np.ravel(f.attrs["time"])[0])
    return {"velocity": velocity, "pressure": pressure, "time": t, "path": path}


def load_last_fields(run_dir, expected_time=None):
    """The final state of a run; with expected_time, checks that it is the state at that
    time (so that an early stop cannot be mistaken for the end of the run)."""
    fields = load_fields(field_files(run_dir)[-1])
    if expected_time is not None and not math.isclose(fields["time"], expected_time,
                                                      rel_tol=1e-9, abs_tol=1e-12):
        raise TsunagiFailed("%s holds t = %.17g, not the end time %.17g"
                            % (fields["path"], fields["time"], expected_time))
    return fields


def xdmf_times(path):
    """The output times of an XDMF index and, for each, the uniform grids shown then, as
    (time, [Grid elements]): a temporal collection's children are uniform grids or spatial
    collections of them (case.xmf), their Time given by the child or by its collection."""
    import xml.etree.ElementTree as ET
    temporal = ET.parse(path).find("Domain/Grid")
    if temporal is None or temporal.get("CollectionType") != "Temporal":
        raise TsunagiFailed("%s: the domain's grid is not a temporal collection" % path)
    steps = []
    for child in temporal.findall("Grid"):
        time_element = child.find("Time")
        if time_element is None:
            raise TsunagiFailed("%s: a grid of the temporal collection has no Time" % path)
        if child.get("GridType") == "Collection":
            grids = child.findall("Grid")
        else:
            grids = [child]
        steps.append((float(time_element.get("Value")), grids))
    return steps


def xdmf_problems(run_dir, index):
    """What is wrong with the XDMF index run_dir/index, as a list of messages (empty: all
    right): every HDF DataItem names an existing dataset of exactly its Dimensions, with
    finite values, in a file whose `time` attribute is the grid's time; every XML DataItem
    holds as many values as its Dimensions say; attributes agree with the topology (cell
    data on a co-rectilinear mesh: the node counts - 1; point data on a Polyvertex grid:
    NumberOfElements rows; cell data on a Polyline grid of 2-node segments (the contacts):
    NumberOfElements rows, its connectivity NumberOfElements x 2 node numbers within its
    geometry, 2 NumberOfElements points; vectors 3 components). A Polyline grid of no
    segments has no DataItems and no attributes."""
    path = os.path.join(run_dir, index)
    problems = []
    for t, grids in xdmf_times(path):
        for grid in grids:
            where = "%s t=%g %s" % (index, t, grid.get("Name"))
            topology = grid.find("Topology")
            kind = topology.get("TopologyType") if topology is not None else None
            if kind in ("2DCoRectMesh", "3DCoRectMesh"):
                nodes = tuple(int(v) for v in topology.get("Dimensions").split())
                points = tuple(n - 1 for n in nodes)  # cell data
                if len(nodes) != int(kind[0]):
                    problems.append("%s: %s with Dimensions %s" % (where, kind, nodes))
            elif kind == "Polyvertex":
                points = (int(topology.get("NumberOfElements")),)
            elif kind == "Polyline":
                points = (int(topology.get("NumberOfElements")),)
                if topology.get("NodesPerElement") != "2":
                    problems.append("%s: Polyline of %s nodes per element" % (where, topology.get("NodesPerElement")))
                if points == (0,):
                    if grid.findall(".//DataItem") or grid.findall("Attribute"):
                        problems.append("%s: a Polyline grid of no segments with data items" % where)
                    continue
            else:
                problems.append("%s: topology %s is not one tsunagi writes" % (where, kind))
                continue
            expected = {}  # DataItem -> the shape its place in the grid asks for
            geometry = grid.find("Geometry")
            if kind == "Polyvertex":
                items = geometry.findall("DataItem")
                if geometry.get("GeometryType") != "XYZ" or len(items) != 1:
                    problems.append("%s: Polyvertex geometry is not one XYZ DataItem" % where)
                for item in items:
                    expected[item] = points + (3,)
            elif kind == "Polyline":
                items = geometry.findall("DataItem")
                connectivity = topology.findall("DataItem")
                if geometry.get("GeometryType") != "XYZ" or len(items) != 1 or len(connectivity) != 1:
                    problems.append("%s: Polyline without one XYZ geometry and one connectivity DataItem" % where)
                for item in items:
                    expected[item] = (2 * points[0], 3)
                for item in connectivity:
                    expected[item] = points + (2,)
                    if item.get("NumberType") != "Int":
                        problems.append("%s: connectivity of NumberType %s" % (where, item.get("NumberType")))
            else:
                items = geometry.findall("DataItem")
                if len(items) != 2:
                    problems.append("%s: ORIGIN/spacing geometry has %d DataItems" % (where, len(items)))
                for item in items:
                    expected[item] = (len(nodes),)
            for attribute in grid.findall("Attribute"):
                center = "Node" if kind == "Polyvertex" else "Cell"
                if attribute.get("Center") != center:
                    problems.append("%s: %s is centred at %s, not %s" % (where, attribute.get("Name"),
                                                                       attribute.get("Center"), center))
                vector = attribute.get("AttributeType") == "Vector"
                for item in attribute.findall("DataItem"):
                    expected[item] = points + ((3,) if vector else ())
            for item, shape in expected.items():
                stated = tuple(int(v) for v in item.get("Dimensions").split())
                if stated != shape:
                    problems.append("%s: DataItem %s states %s, the topology asks for %s"
                                    % (where, item.text.strip(), stated, shape))
                if item.get("Format") == "XML":
                    values = item.text.split()
                    if len(values) != int(np.prod(stated)):
                        problems.append("%s: XML DataItem with %d values for Dimensions %s"
                                        % (where, len(values), stated))
                    continue
                if item.get("Format") != "HDF":
                    problems.append("%s: DataItem format %s" % (where, item.get("Format")))
                    continue
                file_name, dataset = item.text.strip().split(":")
                file_path = os.path.join(run_dir, file_name)
                if not os.path.isfile(file_path):
                    problems.append("%s: missing file %s" % (where, file_name))
                    continue
                with h5py.File(file_path, "r") as f:
                    if dataset not in f:
                        problems.append("%s: %s has no %s" % (where, file_name, dataset))
                        continue
                    if f[dataset].shape != stated:
                        problems.append("%s: %s:%s has shape %s, the index says %s"
                                        % (where, file_name, dataset, f[dataset].shape, stated))
                    elif not np.all(np.isfinite(f[dataset][...])):
                        problems.append("%s: %s:%s has non-finite values" % (where, file_name, dataset))
                    elif item.get("NumberType") == "Int":
                        values = np.array(f[dataset])
                        if f[dataset].dtype.itemsize != int(item.get("Precision")) or values.dtype.kind not in "iu":
                            problems.append("%s: %s:%s holds %s, the index says Int of %s bytes"
                                            % (where, file_name, dataset, f[dataset].dtype, item.get("Precision")))
                        elif values.size and (values.min() < 0 or values.max() >= 2 * points[0]):
                            problems.append("%s: %s:%s has node numbers outside 0..%d"
                                            % (where, file_name, dataset, 2 * points[0] - 1))
                    file_time = float(np.ravel(f.attrs["time"])[0])
                    if abs(file_time - t) > 1e-12 * max(1.0, abs(t)):
                        problems.append("%s: %s holds t = %.17g" % (where, file_name, file_time))
    return problems


def read_csv(path):
    """A CSV file with a header row as {column: numpy array}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise TsunagiFailed("%s is empty" % path)
    header = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in row] for row in rows[1:] if row], dtype=float)
    if data.size == 0:
        raise TsunagiFailed("%s has a header but no rows" % path)
    return {name: data[:, c] for c, name in enumerate(header)}


def _plotlib():
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                    "tools"))
    import plotlib
    return plotlib


def reference_table(name):
    """validation/reference/NAME as {column: numpy array} (text columns as strings); a missing
    or unreadable table fails the test, naming it."""
    plotlib = _plotlib()
    try:
        return plotlib.reference_table(name)
    except plotlib.ReferenceMissing as e:
        raise TsunagiFailed(str(e))


def print_table(headers, rows):
    """A plain fixed-width table (numbers formatted by the caller)."""
    widths = [max(len(str(h)), *(len(str(r[c])) for r in rows)) for c, h in enumerate(headers)]
    line = "  ".join("%-*s" % (w, h) for w, h in zip(widths, headers))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join("%-*s" % (w, v) for w, v in zip(widths, r)))
    sys.stdout.flush()


# What --report asks for: the JSON file's path, the script's arguments, and the Checks whose
# records go into it (the last one made; every script makes one).
_report = {"path": None, "arguments": [], "checks": None}


def _plain(value):
    """numpy scalars and arrays as plain JSON numbers and lists (a non-finite number as None)."""
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    value = float(value)
    return value if math.isfinite(value) else None


def _write_report(title, checks, wall_time, error=None):
    """The --report file: the script, its arguments, each check (name, value, relation,
    tolerance, unit, passed), the figures recorded, and the error that stopped the script if one
    did (then it fails, whatever its checks so far say)."""
    records = checks.records if checks else []
    report = {"script": os.path.basename(sys.argv[0]), "arguments": _report["arguments"], "title": title,
              "wall_time_s": wall_time, "error": error,
              "passed": error is None and bool(records) and all(r["passed"] for r in records),
              "checks": records, "figures": checks.figures if checks else []}
    with open(_report["path"], "w") as f:
        json.dump(report, f, indent=1)
    _report["path"] = None  # written once


class Checks:
    """Collects measured-versus-tolerance comparisons and turns them into the exit status (and,
    with --report, into the report file)."""

    def __init__(self):
        self.rows = []
        self.records = []
        self.figures = []
        _report["checks"] = self

    def _record(self, name, measured, relation, tolerance, unit, ok):
        self.rows.append((name, "%.4g%s" % (measured, unit), "%s %.4g%s" % (relation, tolerance, unit),
                          "pass" if ok else "FAIL"))
        self.records.append({"name": name, "value": _plain(measured), "relation": relation,
                             "tolerance": _plain(tolerance), "unit": unit.strip(), "passed": ok})
        return ok

    def less(self, name, measured, tolerance, unit=""):
        """Passes when measured < tolerance (NaN fails)."""
        return self._record(name, measured, "<", tolerance, unit, bool(measured < tolerance))

    def at_least(self, name, measured, threshold, unit=""):
        """Passes when measured >= threshold (NaN fails)."""
        return self._record(name, measured, ">=", threshold, unit, bool(measured >= threshold))

    def figure(self, name, title, xlabel, ylabel, series, xscale="linear", yscale="linear", png=None):
        """Records a plot of the case for the report (tools/validation.py draws it with
        tools/plotlib.py): `series` is a list of (label, x, y, style), style a matplotlib format
        string ('-' the code's values, 'o' reference data, drawn as open markers, '--' a closed
        form). With `png`, also draws it there now (needs matplotlib)."""
        spec = {"name": name, "title": title, "xlabel": xlabel, "ylabel": ylabel, "xscale": xscale,
                "yscale": yscale, "series": [{"label": label, "x": _plain(np.ravel(x)), "y": _plain(np.ravel(y)),
                                              "style": style} for label, x, y, style in series]}
        self.figures.append(spec)
        if png:
            print("  plot: %s" % _plotlib().draw_figure(spec, png))

    def finish(self, title, started):
        print()
        print(title)
        print_table(("check", "measured", "tolerance", "result"), self.rows)
        failed = [r[0] for r in self.rows if r[3] != "pass"]
        print()
        print("wall time %.1f s" % (time.monotonic() - started))
        if _report["path"]:
            _write_report(title, self, time.monotonic() - started)
        if failed:
            print("FAILED: %s" % "; ".join(failed))
            return 1
        print("PASSED (%d checks)" % len(self.rows))
        return 0


def main_wrapper(main):
    """Runs main() and turns a failed tsunagi run into exit status 1 with its output (and, with
    --report, into a report that names the error)."""
    started = time.monotonic()
    try:
        status = main()
    except TsunagiFailed as e:
        print("FAILED: %s" % e)
        status = 1
        if _report["path"]:
            _write_report(None, _report["checks"], time.monotonic() - started, error=str(e))
    except Exception as e:
        if _report["path"]:
            _write_report(None, _report["checks"], time.monotonic() - started,
                          error="%s: %s" % (type(e).__name__, e))
        raise
    sys.exit(status)
