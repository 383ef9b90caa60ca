#!/usr/bin/env bash
# The CPU test suite under AddressSanitizer (with LeakSanitizer, but for the
# window and MPI tests: see below) and UndefinedBehaviorSanitizer, in build-asan/ (CUDA and VTK off, so that
# every test in it runs here; UB aborts the test). Exits non-zero on any
# failure or report. Usage: scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# IceT off: ParaView 5.11's IceT (not instrumented) faults inside
# icetSendRecvLargeMessages when the process runs under ASan, and only then
# (the MPI tests with IceT pass without it, bit for bit); not understood.
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_WITH_CUDA=OFF \
  -DPBVR_WITH_VTK=OFF -DPBVR_WITH_ICET=OFF -DPBVR_BUILD_BENCHMARKS=OFF "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  -DCMAKE_Fortran_FLAGS=-fsanitize=address >/dev/null
cmake --build build-asan -j2 >/dev/null
# The format check and the install test are not about memory. Leaks inside
# gmsh and Open MPI are theirs (tests/sanitizers/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
ctest --test-dir build-asan --output-on-failure -j2 -E '^format$|^install\.' -LE 'gui|mpi'
# The window tests (Mesa's driver) and the MPI runs (Open MPI's components)
# leak inside libraries loaded with dlopen and unloaded at exit, whose frames
# LeakSanitizer can no longer name, so no suppression matches them: these run
# with every ASan and UBSan check but the leak check.
ASAN_OPTIONS=detect_leaks=0 ctest --test-dir build-asan --output-on-failure -j2 -L 'gui|mpi'
