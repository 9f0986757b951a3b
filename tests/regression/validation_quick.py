#!/usr/bin/python3
"""The validation report's short subset: tools/validation.py --quick writes a report with every case PASS.

Runs `tools/validation.py --quick` (a few validation cases at a small size, each a regression
script run with --report) into the scratch folder and checks what it wrote: its exit status,
report.md with a summary row per case of the quick subset, each marked PASS, every picture
report.md shows present, and report.json agreeing.
"""
import json
import os
import re
import subprocess
import sys
import time

import common

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(HERE, "..", "..", "tools", "validation.py")


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    output = os.path.join(args.work, "report")
    listed = subprocess.run([sys.executable, VALIDATION, "--quick", "--list"], stdout=subprocess.PIPE, text=True,
                            check=True).stdout
    expected = [line.split()[0] for line in listed.splitlines() if line and not line[0].isspace()]
    result = subprocess.run([sys.executable, VALIDATION, "--quick", "--tsunagi", args.tsunagi, "--output", output,
                             "--work", os.path.join(args.work, "runs")], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, timeout=600)
    print(result.stdout)
    checks.less("tools/validation.py --quick: exit status", result.returncode, 0.5)
    path = os.path.join(output, "report.md")
    if not os.path.isfile(path):
        raise common.TsunagiFailed("tools/validation.py --quick wrote no %s" % path)
    with open(path) as f:
        text = f.read()
    # Summary rows: | [name](#name) | reference | checks | nearest | **PASS** | time |
    rows = dict(re.findall(r"^\| \[(\w+)\]\(#\w+\) \|.*\| \*\*(PASS|FAIL)\*\* \|[^|]*\|$", text, re.M))
    checks.less("report.md: quick cases without a summary row (of %d)" % len(expected),
                sum(1 for name in expected if name not in rows), 0.5)
    checks.less("report.md: cases not PASS", sum(1 for v in rows.values() if v != "PASS"), 0.5)
    pictures = re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
    checks.at_least("report.md: pictures (a checks chart per case at least)", len(pictures), len(expected))
    checks.less("report.md: pictures missing", sum(1 for p in pictures if not os.path.isfile(os.path.join(output, p))),
                0.5)
    with open(os.path.join(output, "report.json")) as f:
        summary = json.load(f)
    checks.less("report.json: cases other than report.md's PASS rows",
                sum(1 for c in summary["cases"] if not c["passed"] or rows.get(c["case"]) != "PASS")
                + abs(len(summary["cases"]) - len(rows)), 0.5)
    return checks.finish("Validation report, --quick subset (%s)" % ", ".join(expected), started)


if __name__ == "__main__":
    common.main_wrapper(main)
