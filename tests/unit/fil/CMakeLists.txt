skuba_gtest(test_scheduler SOURCES test_scheduler.cpp LIBS skuba_sim_fil)
