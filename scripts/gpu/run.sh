#!/usr/bin/env bash
# Run on the GPU machine from the repository root, with gpu/stage carried:
# the whole test suite (CUDA instances included), the GPU's limits, then the
# benchmarks (benchmarks/frame_report.py bench.json limits.csv tabulates them).
# Logs go to $OUT. Usage: bash gpu/stage/run.sh [BENCHMARK_FILTER]
set -uo pipefail
stage="$(cd "$(dirname "$0")" && pwd)"
out="${OUT:-/tmp/pbvr-out}"
mkdir -p "$out"
export PBVR_DATA_DIR="$stage/data"
nvidia-smi --query-gpu=name,memory.total,clocks.max.sm --format=csv | tee "$out/gpu.txt"
"$stage/pbvr_tests" 2>&1 | tee "$out/tests.log" | grep -E '^\[  (FAILED|PASSED|SKIPPED) |tests ran|Failure' 
"$stage/pbvr-render" "$stage/data/spx.inp" -o "$out/spx_cuda.png" --backend cuda \
  --size 1200x800 --particles 6M --stats "$out/spx_cuda.json"
cat "$out/spx_cuda.json"; echo
"$stage/bench_gpu_limits" | tee "$out/limits.csv"
"$stage/bench_render" --benchmark_filter="${1:-/cuda}" --benchmark_out="$out/bench.json" \
  --benchmark_out_format=json --benchmark_counters_tabular=true 2>&1 | tee "$out/bench.log"
