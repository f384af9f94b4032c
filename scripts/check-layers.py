#!/usr/bin/env python3
"""Fails if a file includes a layer it must not; scripts/test.sh runs it.

core/ knows no middleware and its folders depend one way: model -> control ->
analysis -> sim -> scenario -> run, and study on analysis, scenario and run.

runtime/ is three layers: protocol (the run's rules and vocabulary: messages,
topics, lifecycle, lockstep gate, roster; no middleware, no process) ->
transport (the middleware seam and its two implementations, transport/cyclone/
and transport/fastdds/, the only code that names a vendor's headers, neither
naming the other) -> process (a node's participant and event loop, options,
signals, logs)."""
import re
import subprocess
import sys

CORE_ORDER = ["model", "control", "analysis", "sim", "scenario", "run", "study"]
# What each core folder may include besides itself; analysis is not below sim.
CORE_ALLOWED = {
    "model": {"model"},
    "control": {"model", "control"},
    "analysis": {"model", "control", "analysis"},
    "sim": {"model", "control", "sim"},
    "scenario": {"model", "control", "sim", "scenario"},
    "run": {"model", "control", "sim", "scenario", "run"},
    # Studies over many scenarios: the analysis of each (stability maps), their runs (campaigns).
    "study": {"model", "control", "analysis", "sim", "scenario", "run", "study"},
}
CORE_FORBIDDEN = re.compile(r'#include\s*[<"](dds/|idl/|runtime/|fastdds/|fastrtps/)')
CORE_INCLUDE = re.compile(r'#include\s*"core/([a-z_]+)/')

RUNTIME_ORDER = ["protocol", "transport", "process"]
# What each runtime part may include of runtime/ besides itself (every part may include core/).
RUNTIME_ALLOWED = {
    "protocol": {"protocol"},
    "transport": {"protocol", "transport"},
    "transport/cyclone": {"protocol", "transport", "transport/cyclone"},
    "transport/fastdds": {"protocol", "transport", "transport/fastdds"},
    "process": {"protocol", "transport", "process"},
}
VENDOR = re.compile(r'#include\s*[<"](dds/|fastdds/|fastrtps/|fastcdr/)')
VENDOR_ALLOWED = {"transport/cyclone": ("dds/",), "transport/fastdds": ("fastdds/", "fastrtps/", "fastcdr/")}
RUNTIME_INCLUDE = re.compile(r'#include\s*"runtime/([a-z_/]+)/[a-z_]+\.hpp"')


def tracked(folder):
    return subprocess.run(["git", "ls-files", folder], capture_output=True, text=True, check=True).stdout.split()


def lines(path):
    with open(path) as f:
        yield from enumerate(f, start=1)


def check_core(problems):
    files = tracked("core/")
    for path in files:
        folder = path.split("/")[1]
        if folder not in CORE_ALLOWED:
            if path.endswith((".cpp", ".hpp")):
                problems.append(f"{path}: core/{folder} is not one of {', '.join(CORE_ORDER)}")
            continue
        for number, line in lines(path):
            if CORE_FORBIDDEN.search(line):
                problems.append(f"{path}:{number}: core includes middleware: {line.strip()}")
            m = CORE_INCLUDE.search(line)
            if m and m.group(1) not in CORE_ALLOWED[folder]:
                problems.append(f"{path}:{number}: core/{folder} includes core/{m.group(1)} "
                                f"(allowed: {', '.join(sorted(CORE_ALLOWED[folder]))})")
    return len(files)


def runtime_part(path):
    """'protocol', 'transport', 'transport/cyclone', 'transport/fastdds' or 'process'; None for others."""
    parts = path.split("/")[1:-1]
    if parts[:2] in (["transport", "cyclone"], ["transport", "fastdds"]):
        return "/".join(parts[:2])
    return parts[0] if parts and parts[0] in RUNTIME_ORDER else None


def check_runtime(problems):
    files = [p for p in tracked("runtime/") if p.endswith((".cpp", ".hpp", ".cpp.in"))]
    for path in files:
        part = runtime_part(path)
        if part is None:
            problems.append(f"{path}: runtime/ holds only {', '.join(RUNTIME_ORDER)}")
            continue
        for number, line in lines(path):
            vendor = VENDOR.search(line)
            if vendor and not vendor.group(1).startswith(VENDOR_ALLOWED.get(part, ())):
                problems.append(f"{path}:{number}: runtime/{part} includes a middleware's header: {line.strip()}")
            m = RUNTIME_INCLUDE.search(line)
            if m and m.group(1) not in RUNTIME_ALLOWED[part]:
                problems.append(f"{path}:{number}: runtime/{part} includes runtime/{m.group(1)} "
                                f"(allowed: {', '.join(sorted(RUNTIME_ALLOWED[part]))})")
    return len(files)


def main():
    problems = []
    core = check_core(problems)
    runtime = check_runtime(problems)
    if problems:
        print("check-layers:", *problems, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print(f"check-layers: {core} core files keep to {' -> '.join(CORE_ORDER)}; "
          f"{runtime} runtime files keep to {' -> '.join(RUNTIME_ORDER)}")


if __name__ == "__main__":
    main()
