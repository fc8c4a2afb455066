# Tests of host_ai/control (docs/host_ai_control.md).
skuba_gtest(test_ai_trajectory_1d SOURCES test_trajectory_1d.cpp LIBS skuba_ai_control)
skuba_gtest(test_ai_trajectory_2d SOURCES test_trajectory_2d.cpp LIBS skuba_ai_control)
# 1000 seeded fields: 18 s in RelWithDebInfo, several minutes under the sanitizers.
skuba_gtest(test_ai_planners SOURCES test_planners.cpp LIBS skuba_ai_control TIMEOUT 900)
skuba_gtest(test_ai_control_module SOURCES test_control_module.cpp LIBS skuba_ai_control)
# skuba-traj end to end (batch mode against the library, errors and exit codes).
skuba_gtest(test_ai_skuba_traj SOURCES test_skuba_traj.cpp LIBS skuba_ai_control)
target_compile_definitions(test_ai_skuba_traj PRIVATE SKUBA_TRAJ_EXE="$<TARGET_FILE:skuba-traj>")
add_dependencies(test_ai_skuba_traj skuba-traj)
# The library's Trajectory_2D against the implementation it replaced (kept in the test).
skuba_gtest(test_ai_trajectory_2d_reference
  SOURCES test_trajectory_2d_reference.cpp trajectory_2d_reference.cpp LIBS skuba_ai_control)
# The same comparison for the plain search (other targets than x86-64 take it): its own
# copy of trajectory_2d.cpp, built without the SSE2 pass, ahead of the library's.
skuba_gtest(test_ai_trajectory_2d_reference_scalar
  SOURCES test_trajectory_2d_reference.cpp trajectory_2d_reference.cpp ${PROJECT_SOURCE_DIR}/host_ai/control/trajectory_2d.cpp
  LIBS skuba_ai_control)
target_compile_definitions(test_ai_trajectory_2d_reference_scalar PRIVATE SKUBA_TRAJ_2D_SCALAR)
