#!/usr/bin/python3
"""Runs a Google Benchmark binary and prints each operation beside its in-run baseline.

Benchmarks named "X" and "X:baseline" are paired; the table gives both times and the ratio
baseline / X (how many times faster than the baseline), which survives a noisy machine far
better than absolute times. Usage: scripts/bench_table.py BINARY [benchmark flags...]
"""
import json
import subprocess
import sys


def main() -> int:
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    cmd = [sys.argv[1], "--benchmark_format=json", *sys.argv[2:]]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    runs = json.loads(out)["benchmarks"]
    times = {}
    for run in runs:
        if run.get("run_type", "iteration") != "iteration":
            continue
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[run["time_unit"]]
        times[run["name"]] = run["cpu_time"] * scale
    print(f"{'operation':48s} {'time':>12s} {'baseline':>12s} {'speed-up':>9s}")
    for name, t in times.items():
        if name.endswith(":baseline"):
            continue
        base = times.get(name + ":baseline")
        base_text = f"{base:10.1f}ns" if base is not None else f"{'-':>12s}"
        ratio = f"{base / t:8.1f}x" if base is not None and t > 0 else f"{'-':>9s}"
        print(f"{name:48s} {t:10.1f}ns {base_text} {ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
