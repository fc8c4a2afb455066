# The soft-core images (soft-core build only). Memory budget: docs/firmware.md.
skuba_fw_image(skuba_robot_fw
  SOURCES robot_main.c startup.S
  LIBS skuba_hal_target skuba_fw_common
  LDSCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/main_board.ld)
