# Robot protocol and motion math: radio codec and parser (both ends use it), omni-wheel
# kinematics, and the byte-stream framing shared with the kicker link.
skuba_fw_library(skuba_fw_robot
  SOURCES frame.c radio.c kinematics.c
  DEPS skuba_fw_common)
