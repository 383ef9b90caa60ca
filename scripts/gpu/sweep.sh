#!/usr/bin/env bash
# On the GPU machine: bench_error_vs_time for spx and bluntfin on one backend.
# Both meshes run even when the first fails; the script exits 1 when either did.
# Usage: bash gpu/stage/sweep.sh [BACKEND] [MAX_FRAMES]
set -uo pipefail
stage="$(cd "$(dirname "$0")" && pwd)"
out="${OUT:-/tmp/pbvr-out}"; backend="${1:-cuda}"; frames="${2:-64}"
mkdir -p "$out"
failed=()

# sweep LABEL MESH UNIT_DISTANCE: one mesh's CSV in $OUT, its log beside it.
sweep() {
  local label="$1" mesh="$2" unitDistance="$3"
  local log="$out/evt_${label}_$backend.log"
  if ! "$stage/bench_error_vs_time" --mesh "$mesh" --label "$label" \
      --unit-distance "$unitDistance" --size 512x512 --levels 1,2,4 \
      --particles 1000000,4000000,16000000 --max-frames "$frames" --cache-dir "$stage/refs" \
      --backend "$backend" --csv "$out/evt_${label}_$backend.csv" >"$log" 2>&1; then
    echo "sweep.sh: $label failed; the end of $log:" >&2
    tail -n 20 "$log" >&2
    failed+=("$label")
  fi
}

sweep spx "$stage/data/spx.inp" 0.3
sweep bluntfin "$stage/refs/bluntfin.pbvm" 0.25
wc -l "$out"/evt_*.csv
if ((${#failed[@]} > 0)); then
  echo "sweep.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
