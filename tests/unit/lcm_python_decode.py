#!/usr/bin/env python3
"""Decodes the C bindings' output (skuba-lcm-example --hex) with the Python bindings and checks
every field against the values the C program set. Exit code 0 when all match."""
import math
import subprocess
import sys

encoder, pydir = sys.argv[1], sys.argv[2]
sys.path.insert(0, pydir)
import skuba  # noqa: E402  (generated package)

lines = subprocess.run([encoder, "--hex"], check=True, capture_output=True, text=True).stdout.split()
msgs = {lines[i]: bytes.fromhex(lines[i + 1]) for i in range(0, len(lines), 2)}
failures = []


def check(name, got, want, tol=0.0):
    ok = math.isclose(got, want, abs_tol=tol) if isinstance(want, float) else got == want
    if not ok:
        failures.append("%s: got %r, want %r" % (name, got, want))


r = skuba.radio_frame_t.decode(msgs["skuba_radio_frame_t"])
check("radio.utime", r.utime, 1234567890123)
check("radio.team", r.team, skuba.radio_frame_t.TEAM_YELLOW)
check("radio.robot_id", r.robot_id, 5)
check("radio.sequence", r.sequence, 70000)
check("radio.length", r.length, 32)
check("radio.payload", bytes(r.payload), bytes((i * 7 + 1) & 0xFF for i in range(32)))

v = skuba.vision_detection_t.decode(msgs["skuba_vision_detection_t"])
check("vision.frame_number", v.frame_number, 9001)
check("vision.t_sent", v.t_sent, 12.5125)
check("vision.camera_id", v.camera_id, 1)
check("vision.n_robots_yellow", v.n_robots_yellow, 2)
check("vision.n_robots_blue", v.n_robots_blue, 0)
check("vision.yellow[0].x", v.robots_yellow[0].x, 1500.25)
check("vision.yellow[0].y", v.robots_yellow[0].y, -750.5)
check("vision.yellow[1].robot_id", v.robots_yellow[1].robot_id, 11)
check("vision.yellow[0].confidence", v.robots_yellow[0].confidence, 0.9, 1e-6)
check("vision.ball.x", v.balls[0].x, 12.5)

c = skuba.sim_control_t.decode(msgs["skuba_sim_control_t"])
check("control.run", c.run, skuba.sim_control_t.RUN_STEP)
check("control.step_us", c.step_us, 16667)
check("control.robot.theta", c.robots[0].theta, 3.0)
check("control.robot.present", c.robots[0].present, True)
check("control.ball.z", c.ball.z, 0.0215)
check("control.carpet", c.carpet, 2)
check("control.realism.sigma", c.realism.vision_position_sigma_m, 0.002)

f = skuba.referee_t.decode(msgs["skuba_referee_t"])
check("referee.command", f.command, skuba.referee_t.COMMAND_PREPARE_KICKOFF_BLUE)
check("referee.yellow.name", f.yellow.name, "Skuba")
check("referee.blue.name", f.blue.name, "Opponent")
check("referee.blue.yellow_cards", f.blue.yellow_cards, 1)
check("referee.blue_on_positive", f.blue_team_on_positive_half, True)
check("referee.next_command", f.next_command, skuba.referee_t.COMMAND_NORMAL_START)
check("referee.blue.foul_counter", f.blue.foul_counter, 3)
check("referee.blue.max_allowed_bots", f.blue.max_allowed_bots, 5)

for line in failures:
    print("MISMATCH", line)
print("%d messages, %d mismatches" % (len(msgs), len(failures)))
sys.exit(1 if failures or len(msgs) != 4 else 0)
