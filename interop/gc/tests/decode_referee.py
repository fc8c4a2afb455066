"""The generated Python code decodes the league bytes the C++ mapping makes of a referee_t
after a blue goal (printed by gc_write_referee, the program given as the argument)."""
import subprocess
import sys

import ssl_gc_game_event_pb2
import ssl_gc_referee_message_pb2

hex_bytes = subprocess.run([sys.argv[1]], check=True, capture_output=True, text=True).stdout.strip()
ref = ssl_gc_referee_message_pb2.Referee.FromString(bytes.fromhex(hex_bytes))
Referee = ssl_gc_referee_message_pb2.Referee
assert ref.blue.score == 1 and ref.yellow.score == 0, ref
assert ref.stage == Referee.NORMAL_FIRST_HALF
assert ref.command == Referee.PREPARE_KICKOFF_YELLOW
assert ref.next_command == Referee.NORMAL_START
assert ref.packet_timestamp == 1_700_000_012_000_000
assert ref.stage_time_left == 288_000_000
assert ref.blue.timeout_time == 300_000_000 and ref.blue.name == "Blue"
assert ref.blue_team_on_positive_half
assert len(ref.game_events) == 1
goal = ref.game_events[0]
assert goal.type == ssl_gc_game_event_pb2.GameEvent.GOAL
assert goal.WhichOneof("event") == "goal"
assert goal.goal.kicking_bot == 4 and abs(goal.goal.location.x - 4.5) < 1e-6
print("referee decodes: blue", ref.blue.score, "yellow", ref.yellow.score, "after", goal.type)
