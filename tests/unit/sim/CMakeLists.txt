# Unit tests of the simulator's plant (sim/, docs/simulator.md).
skuba_gtest(test_sim_motor SOURCES test_motor.cpp test_power.cpp LIBS skuba_sim)
skuba_gtest(test_sim_world SOURCES test_drive.cpp test_ball.cpp test_kicker_dribbler.cpp test_world_leaving.cpp LIBS skuba_sim)
skuba_gtest(test_sim_sensors SOURCES test_camera.cpp test_radio.cpp test_determinism.cpp test_random.cpp LIBS skuba_sim)
skuba_gtest(test_sim_thread_pool SOURCES test_thread_pool.cpp LIBS skuba_sim)
