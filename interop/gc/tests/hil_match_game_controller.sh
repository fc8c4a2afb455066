#!/usr/bin/env bash
# skuba-match --game-controller PATH against a stand-in for the official
# ssl-game-controller in its CI mode (fake_ci_controller.py, built from the generated
# Python code): the match runs on the controller's Referee messages, sends it simulated
# time and tracker packets, and every failure of the controller (missing, not
# executable, exits at once, speaks garbage, closes) ends the match with a message and
# exit code 1, never a crash. Runs in a private network namespace (the controller's CI
# port 10009 and its multicast stay inside).
#
#   hil_match_game_controller.sh BIN_DIR FAKE_CONTROLLER   (PYTHONPATH: generated modules)
set -uo pipefail
bin=$1
fake=$2
. "$(dirname "${BASH_SOURCE[0]}")/../../../tools/private-netns.sh"
pass=0
fail=0
check() { # description, command...
  local what=$1
  shift
  if "$@"; then echo "ok    $what"; pass=$((pass + 1)); else echo "FAIL  $what"; fail=$((fail + 1)); fi
}
match() { # name, extra options...: runs skuba-match, keeps stdout, stderr and exit code
  local name=$1
  shift
  "$bin/skuba-match" --blue 2 --yellow 2 --half-s 60 --seed 3 --gc-workdir "$out/$name-gc" "$@" \
    >"$out/$name.out" 2>"$out/$name.err"
  echo $? >"$out/$name.rc"
  cat "$out/$name.out" "$out/$name.err"
  if [ -f "$out/$name-gc/ssl-game-controller.log" ]; then cat "$out/$name-gc/ssl-game-controller.log"; fi
}
rc() { cat "$out/$1.rc"; }
gclog() { cat "$out/$1-gc/ssl-game-controller.log"; }

# A whole (scripted) match: yellow scores 1 s after the kick-off, the game ends 2 s after it.
match play --game-controller "$fake" --summary "$out/play.json" --ssl-log "$out/play.log"
check "the match with the controller ends normally (exit 0)" test "$(rc play)" = 0
check "the final score is the controller's: blue 0 : 1 yellow" grep -q "final score: blue 0 : 1 yellow  (post game; official game controller)" "$out/play.out"
check "the controller was started with its documented CI-mode flags" \
  grep -q "started with -timeAcquisitionMode ci -ciAddress 127.0.0.1:10009 -address 127.0.0.1:8081" <(gclog play)
check "the match sent division B and blue's kick-off" grep -q "config division DIV_B first kick-off BLUE" <(gclog play)
check "STOP, KICKOFF for blue, then NORMAL_START (after the preparation time)" \
  bash -c "grep -o 'command [A-Z_]* for [A-Z]*' '$out/play-gc/ssl-game-controller.log' | head -3 | tr '\n' , | grep -q 'command STOP for UNKNOWN,command KICKOFF for BLUE,command NORMAL_START for UNKNOWN,'"
check "one input per 60 Hz ground-truth sample: time steps of 16.666 or 16.667 ms (in ns)" grep -q "timestamp steps 16666000..16667000 ns" <(gclog play)
check "the first timestamp is the CI epoch (1700000000 s) plus the first sample" grep -q "first timestamp 17000000000" <(gclog play)
check "every tracker packet has the 4 robots and 1 ball" grep -q "tracker robots per frame \[4\], balls \[1\]" <(gclog play)
check "the summary names the controller and its score" grep -q '"referee": "ssl-game-controller (ci)", "score": {"blue": 0, "yellow": 1}' "$out/play.json"
check "the league log has the controller's referee messages" test -s "$out/play.log"

# The project's auto-referee as the controller's autoref: 30 s of 3 v 3 play (no goal; at least
# one event: the AI of commit 34073a3 played the first 15 s of this seed without a foul or
# the ball leaving the field).
SKUBA_FAKE_GC_GOAL_AFTER_S=100 SKUBA_FAKE_GC_END_AFTER_S=30 match autoref --blue 3 --yellow 3 --game-controller "$fake"
sent=$(grep -o '[0-9]* game events from the auto-referee' "$out/autoref.out" | awk '{print $1}')
got=$(grep -c 'fake-gc: game event' "$out/autoref-gc/ssl-game-controller.log")
check "the auto-referee's game events reach the controller as game event changes ($sent sent, $got received)" \
  bash -c "test ${sent:-0} -ge 1 && test ${sent:-0} = $got"

# Error paths: a clear message and exit code 1.
match missing --no-ai --game-controller "$out/no-such-controller"
check "a missing binary: exit 1" test "$(rc missing)" = 1
check "a missing binary: 'cannot execute ...: No such file or directory'" grep -q "cannot execute '$out/no-such-controller': No such file or directory" "$out/missing.err"

cp "$fake" "$out/not-executable"
chmod -x "$out/not-executable"
match noexec --no-ai --game-controller "$out/not-executable"
check "a file without the execute bit: exit 1 and 'not executable'" bash -c "test $(rc noexec) = 1 && grep -q 'not executable' '$out/noexec.err'"

match dir --no-ai --game-controller "$out"
check "a directory: exit 1 and 'not a regular file'" bash -c "test $(rc dir) = 1 && grep -q 'not a regular file' '$out/dir.err'"

SKUBA_FAKE_GC_MODE=exit match exits --no-ai --game-controller "$fake"
check "a controller that exits at once: exit 1, 'exited with code 3'" bash -c "test $(rc exits) = 1 && grep -q 'exited with code 3' '$out/exits.err'"

(cd "$(dirname "$fake")" && SKUBA_FAKE_GC_MODE=exit match relative --no-ai --game-controller "./$(basename "$fake")")
check "a relative path means the same in the controller's working directory (it ran: code 3, not 127)" \
  grep -q 'exited with code 3' "$out/relative.err"

SKUBA_FAKE_GC_MODE=garbage match garbage --no-ai --game-controller "$fake"
check "a controller that speaks garbage: exit 1, the connection is dropped" bash -c "test $(rc garbage) = 1 && grep -q 'sent bytes that are not length-delimited messages; the CI connection was dropped' '$out/garbage.err'"

SKUBA_FAKE_GC_MODE=close match close --no-ai --game-controller "$fake"
check "a controller that closes the connection: exit 1 with a message" bash -c "test $(rc close) = 1 && grep -q 'closed the CI connection' '$out/close.err'"

SKUBA_FAKE_GC_MODE=incomplete match incomplete --no-ai --game-controller "$fake"
check "a controller whose answers are not complete CiOutputs: exit 1 with a message" \
  bash -c "test $(rc incomplete) = 1 && grep -q 'answers with messages that are not CiOutput' '$out/incomplete.err'"

SKUBA_FAKE_GC_MODE=silent match silent --no-ai --game-controller "$fake"
check "a controller that never answers: exit 1 after three unanswered inputs" \
  bash -c "test $(rc silent) = 1 && grep -q 'stopped answering CI inputs' '$out/silent.err'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
