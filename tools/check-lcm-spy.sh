#!/usr/bin/env bash
# Starts lcm-spy through tools/lcm-spy.sh on a virtual display, publishes the example
# messages of every type with the C bindings (skuba-lcm-example), and saves a screenshot
# of lcm-spy's channel list: every channel must show its type and 0 undecodable.
# Runs in a private network namespace with its own loopback multicast route, so it
# touches nothing else on the machine. Needs root (unshare -n) and tools/setup-debian.sh.
#
#   tools/check-lcm-spy.sh [OUTPUT.png]      (default build/native/lcm-spy-check.png)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/build/native/lcm-spy-check.png}
if [ "${SKUBA_IN_NETNS:-}" != 1 ]; then
  exec env SKUBA_IN_NETNS=1 unshare -n "$0" "$out"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo
display=:$((50 + RANDOM % 40))
Xvfb "$display" -screen 0 1024x640x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $spy $xvfb 2>/dev/null || true' EXIT
spy=
for _ in $(seq 50); do xdpyinfo -display "$display" >/dev/null 2>&1 && break; sleep 0.1; done
DISPLAY=$display "$here/tools/lcm-spy.sh" --lcm-url='udpm://239.255.76.67:7667?ttl=0' >/dev/null 2>&1 &
spy=$!
sleep 5 # the Java GUI takes a few seconds to come up
"$here/build/native/bin/skuba-lcm-example" --publish --count 6 --period-ms 300
sleep 1
xwd -root -silent -display "$display" | convert xwd:- "$out"
echo "lcm-spy screenshot: $out"
