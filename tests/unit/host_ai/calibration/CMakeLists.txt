skuba_gtest(test_body_gain SOURCES test_body_gain.cpp LIBS skuba_ai_calibration skuba_fw_robot LABELS unit)
