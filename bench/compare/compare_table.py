#!/usr/bin/env python3
"""Table of scripts/bench-compare.sh: fesctl (Google Benchmark JSON, median wall time) beside
GNU Octave (octave_tasks.m lines), the ratio Octave / fesctl, and the machine it ran on.

Usage: compare_table.py FESCTL_JSON OCTAVE_TXT
"""
import json
import os
import platform
import subprocess
import sys

TASKS = [  # (benchmark suffix, what)
    ("LqgDesignFromPolynomials", "LQ design, M1 cadence loop: (2.46)-(2.47) from the plant and weight polynomials"),
    ("LqgDesign", "LQG synthesis, M1 cadence loop, from the spec (rise times, weights; + observer, pre-filter, RST)"),
    ("PolePlacementFromPolynomials", "pole placement, motor loop (§5.7): (2.30) from Ā, B̄, Ā_cl"),
    ("PolePlacement", "pole-placement synthesis, motor loop, from the spec (+ rise-time poles, pre-filter, RST)"),
    ("Margins", "margins of the M1 loop"),
    ("LqgDesignWithMargins", "M1 design + margins"),
    ("FrequencyResponse1000", "frequency response, 1000 points (with dB and continuous phase)"),
    ("FrequencyResponse1000Values", "frequency response, 1000 points (complex values, as freqresp)"),
    ("ClosedLoopHour20Hz", "closed loop, one hour at 20 Hz"),
    ("Arx4000", "ARX (2,1), 4000 samples"),
]

# fesctl rows timed against the same Octave task as another row
OCTAVE_TASK = {"LqgDesignFromPolynomials": "LqgDesign", "PolePlacementFromPolynomials": "PolePlacement"}


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = os.getloadavg()
    return f"{cpu}, {os.cpu_count()} cores, load average {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} (1/5/15 min)"


def fmt(us):
    if us >= 1000.0:
        return f"{us / 1000.0:.3g} ms"
    return f"{us:.3g} µs"


def main():
    with open(sys.argv[1]) as f:
        bench = json.load(f)
    fes = {}
    for b in bench["benchmarks"]:
        name = b["name"]
        if b.get("aggregate_name", "median") != "median":
            continue
        base = name.split("/")[0].replace("BM_Compare_", "").replace("_median", "")
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        fes[base] = b["real_time"] * scale
    oct_us, notes = {}, {}
    with open(sys.argv[2]) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 3 and parts[0] == "octave":
                oct_us[parts[1]] = float(parts[2])
                notes[parts[1]] = parts[3] if len(parts) > 3 else ""
    octave_version = subprocess.run(["octave", "--version"], capture_output=True, text=True).stdout.split("\n")[0]
    print(f"machine: {machine()}")
    print(f"octave: {octave_version}; fesctl: Release build, Google Benchmark medians of wall time")
    print()
    print("| task | fesctl | Octave (function) | Octave / fesctl |")
    print("|---|---|---|---|")
    for key, what in TASKS:
        if key not in fes:
            continue
        okey = OCTAVE_TASK.get(key, key)
        if okey in oct_us:
            ratio = oct_us[okey] / fes[key]
            print(f"| {what} | {fmt(fes[key])} | {fmt(oct_us[okey])} ({notes[okey]}) | {ratio:.0f}× |")
        else:
            print(f"| {what} | {fmt(fes[key])} | — | — |")


if __name__ == "__main__":
    main()
