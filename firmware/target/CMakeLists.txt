# The soft-core images (soft-core build only). Memory budget: docs/firmware.md.
skuba_fw_image(skuba_robot_fw
  SOURCES robot_main.c startup.S
  LIBS skuba_fw_app skuba_fw_robot skuba_fw_kicker skuba_fw_motor skuba_fw_control skuba_hal_target
       skuba_fw_common
  LDSCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/main_board.ld)

# The kicker board's image: 8 KiB code + 2 KiB RAM (kicker_board.ld, docs/kicker.md).
skuba_fw_image(skuba_kicker_fw
  SOURCES kicker_main.c startup.S
  LIBS skuba_fw_app skuba_kicker_hal_target skuba_fw_kicker skuba_fw_robot skuba_fw_common
  LDSCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/kicker_board.ld)
