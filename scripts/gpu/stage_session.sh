#!/usr/bin/env bash
# Run here (no GPU): stages one GPU session's worth of checks into gpu/stage
# (ignored): the CUDA builds of the tests, the in-situ and RFA programs and
# bench_render, bench_render of a base revision to compare with, and the data
# they read (spx.inp, Blunt Fin and the default RFA mesh as .pbvm, made here:
# the GPU machine has neither VTK nor gmsh). Needs a CPU build in build/ with
# VTK and gmsh (the README's first command makes it).
#   scripts/gpu/stage_session.sh [BASE_REVISION [SECOND_BASE]]   (default 2f315dd)
# gpu/refs (bench_error_vs_time's reference cache, made here: benchmarks/README.md)
# is staged when it exists, for the CUDA time-to-error runs.
# Then: run(command="bash gpu/stage/session_run.sh", carry=["gpu/stage"], timeout_s=300).
set -euo pipefail
cd "$(dirname "$0")/../.."
base="${1:-2f315dd}"
base2="${2:-}"
export PATH=/usr/local/cuda/bin:$PATH
cuda=(-G Ninja -DCMAKE_CUDA_ARCHITECTURES=90 -DPBVR_WITH_CUDA=ON -DPBVR_WITH_VTK=OFF
      -DPBVR_WITH_GMSH=OFF -DPBVR_WITH_GUI=OFF -DPBVR_WITH_MPI=OFF)
cmake -S . -B gpu/build "${cuda[@]}" >/dev/null
cmake --build gpu/build -j2 --target pbvr_tests bench_render pbvr-render insitu_minimal \
  test_insitu_c pbvr-rfa rfa_app_tests bench_error_vs_time
rm -rf gpu/stage && mkdir -p gpu/stage/new gpu/stage/base gpu/stage/data
cp gpu/build/bin/{pbvr_tests,bench_render,bench_error_vs_time,pbvr-render,insitu_minimal,test_insitu_c,pbvr-rfa} \
   gpu/build/bin/rfa_app_tests gpu/build/bin/libbenchmark.so.1* gpu/stage/new/
if [ ! -d gpu/base-src ]; then git worktree add -f gpu/base-src "$base" >/dev/null; fi
git -C gpu/base-src checkout -q --detach "$base"
cmake -S gpu/base-src -B gpu/base-build -G Ninja -DCMAKE_CUDA_ARCHITECTURES=90 \
  -DPBVR_WITH_CUDA=ON -DPBVR_WITH_VTK=OFF >/dev/null
cmake --build gpu/base-build -j2 --target bench_render
cp gpu/base-build/bin/bench_render gpu/base-build/bin/libbenchmark.so.1* gpu/stage/base/
if [ -n "$base2" ]; then  # a second base (an older one), staged as base2
  if [ ! -d gpu/base2-src ]; then git worktree add -f gpu/base2-src "$base2" >/dev/null; fi
  git -C gpu/base2-src checkout -q --detach "$base2"
  cmake -S gpu/base2-src -B gpu/base2-build -G Ninja -DCMAKE_CUDA_ARCHITECTURES=90 \
    -DPBVR_WITH_CUDA=ON -DPBVR_WITH_VTK=OFF >/dev/null
  cmake --build gpu/base2-build -j2 --target bench_render
  mkdir -p gpu/stage/base2
  cp gpu/base2-build/bin/bench_render gpu/base2-build/bin/libbenchmark.so.1* gpu/stage/base2/
fi
if [ -d gpu/refs ]; then mkdir -p gpu/stage/refs && cp gpu/refs/*.pfm gpu/stage/refs/; fi
cp ../shared/data/spx.inp gpu/stage/data/
build/bin/pbvr-convert ../shared/data/bluntfin.vtu gpu/stage/data/bluntfin.pbvm --field Density
build/bin/pbvr-rfa --out gpu/rfa-mesh --tets 55000 --duration 1 \
  --save-mesh gpu/stage/data/liver55k.pbvm >/dev/null 2>&1
cp scripts/gpu/session_run.sh gpu/stage/
du -sh gpu/stage
