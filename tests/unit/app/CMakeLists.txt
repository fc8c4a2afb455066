skuba_gtest(test_robot_loop SOURCES test_robot_loop.cpp LIBS skuba_fw_app)
