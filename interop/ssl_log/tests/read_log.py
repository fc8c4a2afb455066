"""Reads a league log written by the C++ writer with an independent reader (the format as
ssl-go-tools reads it: 'SSL_LOG_FILE', int32 version, records of int64 ns, int32 type,
int32 size, message; big-endian) and decodes the records with the generated Python code."""
import os
import struct
import subprocess
import sys
import tempfile

import ssl_gc_referee_message_pb2
import ssl_gc_tracked_pb2

path = os.path.join(tempfile.mkdtemp(), "sample.log")
subprocess.run([sys.argv[1], path], check=True)
with open(path, "rb") as f:
    assert f.read(12) == b"SSL_LOG_FILE"
    assert struct.unpack(">i", f.read(4))[0] == 1
    records = []
    while True:
        head = f.read(16)
        if not head:
            break
        t_ns, kind, size = struct.unpack(">qii", head)
        records.append((t_ns, kind, f.read(size)))
assert [k for _, k, _ in records] == [3, 5], records
ref = ssl_gc_referee_message_pb2.Referee.FromString(records[0][2])
assert ref.yellow.score == 1 and ref.command == ssl_gc_referee_message_pb2.Referee.PREPARE_KICKOFF_BLUE
assert records[0][0] == 1_700_000_003_000_000_000, records[0][0]
tracker = ssl_gc_tracked_pb2.TrackerWrapperPacket.FromString(records[1][2])
robot = tracker.tracked_frame.robots[0]
assert robot.robot_id.id == 2 and robot.robot_id.team == 1 and abs(robot.pos.x - 1.0) < 1e-6
assert abs(tracker.tracked_frame.balls[0].pos.x + 0.25) < 1e-6
print("league log reads:", len(records), "records")
