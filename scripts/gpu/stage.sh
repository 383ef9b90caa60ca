#!/usr/bin/env bash
# Run here (no GPU): builds the GPU binaries for sm_90 and stages them with the
# data they read into gpu/stage, a folder .git/info/exclude ignores, for the
# device tool to carry. Usage: scripts/gpu/stage.sh [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
data="${1:-../shared/data}"
# Without VTK: the GPU machine has none, and the staged pbvr-render must not
# need its libraries (VTK meshes travel as .pbvm, made by pbvr-convert).
cmake -S . -B gpu/build -G Ninja -DCMAKE_CUDA_ARCHITECTURES=90 -DPBVR_WITH_CUDA=ON \
  -DPBVR_WITH_VTK=OFF >/dev/null
cmake --build gpu/build -j2
rm -rf gpu/stage && mkdir -p gpu/stage/data
cp gpu/build/bin/pbvr_tests gpu/build/bin/bench_render gpu/build/bin/pbvr-render \
   gpu/build/bin/bench_error_vs_time gpu/build/bin/bench_gpu_limits \
   gpu/build/bin/libbenchmark.so.1* gpu/stage/
cp "$data/spx.inp" gpu/stage/data/
# bench_render reads Blunt Fin as .pbvm (pbvr-convert makes it; the GPU machine has no VTK).
if [ -f gpu/refs/bluntfin.pbvm ]; then cp gpu/refs/bluntfin.pbvm gpu/stage/data/; fi
cp scripts/gpu/run.sh scripts/gpu/sweep.sh gpu/stage/
# Cached reference images and converted VTK meshes for bench_error_vs_time
# (made here: the GPU machine has no VTK, and references take CPU minutes).
if [ -d gpu/refs ]; then cp -r gpu/refs gpu/stage/refs; fi
du -sh gpu/stage
