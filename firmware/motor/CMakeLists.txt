# firmware/motor: FPGA reference models (commutation, hall capture, PWM gate with
# dead-time, quadrature), sensing (hall speed, hall/encoder check), the supervisor and
# the per-motor channel the 600 Hz robot loop calls (docs/motor_control.md).
skuba_fw_library(skuba_fw_motor
  SOURCES commutation.c hall_capture.c pwm_gate.c quadrature.c hall_speed.c
          hall_encoder_check.c motor_supervisor.c motor_channel.c
  DEPS skuba_fw_control skuba_fw_common)
