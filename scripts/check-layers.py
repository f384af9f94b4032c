#!/usr/bin/env python3
"""Fails if a core/ file includes a folder it must not (the folders depend
one way: model -> control -> analysis -> sim -> scenario -> run, and study on
analysis and scenario both) or anything
of DDS or the generated IDL types (core/ knows no middleware). scripts/test.sh
runs it."""
import re
import subprocess
import sys

ORDER = ["model", "control", "analysis", "sim", "scenario", "run", "study"]
# What each folder may include besides itself; analysis is not below sim.
ALLOWED = {
    "model": {"model"},
    "control": {"model", "control"},
    "analysis": {"model", "control", "analysis"},
    "sim": {"model", "control", "sim"},
    "scenario": {"model", "control", "sim", "scenario"},
    "run": {"model", "control", "sim", "scenario", "run"},
    # Studies over many scenarios (stability maps): the analysis of each.
    "study": {"model", "control", "analysis", "sim", "scenario", "study"},
}
FORBIDDEN = re.compile(r'#include\s*[<"](dds/|idl/|runtime/|fastdds/|fastrtps/)')
INCLUDE = re.compile(r'#include\s*"core/([a-z_]+)/')


def main():
    files = subprocess.run(["git", "ls-files", "core/"], capture_output=True, text=True, check=True).stdout.split()
    problems = []
    for path in files:
        folder = path.split("/")[1]
        if folder not in ALLOWED:
            if path.endswith((".cpp", ".hpp")):
                problems.append(f"{path}: core/{folder} is not one of {', '.join(ORDER)}")
            continue
        with open(path) as f:
            for number, line in enumerate(f, start=1):
                if FORBIDDEN.search(line):
                    problems.append(f"{path}:{number}: core includes middleware: {line.strip()}")
                m = INCLUDE.search(line)
                if m and m.group(1) not in ALLOWED[folder]:
                    problems.append(f"{path}:{number}: core/{folder} includes core/{m.group(1)} "
                                    f"(allowed: {', '.join(sorted(ALLOWED[folder]))})")
    if problems:
        print("check-layers:", *problems, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print(f"check-layers: {len(files)} core files keep to {' -> '.join(ORDER)}")


if __name__ == "__main__":
    main()
