#!/usr/bin/env bash
# Starts lcm-spy with the project's LCM types on its classpath, so every SKUBA_* channel
# is decoded. Debian's lcm-spy wrapper passes -Xincgc, which Java 17 rejects; this runs
# the same class directly.
#
#   tools/lcm-spy.sh [--build DIR] [--field CHANNEL]... [lcm-spy options]
#                                    e.g. --lcm-url='udpm://239.255.76.67:7667?ttl=0'
#
# The jar carries the "Skuba field" plugin: right-click a SKUBA_VISION, SKUBA_GROUND_TRUTH or
# SKUBA_AI_DEBUG_* channel for the field view; --field CHANNEL opens it as soon as the channel
# appears (docs/viewer.md).
#
# To browse a log: lcm-logplayer-gui LOG (or lcm-logplayer LOG) in another terminal.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$here/build/native"
if [ "${1:-}" = "--build" ]; then
  build=$2
  shift 2
fi
env="$build/skuba-env.sh"
if [ ! -f "$env" ]; then
  echo "lcm-spy.sh: $env not found: build the project first (cmake --workflow --preset native)" >&2
  exit 1
fi
# shellcheck source=/dev/null
. "$env"
if [ ! -f "$SKUBA_LCM_JAR" ]; then
  echo "lcm-spy.sh: $SKUBA_LCM_JAR not built yet (cmake --build $build --target skuba_lcm_java)" >&2
  exit 1
fi
jchart=/usr/share/java/jchart2d.jar
for jar in "$LCM_JAR" "$jchart"; do
  [ -f "$jar" ] || { echo "lcm-spy.sh: $jar missing (tools/setup-debian.sh installs it)" >&2; exit 1; }
done
main=lcm.spy.Spy
for a in "$@"; do
  if [ "$a" = "--field" ]; then main=skuba.spy.FieldLauncher; fi
done
exec java -cp "$LCM_JAR:$jchart:$SKUBA_LCM_JAR" "$main" "$@"
