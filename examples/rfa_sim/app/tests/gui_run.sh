#!/usr/bin/env bash
# pbvr-rfa --gui in a real window (Xvfb, Mesa's software OpenGL, xdotool):
# the window opens while the treatment runs, the treatment finishes and
# writes its outputs with the window open, Escape closes it, exit status 0.
#   gui_run.sh PBVR_RFA WORK_DIR
set -euo pipefail
RFA=$1 WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK"
# shellcheck source=../../../../tests/gui/xvfb_session.sh
source "$(dirname "$0")/../../../../tests/gui/xvfb_session.sh"
xvfb_session 141 "$WORK/xvfb.log"

"$RFA" --gui --out "$WORK/out" --tets 5000 --duration 40 --every 2 --size 160x120 \
  >"$WORK/rfa.out" 2>"$WORK/rfa.err" &
rfa=$! app=$!
wid=$(window_of pbvr-rfa)
[ -n "$wid" ] || { echo "no pbvr-rfa window" >&2; cat "$WORK/rfa.err" >&2; exit 1; }
echo "window $wid open"
# The treatment goes on beside the window and finishes with it open.
for _ in $(seq 600); do
  grep -q '"status": "ok"' "$WORK/out/summary.json" 2>/dev/null && break
  kill -0 "$rfa" 2>/dev/null || break
  sleep 0.1
done
grep -q '"status": "ok"' "$WORK/out/summary.json" ||
  { echo "the treatment did not finish beside the window" >&2; cat "$WORK/rfa.err" >&2; exit 1; }
kill -0 "$rfa" || { echo "pbvr-rfa exited before its window was closed" >&2; exit 1; }
echo "treatment finished, window still open"
xdotool windowfocus --sync "$wid" 2>/dev/null || true
xdotool key --window "$wid" Escape
status=0
for _ in $(seq 100); do kill -0 "$rfa" 2>/dev/null || break; sleep 0.1; done
wait "$rfa" || status=$?
app=""
[ "$status" -eq 0 ] || { echo "pbvr-rfa exited $status" >&2; cat "$WORK/rfa.err" >&2; exit 1; }
[ -f "$WORK/out/final.vtu" ] && [ -f "$WORK/out/death_0019.png" ] ||
  { echo "outputs missing" >&2; ls "$WORK/out" >&2; exit 1; }
echo "gui_run: window opened, treatment finished beside it, Escape closed it, exit 0"
