# host_ai/control: trajectories (Trajectory_1D/2D), planners (ERRT, Sub-Goal, visibility
# graph) and the ControlModule. See docs/host_ai_control.md.
add_library(skuba_ai_control STATIC
  trajectory_1d.cpp
  trajectory_2d.cpp
  geometry.cpp
  planners.cpp
  control_module.cpp
  scenario.cpp)
target_include_directories(skuba_ai_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_ai_control PUBLIC Eigen3::Eigen skuba_common)
target_compile_features(skuba_ai_control PUBLIC cxx_std_17)
target_compile_options(skuba_ai_control PRIVATE -Wall -Wextra -Werror)

# skuba-traj: prints 1D/2D profiles for people tuning the planner (see --help).
add_executable(skuba-traj skuba_traj_main.cpp)
target_link_libraries(skuba-traj PRIVATE skuba_ai_control)
target_compile_options(skuba-traj PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-traj PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
