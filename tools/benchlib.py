"""What the benchmark scripts share: a timed run of tsunagi, the table files, and the standard
error of a correlated series."""
import csv
import math
import os
import subprocess
import time

import numpy as np


def timed(command, log_path):
    """Runs `command` (a list) as a whole process with its output in log_path; returns its wall
    and CPU seconds (user + system of the run and the processes it waited for, os.wait4:
    other work on the machine changes the CPU time far less than the wall time). Raises
    SystemExit naming the log if the run fails."""
    with open(log_path, "w") as log:
        start = time.monotonic()
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(process.pid, 0)
        wall = time.monotonic() - start
    if status != 0:
        raise SystemExit("run failed (see %s): %s" % (log_path, " ".join(command)))
    return wall, usage.ru_utime + usage.ru_stime


def timed_run(command, folder):
    """Runs tsunagi's `command` (a list; -output_dir folder and -quiet appended) with its output
    in folder/log.txt; returns its CPU time (timed())."""
    os.makedirs(folder, exist_ok=True)
    return timed(list(command) + ["-output_dir", folder, "-quiet"], os.path.join(folder, "log.txt"))[1]


def write_tables(out, stem, header, rows, notes=""):
    """out/stem.csv and out/stem.md (a Markdown table, then `notes`) from rows of strings."""
    with open(os.path.join(out, stem + ".csv"), "w") as f:
        csv.writer(f).writerows([header] + rows)
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
        for row in rows:
            f.write("| " + " | ".join(row) + " |\n")
        f.write(notes)
    return os.path.join(out, stem + ".md")


def batch_error(x, batches=8):
    """Standard error of the mean of a correlated series from batch means (nan when the
    series has fewer than two values per batch)."""
    n = len(x) // batches
    if n < 2:
        return float("nan")
    means = [np.mean(x[i * n:(i + 1) * n]) for i in range(batches)]
    return float(np.std(means, ddof=1) / math.sqrt(batches))


def argument_parser(description):
    """The arguments every benchmark takes: --tsunagi, --work, --out (default: --work)."""
    import argparse
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--tsunagi", required=True, help="the tsunagi executable")
    parser.add_argument("--work", required=True, help="scratch folder, a subfolder per run")
    parser.add_argument("--out", default=None, help="where the tables and plots go (default: --work)")
    return parser
