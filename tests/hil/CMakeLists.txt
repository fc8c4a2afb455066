# Hardware-in-the-loop tests: the firmware, unchanged, drives simulated robots.
skuba_gtest(test_hil_motion SOURCES test_hil_motion.cpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
