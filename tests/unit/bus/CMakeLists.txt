skuba_gtest(test_bus SOURCES test_bus.cpp LIBS skuba_bus)
skuba_gtest(test_lcm_hostile SOURCES test_lcm_hostile.cpp LIBS skuba_bus)
find_package(Threads REQUIRED)
skuba_gtest(test_outbox SOURCES test_outbox.cpp LIBS skuba_bus Threads::Threads)
