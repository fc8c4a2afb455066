# Processor-in-the-loop programs of the motor path (docs/motor_control.md):
#   motor_modules  the pure modules' checks and digests (identical on rv32 and natively)
#   motor_tick     five motor channels against integer plants; instructions per tick
skuba_pil_test(motor_modules SOURCES pil_motor_modules.c LIBS skuba_fw_motor COMPARE_NATIVE)
skuba_pil_test(motor_tick SOURCES pil_motor_tick.c LIBS skuba_fw_motor COMPARE_NATIVE)
