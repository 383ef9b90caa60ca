#!/usr/bin/env python3
"""Pareto-best settings and a log-log plot from bench_error_vs_time CSV files.

usage: benchmarks/error_vs_time_report.py OUT.png CSV [CSV ...]

A CSV written by bench_vtk_peers (it has a `mapper` column) adds VTK's mappers
as single points (median frame time, RMSE) to the panels of their mesh.

Prints, per (mesh, backend), the configurations no other configuration beats
in both run time and RMSE against the opacity-correct reference, as a Markdown
table, and draws RMSE against milliseconds (one panel per mesh and backend,
one line per density model and subpixel level) with gnuplot's pngcairo
terminal (Debian: gnuplot-nox). Standard library only.
"""
import csv
import os
import subprocess
import sys
import tempfile
from collections import defaultdict


def read_rows(paths):
    rows, peers = [], []
    for path in paths:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            if "mapper" in reader.fieldnames:
                for row in reader:
                    if row["rmse"]:
                        peers.append({"mesh": os.path.splitext(row["mesh"])[0],
                                      "mapper": row["mapper"], "ms": float(row["median_ms"]),
                                      "rmse": float(row["rmse"])})
                continue
            for row in reader:
                for key in ("frame_ms", "total_ms", "rmse", "psnr", "bias", "own_rmse"):
                    row[key] = float(row[key])
                for key in ("particles", "level", "frames", "generated", "capped"):
                    row[key] = int(row[key])
                rows.append(row)
    return rows, peers


def pareto(rows):
    """Rows sorted by time whose RMSE is below that of every faster row."""
    best = []
    for row in sorted(rows, key=lambda r: (r["total_ms"], r["rmse"])):
        if not best or row["rmse"] < best[-1]["rmse"]:
            best.append(row)
    return best


def describe(row):
    budget = "uncapped" if row["mode"].startswith("opacity") and row["particles"] == 0 else (
        f"cap {row['particles']:,}" if row["mode"].startswith("opacity") else f"p_max {row['particles']:,}")
    return f"{row['mode']}, l={row['level']}, {budget}, {row['frames']} frame(s)"


def print_tables(rows):
    groups = defaultdict(list)
    for row in rows:
        groups[(row["mesh"], row["backend"], row["device"])].append(row)
    for (mesh, backend, device), group in sorted(groups.items()):
        print(f"\n### {mesh}, {backend} ({device}): Pareto-best settings\n")
        print("| settings | ms per frame | total ms | RMSE | PSNR | bias |")
        print("|---|---|---|---|---|---|")
        for row in pareto(group):
            print(f"| {describe(row)} | {row['frame_ms']:.3g} | {row['total_ms']:.4g} | "
                  f"{row['rmse']:.4g} | {row['psnr']:.1f} | {row['bias']:.2g} |")


def plot(rows, peers, png):
    panels = defaultdict(lambda: defaultdict(list))
    for row in rows:
        # One line per model and level; opacity caps and paper budgets are
        # separate lines too, so each line is one progressive run.
        series = f"{row['mode']} l={row['level']}"
        if row["particles"]:
            series += f" {'cap' if row['mode'].startswith('opacity') else 'p'}={row['particles'] / 1e6:.3g}M"
        panels[(row["mesh"], row["backend"])][series].append((row["total_ms"], row["rmse"]))
    with tempfile.TemporaryDirectory() as tmp:
        script = [
            "set terminal pngcairo size 1400,%d font ',9'" % (450 * ((len(panels) + 1) // 2)),
            f"set output '{png}'",
            "set logscale xy",
            "set xlabel 'run time, ms (frames x median frame time)'",
            "set ylabel 'RMSE vs opacity-correct reference'",
            "set key outside right font ',7'",
            "set grid",
            f"set multiplot layout {(len(panels) + 1) // 2},2",
        ]
        for p, ((mesh, backend), series) in enumerate(sorted(panels.items())):
            plots = []
            for s, (name, points) in enumerate(sorted(series.items())):
                path = os.path.join(tmp, f"{p}_{s}.dat")
                with open(path, "w") as f:
                    for x, y in sorted(points):
                        f.write(f"{x} {y}\n")
                plots.append(f"'{path}' with linespoints title '{name}'")
            for q, peer in enumerate(p for p in peers if p["mesh"] == mesh):
                path = os.path.join(tmp, f"{p}_peer{q}.dat")
                with open(path, "w") as f:
                    f.write(f"{peer['ms']} {peer['rmse']}\n")
                plots.append(f"'{path}' with points pt 7 ps 2 title 'VTK {peer['mapper']}'")
            script.append(f"set title '{mesh}, {backend}'")
            script.append("plot " + ", ".join(plots))
        script.append("unset multiplot")
        gp = os.path.join(tmp, "plot.gp")
        with open(gp, "w") as f:
            f.write("\n".join(script) + "\n")
        subprocess.run(["gnuplot", gp], check=True)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows, peers = read_rows(sys.argv[2:])
    print_tables(rows)
    if peers:
        print("\n### VTK 9.1 mappers\n\n| mesh | mapper | ms per frame | RMSE |\n|---|---|---|---|")
        for peer in peers:
            print(f"| {peer['mesh']} | {peer['mapper']} | {peer['ms']:.4g} | {peer['rmse']:.4g} |")
    plot(rows, peers, sys.argv[1])
    print(f"\nplot: {sys.argv[1]}")


if __name__ == "__main__":
    main()
