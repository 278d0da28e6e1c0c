#!/usr/bin/env python3
"""Expected speedups of the threaded step from one run of bench_threads (Amdahl, per stage).

    bench_threads --benchmark_filter='threads/pile_(sphere|box)/22/' --benchmark_out=t.json
    tools/bench/amdahl.py t.json

For each scene it reads the 1- and 2-thread runs' per-stage counters (ms_<stage>, mean ms per
step of each stage, WorldSettings::time_stages). A stage that takes t1 on one thread and t2 on
two has a parallel fraction p = 2 (1 - t2 / t1) (clamped to [0, 1]), so on n threads it takes
t1 ((1 - p) + p / n). The step's expected time on n threads is the sum over stages; the table
gives it for 2 (the measured figure beside it), 4, 8 and 16 threads. It assumes the two
threads had two idle cores: run it on a quiet machine.
"""
import json
import re
import sys
from collections import defaultdict

STAGES = ["pairs", "contacts", "constraints", "velocities", "shock", "integrate", "positions", "rest"]


def parallel_fraction(t1, t2):
    """p of a stage from its 1- and 2-thread times: t2 = t1 ((1 - p) + p / 2)."""
    return min(1.0, max(0.0, 2 * (1 - t2 / t1))) if t1 > 0 else 0.0


def main(path):
    runs = json.load(open(path))["benchmarks"]
    scenes = defaultdict(dict)
    for b in runs:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        m = re.match(r"(threads/[a-z_]+(?:/\d+)?)/(\d+)(/|$)", b["name"])
        if not m:
            continue
        scenes[m.group(1)][int(m.group(2))] = b
    for scene, by_threads in sorted(scenes.items()):
        if 1 not in by_threads or 2 not in by_threads:
            continue
        one, two = by_threads[1], by_threads[2]
        print(f"\n{scene}: {one['real_time']:.2f} ms/step on 1 thread, {two['real_time']:.2f} on 2 "
              f"(ratio {two['real_time'] / one['real_time']:.2f})")
        print("| stage | ms, 1 thread | ms, 2 threads | parallel fraction p |")
        print("|---|---|---|---|")
        expected = defaultdict(float)
        total1 = serial = 0.0
        for s in STAGES:
            t1, t2 = one.get("ms_" + s, 0.0), two.get("ms_" + s, 0.0)
            p = parallel_fraction(t1, t2)
            print(f"| {s} | {t1:.3f} | {t2:.3f} | {p:.2f} |")
            total1 += t1
            serial += t1 * (1 - p)
            for n in (2, 4, 8, 16):
                expected[n] += t1 * ((1 - p) + p / n)
        print(f"\nserial fraction of the step: {serial / total1:.2f}; expected ms/step (speedup over 1 thread):")
        print("| threads | 2 | 4 | 8 | 16 |")
        print("|---|---|---|---|---|")
        print("| expected | " + " | ".join(f"{expected[n]:.2f} ({total1 / expected[n]:.2f}x)" for n in (2, 4, 8, 16)) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
