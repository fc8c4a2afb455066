# Unit tests of firmware/motor and firmware/control (docs/motor_control.md).
skuba_gtest(test_motor_closed_loop SOURCES test_closed_loop.cpp LIBS skuba_fw_motor)
skuba_gtest(test_motor_commutation SOURCES test_commutation.cpp LIBS skuba_fw_motor)
skuba_gtest(test_motor_pwm_gate SOURCES test_pwm_gate.cpp LIBS skuba_fw_motor TIMEOUT 300)
skuba_gtest(test_motor_quadrature SOURCES test_quadrature.cpp LIBS skuba_fw_motor)
skuba_gtest(test_motor_sensing SOURCES test_sensing.cpp LIBS skuba_fw_motor)
skuba_gtest(test_motor_control SOURCES test_control.cpp LIBS skuba_fw_control)
skuba_gtest(test_motor_channel SOURCES test_channel.cpp LIBS skuba_fw_motor skuba_hal_contract)
