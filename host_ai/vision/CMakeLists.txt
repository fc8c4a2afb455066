# host_ai/vision: the VisionModule (camera merge, robot and ball Kalman filters, latency
# prediction, sliding/rolling ball model). See docs/host_ai_vision.md.
add_library(skuba_ai_vision STATIC
  src/ball_model.cpp
  src/ball_filter.cpp
  src/robot_filter.cpp
  src/tracker.cpp
  src/vision_module.cpp)
target_include_directories(skuba_ai_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skuba_ai_vision PUBLIC Eigen3::Eigen skuba_lcm_cpp)
add_dependencies(skuba_ai_vision skuba_lcm_cpp_headers)
target_compile_features(skuba_ai_vision PUBLIC cxx_std_17)
target_compile_options(skuba_ai_vision PRIVATE -Wall -Wextra -Werror)
