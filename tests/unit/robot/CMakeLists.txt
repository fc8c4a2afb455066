# Radio protocol, kinematics, kicker link and kicker board firmware (issue 4).
skuba_gtest(test_radio SOURCES test_radio.cpp LIBS skuba_fw_robot)
skuba_gtest(test_kinematics SOURCES test_kinematics.cpp LIBS skuba_fw_robot Eigen3::Eigen)
skuba_gtest(test_kicker_link SOURCES test_kicker_link.cpp LIBS skuba_fw_kicker)
skuba_gtest(test_kicker SOURCES test_kicker.cpp LIBS skuba_fw_kicker)
# The two kicker HAL sides define the same functions: one test program each.
skuba_gtest(test_kicker_hal_target SOURCES test_kicker_hal_target.cpp LIBS skuba_kicker_hal_target)
skuba_gtest(test_kicker_hal_sim SOURCES test_kicker_hal_sim.cpp LIBS skuba_kicker_hal_sim skuba_fw_kicker)
