#!/usr/bin/env bash
# Run on the GPU machine with gpu/stage carried (scripts/gpu/stage_session.sh
# made it): the CUDA tests, the RFA GPU path, the in-situ measurements, the
# 50.9M-tet run with its memory, bench_render base against new, and
# compute-sanitizer; each stage stops starting new work past its time mark so
# that the whole fits a 300 s call. Logs go to $OUT.
set -uo pipefail
s="$(cd "$(dirname "$0")" && pwd)"; out="${OUT:-/tmp/out}"; mkdir -p "$out"
export PBVR_DATA_DIR="$s/data"
for d in /usr/local/cuda/lib64 /usr/local/cuda/lib /usr/local/cuda/targets/x86_64-linux/lib; do
  [ -d "$d" ] && export LD_LIBRARY_PATH="${LD_LIBRARY_PATH:-}:$d"; done
failed=()
t0=$(date +%s); el() { echo "[t=$(( $(date +%s) - t0 ))s] $*"; }
left() { (( $(date +%s) - t0 < $1 )); }
nvidia-smi --query-gpu=name,memory.total,clocks.max.sm,driver_version --format=csv | tee "$out/gpu.txt"
nvcc --version 2>/dev/null | tail -1; ls /usr/local/cuda/lib64/libcusparse.so* /usr/local/cuda/lib64/libnvJitLink.so* 2>&1 | head -4
el tests
timeout 100 "$s/new/pbvr_tests" --gtest_filter='*cuda*:*Cuda*:InSituDevice.*:*Stress*:*Numerics*' > "$out/tests.log" 2>&1 || failed+=(pbvr_tests)
grep -E '^\[  (FAILED|PASSED|SKIPPED) |tests ran' "$out/tests.log" | head -30
timeout 20 "$s/new/test_insitu_c" cuda > "$out/c_api.log" 2>&1 || failed+=(test_insitu_c); tail -2 "$out/c_api.log"
el rfa
ldd "$s/new/pbvr-rfa" | grep -i "not found"
timeout 30 "$s/new/rfa_app_tests" > "$out/rfa_app_tests.log" 2>&1 || failed+=(rfa_app_tests)
grep -E "OK|FAILED|PASSED|Failure|error" "$out/rfa_app_tests.log" | head
for args in "" "--every 1 --duration 120" "--every 1 --duration 120 --gpu-budget 0.1"; do
  echo "== pbvr-rfa $args"; timeout 40 "$s/new/pbvr-rfa" --mesh "$s/data/liver55k.pbvm" --out "$out/rfa$(echo $args | tr -d ' -.')" $args 2>&1 | tail -2
  cat "$out/rfa$(echo $args | tr -d ' -.')/summary.json" 2>/dev/null | tr -d '\n ' ; echo
done
rm -f "$out"/rfaevery1*/*.png  # keep the default run's frames only
el insitu
im="$s/new/insitu_minimal"
for args in "--every 1 --steps 300" "--every 1 --steps 300 --async" "--every 1 --steps 300 --share 0.1" \
  "--points 120 --every 1 --steps 150" "--points 120 --every 1 --steps 150 --async" "--points 120 --every 1 --steps 150 --share 0.1" "--points 120 --every 1 --steps 150 --async --share 0.1"; do
  left 200 || break
  echo "== insitu_minimal $args"; timeout 30 $im $args 2>&1; echo "rc=$?"
done
el big
if left 210; then
nvidia-smi --query-gpu=memory.used --format=csv,noheader -lms 100 > "$out/mem_big.csv" & smi=$!
echo "== insitu_minimal --points 205 (50.9M tets)"; timeout 40 $im --points 205 --steps 12 --every 4 --png "$out/big.png" 2>&1; echo "rc=$?"
kill $smi; sort -n "$out/mem_big.csv" | tail -1
fi
el bench
f='BM_Frame/(dragon|bluntfin|rfa)/cuda|BM_CameraMove|BM_Transparent/.*/cuda/percent:(0|90)'
if left 240; then
  timeout 45 "$s/base/bench_render" --benchmark_filter="$f" --benchmark_out="$out/base1.json" --benchmark_out_format=json > "$out/base1.log" 2>&1; echo "base rc=$?"
  timeout 60 "$s/new/bench_render" --benchmark_filter="$f|BM_InSitu.*cuda" --benchmark_out="$out/new1.json" --benchmark_out_format=json > "$out/new1.log" 2>&1; echo "new rc=$?"
  grep -E "^BM_" "$out/base1.log" | awk '{print "base", $1, $2, $3}'; grep -E "^BM_" "$out/new1.log" | awk '{print "new", $1, $2, $3}'
fi
el sanitizer
cs=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null)
if [ -n "$cs" ] && left 285; then
  timeout 30 "$cs" --tool memcheck --error-exitcode 9 "$s/new/pbvr_tests" --gtest_filter='CpuVsCuda.*:InSituDevice.*' > "$out/cs_memcheck.log" 2>&1; echo "compute-sanitizer memcheck rc=$?"; tail -3 "$out/cs_memcheck.log"
fi
el done
if ((${#failed[@]} > 0)); then echo "session_run: FAILED: ${failed[*]}" >&2; exit 1; fi
echo "session_run: the tests passed (figures above, logs in $out)"
