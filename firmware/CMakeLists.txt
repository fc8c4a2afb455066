# Portable firmware libraries (C11, integer only, no globals, no HAL), built natively
# for tests and the simulator, and for rv32 in the soft-core build.
skuba_fw_library(skuba_fw_common SOURCES common/crc16.c)

add_subdirectory(motor)
add_subdirectory(control)
add_subdirectory(robot)
add_subdirectory(kicker)
add_subdirectory(app)
add_subdirectory(target)
