# Radio parser, kinematics and kicker state machine on the soft core (issue 4).
skuba_pil_test(robot_protocol SOURCES pil_robot_protocol.c LIBS skuba_fw_kicker skuba_fw_robot skuba_fw_common COMPARE_NATIVE)
