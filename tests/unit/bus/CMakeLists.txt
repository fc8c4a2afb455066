skuba_gtest(test_bus SOURCES test_bus.cpp LIBS skuba_bus)
