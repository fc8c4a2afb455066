#!/usr/bin/env bash
# The main job: builds the project and plays a headless match in simulation.
#
# skuba-match runs, in one deterministic process over LCM: skuba-sim (six robots a side,
# every robot's main-board and kicker-board firmware in the loop against the ODE plant,
# two cameras with noise, a lossy radio), skuba-referee (the game controller and the
# auto-referee, SSL rules) and skuba-ai for each team. Two halves of 300 s of game time.
# It prints progress and the final score, and leaves the summary JSON and an LCM log:
#   lcm-logplayer build/native/main-job.lcmlog   with   tools/lcm-spy.sh
# Extra arguments go to skuba-match (skuba-match --help), e.g. --seed 4 --carpet 0.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
cmake --preset native >/dev/null
cmake --build --preset native
out=build/native
echo
exec "$out/bin/skuba-match" --blue 6 --yellow 6 --ai blue --ai yellow --half-s 300 --progress \
    --summary "$out/main-job-summary.json" --log "$out/main-job.lcmlog" "$@"
