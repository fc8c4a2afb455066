# Hardware-in-the-loop tests: the firmware, unchanged, drives simulated robots.
skuba_gtest(test_hil_motion SOURCES test_hil_motion.cpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_trapezoid SOURCES test_hil_trapezoid.cpp hil_rig.hpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_dribbler SOURCES test_hil_dribbler.cpp hil_rig.hpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_hall_fault SOURCES test_hil_hall_fault.cpp hil_rig.hpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_kicker SOURCES test_hil_kicker.cpp hil_rig.hpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_determinism SOURCES test_hil_determinism.cpp hil_rig.hpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_threads SOURCES test_hil_threads.cpp
  LIBS skuba_sim_fil skuba_ai_radio skuba_match LABELS hil TIMEOUT 900)
skuba_gtest(test_hil_match SOURCES test_hil_match.cpp LIBS skuba_match LABELS hil TIMEOUT 900)
skuba_gtest(test_hil_match_faults SOURCES test_hil_match_faults.cpp LIBS skuba_match skuba_fw_app skuba_fw_robot LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_sim_control SOURCES test_hil_sim_control.cpp LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_table2 SOURCES test_hil_table2.cpp LIBS skuba_experiments LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_calibration SOURCES test_hil_calibration.cpp LIBS skuba_experiments LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_replay SOURCES test_hil_replay.cpp LIBS skuba_match LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_ai_skills SOURCES test_hil_ai_skills.cpp hil_rig.hpp hil_fixture.hpp LIBS skuba_sim_fil skuba_ai_team LABELS hil TIMEOUT 600)
skuba_gtest(test_hil_fault_matrix SOURCES test_hil_fault_matrix.cpp hil_fixture.hpp
  LIBS skuba_sim_fil skuba_ai_radio LABELS hil TIMEOUT 600)
