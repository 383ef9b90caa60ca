# Sourced by the window tests: starts Xvfb (Mesa's software OpenGL) on a free
# display number from FIRST, exports DISPLAY, and kills it and the process in
# $app (set by the caller) on exit.
#   xvfb_session FIRST LOG_FILE
xvfb_session() {
  local display="" n
  for n in $(seq "$1" $(($1 + 49))); do
    if [ ! -e /tmp/.X11-unix/X$n ] && [ ! -e /tmp/.X$n-lock ]; then display=:$n; break; fi
  done
  [ -n "$display" ] || { echo "no free X display number" >&2; exit 1; }
  Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$2" 2>&1 &
  xvfb=$!
  app=""
  trap '[ -n "$app" ] && kill "$app" 2>/dev/null; kill "$xvfb" 2>/dev/null || true' EXIT
  export DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1
  for _ in $(seq 50); do xdotool getdisplaygeometry >/dev/null 2>&1 && break; sleep 0.1; done
}

# window_of NAME: the id of the first window titled NAME, waiting up to 15 s.
window_of() {
  local wid=""
  for _ in $(seq 150); do
    wid=$(xdotool search --name "$1" 2>/dev/null | head -1) && [ -n "$wid" ] && break
    sleep 0.1
  done
  echo "$wid"
}
