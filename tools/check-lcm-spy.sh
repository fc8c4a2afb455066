#!/usr/bin/env bash
# Starts lcm-spy through tools/lcm-spy.sh on a virtual display, publishes the example
# messages of every type with the C bindings (skuba-lcm-example), and saves a screenshot
# of lcm-spy's channel list: every channel must show its type and 0 undecodable. Then it
# starts lcm-spy again with the "Skuba field" plugin's views of the ground truth, vision and
# blue AI-debug channels open (tools/lcm-spy.sh --field), replays the viewer test's log
# (make_test_log, lcm-logplayer) and saves a screenshot of those views, which must show
# both team colours.
# Runs in a private network namespace with its own loopback multicast route, so it
# touches nothing else on the machine. Needs root (unshare -n) and tools/setup-debian.sh.
#
#   tools/check-lcm-spy.sh [OUTPUT.png]      (default build/native/lcm-spy-check.png;
#                                             the plugin's views go to OUTPUT-field.png)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/build/native/lcm-spy-check.png}
if [ "$(id -u)" -ne 0 ]; then
  echo "check-lcm-spy: needs root for its private network namespace (unshare -n); skipped" >&2
  exit 77
fi
if [ "${SKUBA_IN_NETNS:-}" != 1 ]; then
  if ! unshare -n true 2>/dev/null; then
    echo "check-lcm-spy: cannot make a network namespace here (unshare -n); skipped" >&2
    exit 77
  fi
  exec env SKUBA_IN_NETNS=1 unshare -n "$0" "$out"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo
display=:$((50 + RANDOM % 40))
Xvfb "$display" -screen 0 1600x840x24 >/dev/null 2>&1 &
xvfb=$!
player=
trap 'kill $spy $player $xvfb 2>/dev/null || true' EXIT
spy=
for _ in $(seq 50); do xdpyinfo -display "$display" >/dev/null 2>&1 && break; sleep 0.1; done
DISPLAY=$display "$here/tools/lcm-spy.sh" --lcm-url='udpm://239.255.76.67:7667?ttl=0' >/dev/null 2>&1 &
spy=$!
sleep 5 # the Java GUI takes a few seconds to come up
"$here/build/native/bin/skuba-lcm-example" --publish --count 6 --period-ms 300
sleep 1
xwd -root -silent -display "$display" | convert xwd:- "$out"
echo "lcm-spy screenshot: $out"

# ---- the field plugin ----------------------------------------------------------------------
field_out=${out%.png}-field.png
make_log=$here/build/native/tests/viewer/make_test_log
[ -x "$make_log" ] || { echo "check-lcm-spy: $make_log not built (cmake --build --preset native --target make_test_log)" >&2; exit 1; }
kill "$spy" 2>/dev/null || true
wait "$spy" 2>/dev/null || true
tmp=$(mktemp -d)
trap 'kill $spy $player $xvfb 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$make_log" "$tmp/field.lcmlog" >/dev/null
url='udpm://239.255.76.67:7667?ttl=0'
DISPLAY=$display "$here/tools/lcm-spy.sh" --field SKUBA_GROUND_TRUTH --field SKUBA_VISION \
  --field SKUBA_AI_DEBUG_BLUE --lcm-url="$url" >"$tmp/spy.out" 2>&1 &
spy=$!
sleep 4 # the Java GUI comes up
(while true; do lcm-logplayer --lcm-url="$url" "$tmp/field.lcmlog" >/dev/null 2>&1 || exit 0; done) &
player=$!
for _ in $(seq 150); do
  [ "$(grep -c 'opened the field view' "$tmp/spy.out" || true)" -ge 3 ] && break
  sleep 0.2
done
if [ "$(grep -c 'opened the field view' "$tmp/spy.out" || true)" -lt 3 ]; then
  echo "check-lcm-spy: the field views did not all open:" >&2
  cat "$tmp/spy.out" >&2
  exit 1
fi
sleep 2 # a few repaints with the replayed messages
xwd -root -silent -display "$display" | convert xwd:- "$field_out"
kill "$player" 2>/dev/null || true
# Both team colours (FieldPlugin.BLUE, .YELLOW) must be on screen: count their pixels.
count() { convert "$field_out" -alpha off -fuzz 6% -fill black +opaque "$1" -fill white -opaque "$1" -format '%[fx:int(mean*w*h)]' info:; }
blue=$(count '#1f5eff')
yellow=$(count '#ffd000')
echo "lcm-spy field views: $field_out ($blue blue and $yellow yellow pixels)"
if [ "$blue" -lt 50 ] || [ "$yellow" -lt 50 ]; then
  echo "check-lcm-spy: the field views show no robots" >&2
  exit 1
fi
