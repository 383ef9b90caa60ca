#!/usr/bin/env bash
# pbvr-rfa --gui in a real window (Xvfb, Mesa's software OpenGL, xdotool):
# the window opens while the treatment runs, the treatment finishes and
# writes its outputs with the window open, Escape closes it, exit status 0.
#   gui_run.sh PBVR_RFA WORK_DIR
set -euo pipefail
RFA=$1 WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK"
display=""
for n in $(seq 141 190); do
  if [ ! -e /tmp/.X11-unix/X$n ] && [ ! -e /tmp/.X$n-lock ]; then display=:$n; break; fi
done
[ -n "$display" ] || { echo "no free X display number" >&2; exit 1; }
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$WORK/xvfb.log" 2>&1 &
xvfb=$!
rfa=""
cleanup() {
  [ -n "$rfa" ] && kill "$rfa" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
}
trap cleanup EXIT
export DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1
for _ in $(seq 50); do xdotool getdisplaygeometry >/dev/null 2>&1 && break; sleep 0.1; done

"$RFA" --gui --out "$WORK/out" --tets 5000 --duration 40 --every 2 --size 160x120 \
  >"$WORK/rfa.out" 2>"$WORK/rfa.err" &
rfa=$!
wid=""
for _ in $(seq 150); do
  wid=$(xdotool search --name "pbvr-rfa" 2>/dev/null | head -1) && [ -n "$wid" ] && break
  sleep 0.1
done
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
rfa=""
[ "$status" -eq 0 ] || { echo "pbvr-rfa exited $status" >&2; cat "$WORK/rfa.err" >&2; exit 1; }
[ -f "$WORK/out/final.vtu" ] && [ -f "$WORK/out/death_0019.png" ] ||
  { echo "outputs missing" >&2; ls "$WORK/out" >&2; exit 1; }
echo "gui_run: window opened, treatment finished beside it, Escape closed it, exit 0"
