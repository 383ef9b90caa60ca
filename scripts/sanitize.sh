#!/usr/bin/env bash
# The CPU test suite under AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer, in build-asan/ (CUDA and VTK off, so that
# every test in it runs here; UB aborts the test). Exits non-zero on any
# failure or report. Usage: scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_WITH_CUDA=OFF \
  -DPBVR_WITH_VTK=OFF -DPBVR_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  -DCMAKE_Fortran_FLAGS=-fsanitize=address >/dev/null
cmake --build build-asan -j2 >/dev/null
# The format check and the install test are not about memory.
ctest --test-dir build-asan --output-on-failure -j2 -E '^format$|^install\.'
