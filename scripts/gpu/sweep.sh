#!/usr/bin/env bash
# On the GPU machine: bench_error_vs_time for spx and bluntfin on one backend.
set -uo pipefail
stage="$(cd "$(dirname "$0")" && pwd)"
out="${OUT:-/tmp/pbvr-out}"; backend="${1:-cuda}"; frames="${2:-64}"
mkdir -p "$out"
"$stage/bench_error_vs_time" --mesh "$stage/data/spx.inp" --label spx --unit-distance 0.3 \
  --size 512x512 --levels 1,2,4 --particles 1000000,4000000,16000000 --max-frames "$frames" \
  --cache-dir "$stage/refs" --backend "$backend" --csv "$out/evt_spx_$backend.csv" > /dev/null
"$stage/bench_error_vs_time" --mesh "$stage/refs/bluntfin.pbvm" --label bluntfin --unit-distance 0.25 \
  --size 512x512 --levels 1,2,4 --particles 1000000,4000000,16000000 --max-frames "$frames" \
  --cache-dir "$stage/refs" --backend "$backend" --csv "$out/evt_bluntfin_$backend.csv" > /dev/null
wc -l "$out"/evt_*.csv
