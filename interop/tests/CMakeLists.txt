# Tests of the league's interfaces (docs/ssl_interop.md).
# A grSim-style Python client (generated Python code only) drives a robot of
# `skuba-sim --ssl` in a private network namespace and sees it move in SSL-Vision.
add_test(NAME hil.ssl_sim_client
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hil_ssl_sim_client.py
          --sim $<TARGET_FILE:skuba-sim> --proto-python ${skuba_ssl_proto_PYTHON_DIR}:${SKUBA_GC_PYTHON_DIR})
set_tests_properties(hil.ssl_sim_client PROPERTIES LABELS hil TIMEOUT 180)

skuba_gtest(test_interop_conversions SOURCES test_interop_conversions.cpp
  LIBS skuba_interop skuba_sim skuba_fw_robot LABELS unit)
skuba_gtest(test_interop_fuzz SOURCES test_interop_fuzz.cpp LIBS skuba_interop skuba_fw_robot LABELS unit)

# skuba-ai against skuba-sim --ssl, only league protocols between them.
add_test(NAME hil.ssl_ai_vs_sim COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_ssl_ai_vs_sim.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(hil.ssl_ai_vs_sim PROPERTIES LABELS hil TIMEOUT 120)

# skuba-ai's field from SSL-Vision geometry, changed mid-game; malformed geometry dropped.
skuba_gtest(test_interop_ai_geometry SOURCES test_interop_ai_geometry.cpp LIBS skuba_interop skuba_ai_team LABELS unit)

# An open-loop RobotControl run against the same run on the AI's radio path, and where its
# sideways drift comes from (firmware in the loop).
skuba_gtest(test_interop_open_loop SOURCES test_interop_open_loop.cpp
  LIBS skuba_interop_sim skuba_sim_fil LABELS hil TIMEOUT 300)
