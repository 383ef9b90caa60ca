#!/usr/bin/env bash
# Run on the GPU machine from the repository root, with gpu/stage carried:
# the whole test suite (CUDA instances included), the GPU's limits, then the
# benchmarks (benchmarks/frame_report.py bench.json limits.csv tabulates them).
# Logs go to $OUT. Usage: bash gpu/stage/run.sh [BENCHMARK_FILTER]
#
# Every step runs even when an earlier one failed, so that one GPU session
# brings back all the logs; but the script exits 1 when any step failed, and
# its last line names the failed steps.
set -uo pipefail
stage="$(cd "$(dirname "$0")" && pwd)"
out="${OUT:-/tmp/pbvr-out}"
mkdir -p "$out"
export PBVR_DATA_DIR="$stage/data"
failed=()

# check NAME: records NAME as failed when the last command's status was not 0.
# (A pipeline's status is that of its last failing part: set -o pipefail.)
check() {
  local status=$?
  if ((status != 0)); then
    echo "run.sh: step '$1' failed (exit status $status)" >&2
    failed+=("$1")
  fi
}

nvidia-smi --query-gpu=name,memory.total,clocks.max.sm --format=csv | tee "$out/gpu.txt"
check nvidia-smi

# The full test log goes to $OUT, the terminal gets the summary lines. The
# status is pbvr_tests' own: grep's would hide a failure (and is 1 when no
# line matches).
"$stage/pbvr_tests" >"$out/tests.log" 2>&1
check pbvr_tests
grep -E '^\[  (FAILED|PASSED|SKIPPED) |tests ran|Failure' "$out/tests.log"

"$stage/pbvr-render" "$stage/data/spx.inp" -o "$out/spx_cuda.png" --backend cuda \
  --size 1200x800 --particles 6M --stats "$out/spx_cuda.json"
check pbvr-render
if [ -f "$out/spx_cuda.json" ]; then cat "$out/spx_cuda.json"; echo; fi

"$stage/bench_gpu_limits" | tee "$out/limits.csv"
check bench_gpu_limits

"$stage/bench_render" --benchmark_filter="${1:-/cuda}" --benchmark_out="$out/bench.json" \
  --benchmark_out_format=json --benchmark_counters_tabular=true 2>&1 | tee "$out/bench.log"
check bench_render

if ((${#failed[@]} > 0)); then
  echo "run.sh: FAILED: ${failed[*]} (logs in $out)" >&2
  exit 1
fi
echo "run.sh: every step passed (logs in $out)"
