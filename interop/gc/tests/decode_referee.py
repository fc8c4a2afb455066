"""The generated Python code decodes the league bytes of a Referee after a blue goal and a
CiOutput carrying one (hex made by the C++ mapping; see gc_protocol_test.cpp)."""
import sys

import ssl_gc_ci_pb2
import ssl_gc_referee_message_pb2

CI_OUTPUT = ("440a420890cef9c0c1c48203100120012803308080f9c0c1c482033a130a015910001800280030043880c6868f01400042130a014210"
             "011800280030043880c6868f014000")

data = bytes.fromhex(CI_OUTPUT)
size = data[0]
assert size == len(data) - 1, "one-byte varint size prefix"
out = ssl_gc_ci_pb2.CiOutput.FromString(data[1:])
ref = out.referee_msg
assert ref.blue.score == 1 and ref.yellow.score == 0, ref
assert ref.command == ssl_gc_referee_message_pb2.Referee.STOP
assert ref.stage == ssl_gc_referee_message_pb2.Referee.NORMAL_FIRST_HALF
assert ref.blue.timeout_time == 300_000_000
print("referee decodes: blue", ref.blue.score, "yellow", ref.yellow.score)
sys.exit(0)
