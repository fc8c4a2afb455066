# Processor-in-the-loop programs (see tests/pil/pil.h and cmake/SkubaBuild.cmake).
skuba_pil_test(harness SOURCES pil_selftest.c LIBS skuba_fw_common COMPARE_NATIVE)
add_subdirectory(motor)
add_subdirectory(robot)
