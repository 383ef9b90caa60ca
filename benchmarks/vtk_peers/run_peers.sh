#!/usr/bin/env bash
# Runs bench_vtk_peers on SPX and Blunt Fin with all three VTK mappers at
# 512x512 under Xvfb and collects the CSV lines in $OUT_DIR/peers.csv.
#
# Settings come from the environment (defaults in brackets):
#   BUILD_DIR       build folder holding bin/bench_vtk_peers [build]
#   DATA_DIR        folder of spx.vtu and bluntfin.vtu [../shared/data beside the checkout]
#   OUT_DIR         images, logs and peers.csv [vtk_peers_out]
#   TF              preset or TF file [rainbow]
#   OPACITY         peak opacity of the preset; empty for a TF file [0.3]
#   UNIT_DISTANCE   unit distance in world units; empty: UNIT_FRACTION of the diagonal []
#   UNIT_FRACTION   unit distance as a fraction of the bounding-box diagonal [0.05]
#   SIZE            image size [512x512]
#   FRAMES          timed frames of PT and ray cast [5]
#   ZSWEEP_FRAMES   timed ZSweep frames on SPX [5]
#   ZSWEEP_FRAMES_BLUNTFIN  timed ZSweep frames on Blunt Fin (seconds each) [2]
#   REFERENCE_DIR   when it holds spx.pfm / bluntfin.pfm, errors are measured against them []
# Arguments after the script name go to every bench_vtk_peers call
# (e.g. --integrator preintegration, --azimuth 30).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
DATA_DIR=${DATA_DIR:-$repo/../shared/data}
OUT_DIR=${OUT_DIR:-vtk_peers_out}
TF=${TF:-rainbow}
OPACITY=${OPACITY-0.3}
UNIT_DISTANCE=${UNIT_DISTANCE:-}
UNIT_FRACTION=${UNIT_FRACTION:-0.05}
SIZE=${SIZE:-512x512}
FRAMES=${FRAMES:-5}
ZSWEEP_FRAMES=${ZSWEEP_FRAMES:-5}
ZSWEEP_FRAMES_BLUNTFIN=${ZSWEEP_FRAMES_BLUNTFIN:-2}
REFERENCE_DIR=${REFERENCE_DIR:-}

bench=$BUILD_DIR/bin/bench_vtk_peers
[[ $bench = /* ]] || bench=$repo/$bench
if [[ ! -x $bench ]]; then
  echo "run_peers.sh: $bench not found (configure with VTK and build bench_vtk_peers)" >&2
  exit 1
fi
command -v xvfb-run > /dev/null || { echo "run_peers.sh: xvfb-run not found" >&2; exit 1; }
mkdir -p "$OUT_DIR"
csv=$OUT_DIR/peers.csv
rm -f "$csv"

scene=(--tf "$TF" --size "$SIZE")
[[ -n $OPACITY ]] && scene+=(--opacity "$OPACITY")
if [[ -n $UNIT_DISTANCE ]]; then
  scene+=(--unit-distance "$UNIT_DISTANCE")
else
  scene+=(--unit-distance-diagonal "$UNIT_FRACTION")
fi

# One Xvfb per call, as the mappers would get on a headless node.
run() {
  local stem=$1 field=$2 mappers=$3 frames=$4
  shift 4
  local reference=()
  [[ -n $REFERENCE_DIR && -f $REFERENCE_DIR/$stem.pfm ]] && reference=(--reference "$REFERENCE_DIR/$stem.pfm")
  echo "run_peers.sh: $stem $mappers, $frames frames, load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  xvfb-run -a -s "-screen 0 1280x1024x24" "$bench" --mesh "$DATA_DIR/$stem.vtu" --field "$field" \
    "${scene[@]}" --mapper "$mappers" --frames "$frames" --out-prefix "$OUT_DIR/$stem" \
    --csv "$csv" "${reference[@]}" "$@" 2>> "$OUT_DIR/$stem.log" > /dev/null
}

rm -f "$OUT_DIR/spx.log" "$OUT_DIR/bluntfin.log"
run spx density pt,raycast "$FRAMES" "$@"
run spx density zsweep "$ZSWEEP_FRAMES" "$@"
run bluntfin Density pt,raycast "$FRAMES" "$@"
run bluntfin Density zsweep "$ZSWEEP_FRAMES_BLUNTFIN" "$@"

grep -h "unit distance\|median\|RMSE" "$OUT_DIR/spx.log" "$OUT_DIR/bluntfin.log" >&2
cat "$csv"
