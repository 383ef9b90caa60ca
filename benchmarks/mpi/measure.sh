#!/usr/bin/env bash
# The compositing runs that benchmarks/mpi/cost_model.py fits and checks
# (docs/distributed.md): pbvr-mpi-render on a generated box of 48,000 tets at
# 1920x1080 and 3840x2160, level 3, 2, 4 and 8 ranks (oversubscribed on a
# small machine), contiguous and scattered parts, sparse, binary swap, radix-k,
# IceT (where built with it) and dense compositing (dense at 4K on 8 ranks
# left out: minutes), 5 frames each. WAYS="sparse icet" picks some.
# One CSV row a run on stdout: image,ranks,partition,strategy,composite ms
# (the slowest rank's median), the most keys a rank sent, tiles touched (sum).
#   benchmarks/mpi/measure.sh [BUILD_BIN] > runs.csv
set -euo pipefail
bin="${1:-build/bin}"
for size in "1920 1080" "3840 2160"; do
  read -r w h <<<"$size"
  for ranks in 2 4 8; do
    for part in contiguous scattered; do
      for way in ${WAYS:-sparse binary-swap radix-k icet dense}; do
        if [ "$way" = dense ] && [ "$w" = 3840 ] && [ "$ranks" = 8 ]; then continue; fi
        echo -n "${w}x${h},$ranks,$part,$way,"
        mpirun -n "$ranks" --oversubscribe "$bin/pbvr-mpi-render" --box 20 --width "$w" \
          --height "$h" --subpixel 3 --repeat 5 --partition "$part" --compositing "$way" \
          -o /tmp/pbvr-mpi-measure.png |
          sed -E 's/.*composite ([0-9.]+).*most keys sent by a rank ([0-9]+), tiles touched \(sum over ranks\) ([0-9]+)/\1,\2,\3/'
      done
    done
  done
done
