#!/usr/bin/env bash
# Run on the GPU machine with gpu/stage carried (scripts/gpu/stage_session.sh
# made it): the CUDA tests, bench_render base against new (3 repetitions,
# medians), CUDA time to an error (uniform and --adaptive), the in-situ
# measurements (the solver alone, a frame every step, a 10% share, synchronous
# and async, at 196k and 10M tets), the RFA GPU path, the 50.9M-tet run with pbvr's memory,
# compute-sanitizer and bench_render of a second base when staged; each
# stage starts only before its time mark, so that the whole fits a 300 s call.
# Logs go to $OUT (no PNG sequences: too many files come back).
set -uo pipefail
s="$(cd "$(dirname "$0")" && pwd)"; out="${OUT:-/tmp/out}"; mkdir -p "$out"
export PBVR_DATA_DIR="$s/data"
for d in /usr/local/cuda/lib64 /usr/local/cuda/lib /usr/local/cuda/targets/x86_64-linux/lib; do
  [ -d "$d" ] && export LD_LIBRARY_PATH="${LD_LIBRARY_PATH:-}:$d"; done
failed=()
t0=$(date +%s); el() { echo "[t=$(( $(date +%s) - t0 ))s] $*"; }
left() { (( $(date +%s) - t0 < $1 )); }
nvidia-smi --query-gpu=name,memory.total,clocks.max.sm,driver_version --format=csv,noheader | tee "$out/gpu.txt"
# Most important first, each stage only while time is left (marks in s):
# a call cut short still brings back the first stages' results.
el tests
timeout 100 "$s/new/pbvr_tests" --gtest_filter='*cuda*:*Cuda*:InSituDevice.*:*Stress*:*Numerics*' > "$out/tests.log" 2>&1 || failed+=(pbvr_tests)
grep -E '^\[  (FAILED|PASSED|SKIPPED) |tests ran|Failure|Expected|Which is|actual' "$out/tests.log" | head -30
timeout 20 "$s/new/test_insitu_c" cuda > "$out/c_api.log" 2>&1 || failed+=(test_insitu_c); tail -2 "$out/c_api.log"

el bench
f='BM_Frame/(dragon|bluntfin|rfa|spx)/cuda|BM_CameraMove.*cuda|BM_InSitu.*cuda'
b=(--benchmark_min_time=0.2 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true)
bench() {  # bench VARIANT: base, new or base2 (when staged)
  [ -x "$s/$1/bench_render" ] || return 0
  timeout 40 "$s/$1/bench_render" --benchmark_filter="$f" "${b[@]}" > "$out/$1.log" 2>&1; echo "$1 rc=$?"
  grep -sE "_median" "$out/$1.log" | awk -v v=$1 '{print v, $1, $2, $3}'
}
left 100 && bench base && bench new

el evt
# Time to an error on CUDA (issue 17): the target loop at 0.02/0.01/0.005 and
# at each VTK mapper's own RMSE (benchmarks/results/README.md), uniform and
# --adaptive (docs/adaptive.md), 3 runs each.
if [ -d "$s/refs" ] && left 130; then
  for m in "bluntfin.pbvm --label bluntfin --unit-distance 0.25 --targets 0.02,0.01,0.005,0.0161,0.00604,0.0107" \
           "spx.inp --label spx --unit-distance 0.3 --targets 0.02,0.01,0.005,0.0174,0.00549,0.0332"; do
    for r in 1 2 3; do timeout 30 "$s/new/bench_error_vs_time" --mesh "$s/data/"$m --levels 3 \
      --backend cuda --adaptive --cache-dir "$s/refs" 2>&1 | grep -v '^mesh,'; done
  done | tee "$out/evt_targets_cuda.csv" | sort | awk -F, '{print $1, $6, $7, $8, $9, $10, $12}'
fi

el insitu
im="$s/new/insitu_minimal"
for args in "--every 1 --steps 300" "--every 1 --steps 300 --share 0.1" "--every 1 --steps 300 --async --share 0.1" \
  "--points 120 --every 1 --steps 150" "--points 120 --every 1 --steps 150 --share 0.1" "--points 120 --every 1 --steps 150 --async --share 0.1"; do
  left 170 || break
  echo "== insitu_minimal $args"; timeout 30 $im $args 2>&1 | grep -vE "^  (pbvr_update|last frame)"; echo "rc=${PIPESTATUS[0]}"
done

el rfa
if left 175; then
timeout 30 "$s/new/rfa_app_tests" > "$out/rfa_app_tests.log" 2>&1 || failed+=(rfa_app_tests)
grep -E "^\[  (PASSED|FAILED)" "$out/rfa_app_tests.log" | head -4
keys='"(frames|frames_skipped|solver_ms_per_step|render_ms_per_frame|wall_ms_per_step|render_share|lesion_volume_cm3|max_temperature_c|solver|bytes_uploaded|bytes_converted|cg_iterations_per_step)":[^,]*'
for args in "" "--every 1 --duration 120" "--every 1 --duration 120 --gpu-budget 0.1"; do
  left 200 || break
  d="$out/rfa$(echo $args | tr -d ' -.')"
  echo "== pbvr-rfa $args"; timeout 40 "$s/new/pbvr-rfa" --mesh "$s/data/liver55k.pbvm" --out "$d" $args > "$d.log" 2>&1; echo "rc=$?"
  tr -d '\n ' < "$d/summary.json" | grep -oE "$keys" | tr '\n' ' '; echo
  find "$d" -name '*.png' ! -name '*_0000.png' -delete
done
fi

el big
if left 230; then
echo "== insitu_minimal --points 205 (50.9M tets)"; timeout 40 $im --points 205 --steps 12 --every 4 2>&1; echo "rc=$?"
fi

el sanitizer
cs=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null)
if [ -n "$cs" ] && left 250; then
  timeout 30 "$cs" --tool memcheck --error-exitcode 9 "$s/new/pbvr_tests" --gtest_filter='CpuVsCuda.*:InSituDevice.*:*Share*' > "$out/cs_memcheck.log" 2>&1; echo "compute-sanitizer memcheck rc=$?"; tail -2 "$out/cs_memcheck.log"
fi
left 262 && bench base2
el done
if ((${#failed[@]} > 0)); then echo "session_run: FAILED: ${failed[*]}" >&2; exit 1; fi
echo "session_run: the tests passed (figures above, logs in $out)"
