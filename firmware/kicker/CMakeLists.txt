# Kicker: the main board <-> kicker board link (both ends) and the kicker board's
# charge/kick state machine (its image: firmware/target/kicker_main.c).
skuba_fw_library(skuba_fw_kicker
  SOURCES link.c kicker.c
  DEPS skuba_fw_robot skuba_fw_common)
