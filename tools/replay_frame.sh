#!/bin/sh
# One frame of a replay page as a PNG, by headless Chromium (Debian's chromium, with WebGL in
# software): tools/replay_frame.sh PAGE.html T_S OUT.png [WIDTHxHEIGHT] draws the page at
# t = T_S seconds (its #t= address) in a window of 1200x800 pixels unless given.
set -eu
if [ $# -lt 3 ]; then
  echo "usage: tools/replay_frame.sh PAGE.html T_S OUT.png [WIDTHxHEIGHT]" >&2
  exit 2
fi
page=$(realpath "$1")
size=$(echo "${4:-1200x800}" | tr x ,)
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
chromium --headless=new --no-sandbox --disable-gpu --use-angle=swiftshader \
  --enable-unsafe-swiftshader --disable-background-networking --disable-component-update \
  --disable-sync --no-first-run --disable-quic --user-data-dir="$profile" \
  --window-size="$size" --virtual-time-budget=10000 --screenshot="$3" \
  "file://$page#t=$2" 2>/dev/null
test -s "$3"
echo "wrote $3"
