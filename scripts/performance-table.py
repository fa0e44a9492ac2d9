#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs every benchmark binary once and prints docs/performance.md's table.

    scripts/performance-table.py [BUILD_DIR] [--min-time S] [--write docs/performance.md]

One row per benchmark of ours: its CPU time, and where the benchmark registers a baseline
(FSD_COMPARE in benchmarks/*.cpp) the baseline's CPU time from the same run and the
speed-up (baseline / ours). A benchmark that times its baseline itself reports it as the
counter `baseline_ns`, named by its label ("baseline: ..."). Benchmarks that are only somebody's baseline get no row of
their own. With --write the table between the file's `<!-- table:begin -->` and
`<!-- table:end -->` markers is replaced; the rest of the file is left alone.

CPU time (not wall time) is reported, so a second job on the other core distorts the
figures less; the load average at the start is printed with the table.
"""
import argparse
import datetime
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile

SUFFIXES = re.compile(r"/(iterations|repeats|min_time|threads):[^/]*|/(real_time|process_time|manual_time)")
PAIR_LINE = re.compile(r"^(\S+)\s+(\S+)\s+([0-9.]+)x\s*$")


def key_of(run_name: str) -> str:
    """The name FSD_COMPARE uses: function/args, without the harness's own suffixes."""
    return SUFFIXES.sub("", run_name)


def human(ns: float) -> str:
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def run_binary(binary: pathlib.Path, min_time: float):
    """CPU time per benchmark key, and the (ours, baseline) pairs the binary compares."""
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        console = subprocess.run(
            [str(binary), f"--benchmark_min_time={min_time}", "--benchmark_color=false",
             f"--benchmark_out={out.name}", "--benchmark_out_format=json"],
            check=True, capture_output=True, text=True).stdout
        runs = json.load(open(out.name, encoding="utf-8"))["benchmarks"]
    to_ns = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    cpu, inline = {}, {}
    for r in runs:
        if r.get("run_type", "iteration") != "iteration" or r.get("error_occurred"):
            continue
        key = key_of(r["run_name"])
        cpu[key] = r["cpu_time"] * to_ns[r["time_unit"]]
        if "baseline_ns" in r:
            label = r.get("label", "").removeprefix("baseline: ") or "in the same benchmark"
            inline[key] = (label, r["baseline_ns"])
    pairs = []
    in_pairs = False
    for line in console.splitlines():
        if line.split()[:3] == ["ours", "baseline", "speed-up"]:
            in_pairs = True
        elif in_pairs and (m := PAIR_LINE.match(line)):
            pairs.append((m.group(1), m.group(2)))
    return cpu, inline, pairs


def table(build: pathlib.Path, min_time: float) -> str:
    binaries = sorted((build / "benchmarks").glob("fsd_*_bench"))
    if not binaries:
        sys.exit(f"performance-table: no benchmark binaries in {build}/benchmarks (build the release preset)")
    load = os.getloadavg()[0]
    rows = []
    for binary in binaries:
        module = binary.name[len("fsd_"):-len("_bench")]
        print(f"performance-table: running {binary.name}", file=sys.stderr)
        cpu, inline, pairs = run_binary(binary, min_time)
        baselines = {b for _, b in pairs}
        paired = {}
        for ours, base in pairs:
            paired.setdefault(ours, []).append(base)
        for name, ns in cpu.items():
            if name in baselines and name not in paired:
                continue
            if name in inline and name not in paired:
                label, base_ns = inline[name]
                rows.append(f"| {module} | `{name}` | {human(ns)} | {label} | {human(base_ns)} "
                            f"| **{base_ns / ns:.2f}x** |")
                continue
            for base in paired.get(name, [None]):
                if base is None or base not in cpu:
                    rows.append(f"| {module} | `{name}` | {human(ns)} | — | — | — |")
                else:
                    rows.append(f"| {module} | `{name}` | {human(ns)} | `{base}` | {human(cpu[base])} "
                                f"| **{cpu[base] / ns:.2f}x** |")
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = (f"Measured {stamp} with `scripts/performance-table.py` (`--benchmark_min_time={min_time}`, "
            f"release preset, load average {load:.1f} at the start).\n\n"
            "| module | benchmark (ours) | CPU time | baseline | baseline CPU time | speed-up |\n"
            "|---|---|---|---|---|---|\n")
    return head + "\n".join(rows) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("build", nargs="?", default="build/release", type=pathlib.Path)
    p.add_argument("--min-time", type=float, default=0.2, help="seconds per benchmark (default 0.2)")
    p.add_argument("--write", type=pathlib.Path, help="replace the marked table in this file")
    a = p.parse_args()
    if a.min_time <= 0:
        p.error("--min-time must be positive")
    text = table(a.build, a.min_time)
    if not a.write:
        print(text, end="")
        return 0
    doc = a.write.read_text(encoding="utf-8")
    begin, end = "<!-- table:begin -->\n", "<!-- table:end -->"
    if begin not in doc or end not in doc:
        sys.exit(f"performance-table: {a.write} has no '{begin.strip()}' ... '{end}' markers")
    before, rest = doc.split(begin, 1)
    after = rest.split(end, 1)[1]
    a.write.write_text(before + begin + text + end + after, encoding="utf-8")
    print(f"performance-table: wrote the table into {a.write}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
