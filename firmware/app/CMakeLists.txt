# The loops over the HAL: the main board's 600 Hz robot loop (pure robot_step in
# robot.c, its HAL wrapper robot_app.c) and the kicker board's 1 kHz loop (kicker_app.c).
# The images' main() and the simulator call the same functions.
skuba_fw_library(skuba_fw_app SOURCES robot.c robot_app.c kicker_app.c
  DEPS skuba_fw_robot skuba_fw_kicker skuba_fw_motor skuba_fw_control skuba_hal_contract)
