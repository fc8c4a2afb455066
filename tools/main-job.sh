#!/usr/bin/env bash
# The main job: builds the project and plays a headless match in simulation.
#
# skuba-match runs skuba-sim (six blue robots, every robot's main-board and kicker-board
# firmware in the loop against the ODE plant, two cameras with noise, a lossy radio, a
# game controller) and skuba-ai for the blue team in one process over LCM, as fast as
# the machine allows. It stops after the first goal (or 60 s simulated), prints what
# happened (time to score, commands sent, frames lost) and leaves an LCM event log:
#   lcm-logplayer build/native/main-job.lcmlog   with   tools/lcm-spy.sh
# Extra arguments go to skuba-match (skuba-match --help), e.g. --seed 4 --carpet 0.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
cmake --preset native >/dev/null
cmake --build --preset native
log=build/native/main-job.lcmlog
echo
build/native/bin/skuba-match --blue 6 --yellow 0 --ai blue --duration 60 --goals 1 --log "$log" "$@"
