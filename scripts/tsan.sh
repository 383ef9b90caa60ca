#!/usr/bin/env bash
# The CPU backend's threaded tests under ThreadSanitizer, in build-tsan/
# (CUDA, VTK, benchmarks and the RFA example off; only pbvr_tests is built):
# the thread pool, the CPU frame's generation, tile binning and resolve on
# every scene and mode, the kept state across frames, progressive frames and
# the stress suite's CPU frames. The filter leaves out the tests that are
# long and not threaded (convergence against the reference, the samplers),
# so that the run stays within a few minutes on 2 cores. A data race, or any
# other report, stops the run (halt_on_error) and fails the script.
# Usage: scripts/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=thread -fno-omit-frame-pointer"
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_WITH_CUDA=OFF \
  -DPBVR_WITH_VTK=OFF -DPBVR_BUILD_BENCHMARKS=OFF -DPBVR_WITH_RFA=OFF \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_C_FLAGS=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" >/dev/null
cmake --build build-tsan -j2 --target pbvr_tests >/dev/null
filter="ThreadPool.*:Scenes/CpuBinning.*:CpuBinningSequence.*:Progressive.*:RenderUntil.*"
filter+=":Backends/Render.*/cpu:Backends/WorkSkipping.*/cpu:Backends/Stress*/cpu"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" \
  build-tsan/bin/pbvr_tests --gtest_filter="$filter" --gtest_brief=1
