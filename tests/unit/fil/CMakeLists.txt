skuba_gtest(test_scheduler SOURCES test_scheduler.cpp LIBS skuba_sim_fil)
skuba_gtest(test_hal_bridge SOURCES test_hal_bridge.cpp LIBS skuba_sim_fil)
