# host_ai/vision: the VisionModule (camera merge, robot and ball Kalman filters, latency
# prediction, sliding/rolling ball model). See docs/host_ai_vision.md.
add_library(skuba_ai_vision STATIC
  ball_model.cpp
  ball_filter.cpp
  robot_filter.cpp
  tracker.cpp
  vision_module.cpp)
target_include_directories(skuba_ai_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_ai_vision PUBLIC Eigen3::Eigen skuba_common skuba_lcm_cpp)
add_dependencies(skuba_ai_vision skuba_lcm_cpp_headers)
target_compile_features(skuba_ai_vision PUBLIC cxx_std_17)
target_compile_options(skuba_ai_vision PRIVATE -Wall -Wextra -Werror)
