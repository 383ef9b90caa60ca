#!/usr/bin/env python3
"""The compositing cost model of docs/distributed.md, fitted to measured runs.

Input: the CSV that benchmarks/mpi/measure.sh writes (one row per run of
pbvr-mpi-render --repeat 5: image, ranks, partition, strategy, the slowest
rank's median composite ms, the most keys a rank sent, tiles touched summed
over ranks). Output: markdown tables (the fit checked against every measured
row, then predictions from 64 to 32,768 ranks and for a wall of 16 4K tiles).

Model, per rank (S: subpixel keys of the frame, P: ranks, 8 bytes a key):
  dense   (MPI_Reduce_scatter_block, recursive halving): log2(P) messages,
          S (P-1)/P keys sent, each also reduced by MPI_MIN;
  sparse  (direct send): an MPI_Alltoall of lengths (Bruck: log2(P) rounds of
          P/2 words), then the touched tiles to each owner they overlap:
          f S (P-1)/P keys sent, D S / P received and merged, D = P f ranks
          covering a subpixel on average;
  binary swap: log2(P) rounds; in round r a rank gives away half of what it
          holds, whose touched part is the union of 2^r ranks' footprints
          (f 2^(2r/3), compact neighbours); the hand-over to the owners after
          the rounds moves little (both run in row-major tile order).
  time = messages * L + keys * (8 / B + c), c the per-key work (copy and
  minimum) fitted on this machine, L and B the network's.
The footprint f(P) (the share of the frame's tiles a rank touches) is fitted
as f1 * P^-g to the measured contiguous runs; the projection takes a compact
3-D decomposition, g = 2/3 (a subdomain of volume 1/P projects to about
P^-2/3 of the screen)."""
import csv
import math
import sys

TILE = 32  # subpixels a tile side (libpbvr/src/renderer_keys.cpp)


def tiles_of(width, height, level):
    return math.ceil(width * level / TILE) * math.ceil(height * level / TILE)


def read(path):
    rows = []
    with open(path) as f:
        for r in csv.reader(f):
            if len(r) != 7 or not r[4]:
                continue
            w, h = (int(v) for v in r[0].split("x"))
            rows.append(dict(width=w, height=h, ranks=int(r[1]), partition=r[2], strategy=r[3],
                             ms=float(r[4]), keys=int(r[5]), touched=int(r[6])))
    return rows


def fit(rows, level):
    """Per-key ms of each strategy from the 2-rank runs (one rank a core)."""
    per_key = {}
    for s in ("dense", "sparse", "binary-swap"):
        pairs = [(r["keys"], r["ms"]) for r in rows if r["strategy"] == s and r["ranks"] == 2]
        per_key[s] = sum(ms for _, ms in pairs) / sum(k for k, _ in pairs)
    # f(P) = f1 P^-g from the contiguous runs (log-log least squares).
    xs, ys = [], []
    for r in rows:
        if r["partition"] == "contiguous" and r["strategy"] == "sparse":
            f = r["touched"] / r["ranks"] / tiles_of(r["width"], r["height"], level)
            xs.append(math.log(r["ranks"]))
            ys.append(math.log(f))
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return per_key, math.exp(my - slope * mx), -slope


def keys(strategy, S, P, f):
    """Keys a rank sends, and messages it sends, under the model."""
    if P == 1:
        return 0.0, 0
    lg = math.log2(P)
    if strategy == "dense":
        return S * (P - 1) / P, math.ceil(lg)
    if strategy == "sparse":
        # Owners of row bands a footprint of height sqrt(f) overlaps, plus
        # the Alltoall's rounds.
        partners = min(P - 1, math.ceil(math.sqrt(f) * P) + 1)
        return f * S * (P - 1) / P + P / 2 * lg / 8, partners + math.ceil(lg)
    sent, held = 0.0, S
    for r in range(math.ceil(lg)):
        union = min(1.0, f * (2 ** r) ** (2 / 3))
        held /= 2
        sent += union * held
    # The final hand-over to the owners: the tile ranges a rank keeps and
    # the row bands both run in row-major order, so little moves; left out.
    return sent, math.ceil(lg) + 1


def main():
    rows = read(sys.argv[1])
    level = 3
    per_key, f1, g = fit(rows, level)
    print("Fitted on the 2-rank runs: ms per key sent: " +
          ", ".join(f"{s} {c * 1e6:.2f} ns" for s, c in per_key.items()) +
          f"; footprint f(P) = {f1:.3f} P^-{g:.2f} (contiguous box parts)\n")
    print("| image | ranks | partition | strategy | keys sent (model / measured) | ms (model x ranks/2 cores / measured) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        if r["strategy"] not in per_key:
            continue  # radix-k: measured, not modelled
        S = r["width"] * r["height"] * level * level
        f = r["touched"] / r["ranks"] / tiles_of(r["width"], r["height"], level)
        k, _ = keys(r["strategy"], S, r["ranks"], f)
        share = max(1.0, r["ranks"] / 2)  # ranks time-share the 2 cores
        model_ms = per_key[r["strategy"]] * r["keys"] * share
        print(f"| {r['width']}x{r['height']} | {r['ranks']} | {r['partition']} | {r['strategy']} | "
              f"{k / 1e6:.2f}M / {r['keys'] / 1e6:.2f}M | {model_ms:.0f} / {r['ms']:.0f} |")

    # A cluster: latency L, bandwidth B, and this machine's sparse per-key
    # work (copy and minimum: an upper bound on the merge alone).
    L, B = 2e-6, 12.5e9
    c_merge = per_key["sparse"] * 1e-3  # s per key
    c_dense = per_key["dense"] * 1e-3   # Open MPI's MPI_MIN on this machine, per key
    print(f"\nProjected (L = {L * 1e6:.0f} us, B = {B / 1e9:.1f} GB/s, merge {c_merge * 1e9:.1f} ns "
          f"a key, dense's MPI_MIN {c_dense * 1e9:.0f} ns a key as measured here; "
          f"f(P) = {f1:.3f} P^-2/3):\n")
    frames = [("4K, l = 3", 3840 * 2160 * 9), ("wall of 16 4K tiles, l = 3", 16 * 3840 * 2160 * 9),
              ("64 Mpixel, l = 1 (IceT's anchor)", 64e6)]
    print("| frame | ranks | dense ms / MB a rank | sparse ms / MB a rank | binary swap ms / MB a rank |")
    print("|---|---|---|---|---|")
    for name, S in frames:
        for P in (64, 256, 1024, 4096, 32768):
            f = min(1.0, f1 * P ** (-2 / 3))
            cells = []
            for s in ("dense", "sparse", "binary-swap"):
                k, m = keys(s, S, P, f)
                work = c_dense if s == "dense" else c_merge
                # A rank merges about what it is sent: D S / P = f S for
                # sparse (D = P f ranks cover a subpixel on average).
                merged = S * (P - 1) / P if s == "dense" else k
                t = m * L + k * 8 / B + merged * work
                cells.append(f"{t * 1e3:.2f} / {k * 8 / 1e6:.1f}")
            print(f"| {name} | {P} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
