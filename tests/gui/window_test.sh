#!/usr/bin/env bash
# The viewer in a real window: Xvfb with Mesa's software OpenGL, driven by
# xdotool, checked from its screenshots (F12) and its --log of frame stats.
#   window_test.sh PBVR_VIEW MESH WORK_DIR
# Steps: the volume and the panel are on the first screenshot; a mouse drag
# orbits (azimuth changes, the image changes); ']' raises the subpixel level
# (the opacity-correct model then draws more particles); dragging the TF's
# last opacity point down lowers its opacity (fewer particles emitted, the
# image changes); Escape quits with status 0; with PBVR_RENDER, the image and
# settings F11 wrote after the orbit render to the same pixels in pbvr-render.
set -euo pipefail
VIEWER=$1 MESH=$2 WORK=$3 RENDER=${4:-}
CHECK="python3 $(dirname "$0")/window_check.py"
PANEL=380  # gui/src/panel.hpp kPanelWidth
LOG=$WORK/log.jsonl
rm -rf "$WORK" && mkdir -p "$WORK"

# shellcheck source=xvfb_session.sh
source "$(dirname "$0")/xvfb_session.sh"
xvfb_session 91 "$WORK/xvfb.log"

"$VIEWER" "$MESH" --size 960x640 --subpixel 2 --log "$LOG" --screenshot-dir "$WORK" \
  >"$WORK/viewer.out" 2>"$WORK/viewer.err" &
viewer=$! app=$!
wid=$(window_of pbvr-view)
[ -n "$wid" ] || { echo "no viewer window" >&2; cat "$WORK/viewer.err" >&2; exit 1; }
xdotool windowfocus --sync "$wid" 2>/dev/null || true
key() { xdotool windowfocus "$wid" 2>/dev/null || true; xdotool key "$@"; }
drag() {  # drag X0 Y0 X1 Y1, in window pixels, in steps ImGui sees
  xdotool mousemove --window "$wid" "$1" "$2"; sleep 0.1
  xdotool mousedown 1; sleep 0.1
  for i in 1 2 3 4 5 6 7 8; do
    xdotool mousemove --window "$wid" $(($1 + ($3 - $1) * i / 8)) $(($2 + ($4 - $2) * i / 8))
    sleep 0.05
  done
  sleep 0.1; xdotool mouseup 1; sleep 0.1
}
field() { python3 -c "import json,sys; v=json.loads(sys.argv[1]); print(eval(sys.argv[2]))" "$@"; }
screenshot() {  # screenshot N: the N-th F12, waits for its file and prints its path
  key F12
  $CHECK wait-shot "$LOG" 20 "$1"
}

echo "== the volume and the panel"
first=$($CHECK wait "$LOG" 60 frames_accumulated\>=4)
shot1=$(screenshot 1)
$CHECK shot "$shot1" $PANEL

echo "== orbit: a drag over the image"
drag 200 300 320 340
orbited=$($CHECK wait "$LOG" 30 azimuth\<-20 frames_accumulated\>=4)
echo "azimuth $(field "$orbited" "v['azimuth']"), elevation $(field "$orbited" "v['elevation']")"
shot2=$(screenshot 2)
$CHECK differ "$shot1" "$shot2" $PANEL 1.0

key F11  # the orbited view's image and settings, for pbvr-render below
image=$($CHECK wait-image "$LOG" 20 1)

echo "== subpixel level 2 -> 3 (']')"
before=$(field "$orbited" "v['particles_generated']")
key bracketright
raised=$($CHECK wait "$LOG" 30 subpixel_level==3 frames_accumulated\>=1)
after=$(field "$raised" "v['particles_generated']")
echo "particles generated: $before -> $after"
python3 -c "import sys; sys.exit(0 if $after > 1.5 * $before else 'expected about 9/4 times the particles')"

echo "== TF: drag the last opacity point from 1 down to about 0.2"
x=$(field "$raised" "int(v['tf_canvas'][0] + v['tf_canvas'][2] - 1)")
y=$(field "$raised" "int(v['tf_canvas'][1] + 1)")
y1=$(field "$raised" "int(v['tf_canvas'][1] + 0.8 * v['tf_canvas'][3])")
emitted=$(field "$($CHECK wait "$LOG" 30 frames_accumulated\>=2)" "v['particles_emitted']")
drag "$x" "$y" "$x" "$y1"
edited=$($CHECK wait "$LOG" 30 opacity.1.1\<0.4 frames_accumulated\>=2)
echo "opacity points $(field "$edited" "v['opacity']"), emitted $emitted -> $(field "$edited" "v['particles_emitted']")"
python3 -c "import sys; sys.exit(0 if $(field "$edited" "v['particles_emitted']") < 0.8 * $emitted else 'expected fewer particles emitted')"
shot3=$(screenshot 3)
$CHECK differ "$shot2" "$shot3" $PANEL 1.0

echo "== Escape quits cleanly"
key Escape
status=0
for _ in $(seq 100); do kill -0 "$viewer" 2>/dev/null || break; sleep 0.1; done
wait "$viewer" || status=$?
viewer="" app=""
cat "$WORK/viewer.out"
[ "$status" -eq 0 ] || { echo "viewer exited with $status" >&2; cat "$WORK/viewer.err" >&2; exit 1; }
grep -q "UI frames" "$WORK/viewer.out"

if [ -n "$RENDER" ]; then
  echo "== pbvr-render --settings renders the viewer's image (F11) pixel for pixel"
  echo "$image.json: $(field "$(cat "$image.json")" "v['progressive']")"
  "$RENDER" "$MESH" --settings "$image.json" -o "$WORK/render.png" >"$WORK/render.out"
  $CHECK same "$image.png" "$WORK/render.png"
fi
echo "window test passed"
