# firmware/control: FIR, PI, torque-to-duty (eq. 8/11), over-current limiter
# (docs/motor_control.md).
skuba_fw_library(skuba_fw_control
  SOURCES fir.c pi.c torque_control.c current_limit.c
  DEPS skuba_fw_common)
