#!/usr/bin/env python3
"""Markdown tables from bench_render's JSON output and bench_gpu_limits' CSV.

Usage: frame_report.py BENCH.json [LIMITS.csv]

Per benchmark: the median frame, the stage times, candidates drawn and
particles projected per second of the generate stage, and (with the limits)
each stage against the GPU's limit: clear against the memset rate, generate's
projected particles against the random and the patch-coherent 64-bit
atomicMin rates, download against the pinned download rate.
"""
import csv
import json
import sys


def limits_from(path):
    limits, subpixel_bytes = {}, None
    with open(path) as f:
        for row in csv.reader(f):
            if len(row) == 4 and row[0] not in ("limit",):
                limits[row[0]] = float(row[1])
            if row and row[0] == "subpixel_buffer":
                subpixel_bytes = float(row[2].split()[0]) * 1e6
    return limits, subpixel_bytes


def rate(per_second):
    """Per-second figures in G or M, whichever reads better; "-" without a
    generate stage's time (frames rendered with stageTimes off)."""
    if per_second is None:
        return "-"
    return f"{per_second / 1e9:.1f}G" if per_second >= 1e9 else f"{per_second / 1e6:.0f}M"


def main():
    bench = json.load(open(sys.argv[1]))
    limits, _ = limits_from(sys.argv[2]) if len(sys.argv) > 2 else ({}, None)
    stages = ["budget", "scan", "clear", "generate", "resolve", "superimpose", "download",
              "host_copy"]
    print("| benchmark | median ms | " + " | ".join(stages) +
          " | drawn | projected | drawn/s (generate) | p_max/s | projected/s | vs atomic rand | vs atomic patch |")
    print("|---" * (len(stages) + 9) + "|")
    for b in bench["benchmarks"]:
        name = b["name"].split("/min_time")[0].replace("/manual_time", "")
        drawn = b.get("generated", 0) - b.get("culled", 0)
        gen_rate = b.get("generate_candidates_per_s")
        proj_rate = b.get("generate_projected_per_s")
        cells = [f"{b.get('ms_' + s, 0):.3f}" if "ms_" + s in b else "-" for s in stages]
        timed = proj_rate is not None
        rand = (f"{proj_rate / 1e9 / limits['atomic_rand']:.2f}"
                if timed and "atomic_rand" in limits else "-")
        patch = (f"{proj_rate / 1e9 / limits['atomic_patch']:.2f}"
                 if timed and "atomic_patch" in limits else "-")
        print(f"| {name} | {b.get('median_ms', 0):.3f} | " + " | ".join(cells) +
              f" | {drawn / 1e6:.1f}M | {b.get('projected', 0) / 1e6:.1f}M | {rate(gen_rate)}"
              f" | {rate(b.get('generate_budget_per_s'))} | {rate(proj_rate)} | {rand} | {patch} |")


if __name__ == "__main__":
    main()
