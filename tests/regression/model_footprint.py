#!/usr/bin/env python3
"""What adding a contact model costs: the adhesive normal laws jkr and dmt live in src/dem/contact/ alone.

A contact model is its struct, one registration line and its test (issue 30). This checks it
for the two laws added last, JKR and DMT (src/dem/contact/jkr.h, dmt.h): in the code (src/,
app/, tools/, cmake/ and the CMake files) every file that names them (their type, header or
registered name) is under src/dem/contact/; the registry holds one line for each; no file
outside src/dem/contact/ includes their headers. Tests (tests/) and documentation (docs/,
README) may name them. A solver that needs a branch on the model's name, or a loop written
for one model, fails here.
"""
import os
import re
import time

import common

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CODE = ("src", "app", "tools", "cmake")
SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".py", ".cmake", ".txt", ".sh")
MODELS = {"jkr": re.compile(r"\bjkr(\.h)?\b|JkrNormal", re.IGNORECASE),
          "dmt": re.compile(r"\bdmt(\.h)?\b|DmtNormal", re.IGNORECASE)}
HOME = "src/dem/contact/"


def code_files():
    for top in CODE:
        for folder, _, names in os.walk(os.path.join(ROOT, top)):
            for name in names:
                if name.endswith(SUFFIXES):
                    yield os.path.relpath(os.path.join(folder, name), ROOT)
    yield "CMakeLists.txt"


def main():
    args = common.parse_arguments(__doc__.splitlines()[0])
    started = time.monotonic()
    checks = common.Checks()
    files = list(code_files())
    assert len(files) > 100, "found only %d code files under %s" % (len(files), ROOT)
    texts = {path: open(os.path.join(ROOT, path), encoding="utf-8", errors="replace").read() for path in files}
    registry = texts[HOME + "registry.cpp"]
    for model, pattern in MODELS.items():
        naming = sorted(path for path, text in texts.items() if pattern.search(text))
        outside = [path for path in naming if not path.startswith(HOME)]
        print("  %s: named in %s" % (model, ", ".join(naming)))
        if outside:
            print("  %s: named outside %s: %s" % (model, HOME, ", ".join(outside)))
        checks.less("%s: code files outside %s that name it" % (model, HOME), len(outside), 1)
        lines = [line for line in registry.splitlines() if re.search(r'Entry<\w+>\("%s"\)' % model, line)]
        checks.less("%s: |registration lines - 1| in registry.cpp" % model, abs(len(lines) - 1), 1)
    return checks.finish("A contact model's footprint: jkr and dmt", started)


if __name__ == "__main__":
    common.main_wrapper(main)
