# skuba_sim: the simulator's physical plant (docs/simulator.md).
find_package(Threads REQUIRED)
add_library(skuba_sim STATIC
  random.cpp
  thread_pool.cpp
  motor.cpp
  power.cpp
  drive.cpp
  kicker.cpp
  ode_handles.cpp
  world.cpp
  camera.cpp
  radio_channel.cpp)
target_include_directories(skuba_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_sim PUBLIC PkgConfig::ODE Eigen3::Eigen skuba_common skuba_lcm_cpp skuba_hal_sim skuba_fw_motor Threads::Threads)
target_compile_features(skuba_sim PUBLIC cxx_std_17)
target_compile_options(skuba_sim PRIVATE -Wall -Wextra -Werror)
