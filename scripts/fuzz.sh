#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/, and runs each for SECONDS on a
# corpus seeded from tests/fuzz/corpus and ../shared/data. Exits non-zero when
# a target crashes (its input is left in build-fuzz/crashes/TARGET/: add it to
# tests/fuzz/corpus/TARGET once fixed, so fuzz.replay.TARGET keeps it).
# Usage: scripts/fuzz.sh SECONDS [--with-vtk]   (needs clang and libclang-rt-14-dev)
# --with-vtk also fuzzes VTK's legacy and XML readers behind the adapter's
# wrapper (build-fuzz-vtk/, leak checks off: VTK 9.1 leaks on its error
# paths). It finds crashes inside VTK that the wrapper does not catch yet
# (tests/fuzz/vtk_crashes/README.md), so CI leaves it out.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:?usage: scripts/fuzz.sh SECONDS [--with-vtk]}"
with_vtk="${2:-}"
data="${PBVR_DATA_DIR:-../shared/data}"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_WITH_CUDA=OFF -DPBVR_WITH_VTK=OFF \
  -DPBVR_BUILD_TESTS=OFF -DPBVR_BUILD_BENCHMARKS=OFF -DPBVR_BUILD_FUZZERS=ON \
  "-DCMAKE_CXX_FLAGS=$flags -fsanitize=fuzzer-no-link" "-DCMAKE_C_FLAGS=$flags" >/dev/null
targets=(avs_ucd pbvm transfer_function pfm insitu_c_api)
vtk_targets=()
if [ "$with_vtk" = "--with-vtk" ]; then
  # VTK's readers behind the adapter's wrapper, in a build of their own (VTK on;
  # VTK itself is not instrumented, the wrapper and what it returns are).
  cmake -S . -B build-fuzz-vtk -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_WITH_CUDA=OFF -DPBVR_WITH_VTK=ON -DPBVR_WITH_RFA=OFF \
    -DPBVR_WITH_GUI=OFF -DPBVR_WITH_MPI=OFF -DPBVR_BUILD_TESTS=OFF -DPBVR_BUILD_BENCHMARKS=OFF \
    -DPBVR_BUILD_FUZZERS=ON "-DCMAKE_CXX_FLAGS=$flags -fsanitize=fuzzer-no-link" \
    "-DCMAKE_C_FLAGS=$flags" >/dev/null
  vtk_targets=(vtk_legacy vtk_xml)
  cmake --build build-fuzz-vtk -j2 --target "${vtk_targets[@]/#/fuzz_}" >/dev/null
fi
cmake --build build-fuzz -j2 --target "${targets[@]/#/fuzz_}" >/dev/null
failed=()
for target in "${targets[@]}" ${vtk_targets[@]+"${vtk_targets[@]}"}; do
  bin="build-fuzz/bin/fuzz_$target"
  leaks=1 may_return_null=0
  # VTK's arrays take their sizes from the file and report a failed malloc as
  # a read error: let malloc fail as it does outside ASan.
  if [[ "$target" == vtk_* ]]; then
    bin="build-fuzz-vtk/bin/fuzz_$target" leaks=0 may_return_null=1
  fi
  corpus="build-fuzz/corpus/$target"
  crashes="build-fuzz/crashes/$target"
  mkdir -p "$corpus" "$crashes"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/
  case "$target" in
    avs_ucd) cp "$data"/*.inp "$corpus"/ 2>/dev/null || true ;;
    # The small VTK files only: -max_len cuts the rest anyway.
    vtk_legacy) find "$data" -name '*.vtk' -size -64k -exec cp {} "$corpus"/ \; ;;
    vtk_xml) find "$data" -name '*.vtu' -size -64k -exec cp {} "$corpus"/ \; ;;
  esac
  echo "fuzz.sh: $target for $seconds s"
  if ! ASAN_OPTIONS="allocator_may_return_null=$may_return_null" "$bin" "$corpus" -max_total_time="$seconds" -max_len=65536 \
      -rss_limit_mb=2048 -detect_leaks="$leaks" -artifact_prefix="$crashes/" -print_final_stats=1 \
      >"build-fuzz/$target.log" 2>&1; then
    failed+=("$target")
    tail -n 30 "build-fuzz/$target.log" >&2
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added" "build-fuzz/$target.log" |
    tr '\n' ' '
  echo
done
if ((${#failed[@]} > 0)); then
  echo "fuzz.sh: crashes in: ${failed[*]} (inputs in build-fuzz/crashes/)" >&2
  exit 1
fi
echo "fuzz.sh: no crash in $((${#targets[@]} + ${#vtk_targets[@]})) targets, $seconds s each"
