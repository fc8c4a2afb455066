skuba_gtest(test_referee
  SOURCES test_auto_referee.cpp test_game_controller.cpp test_referee_io.cpp
  LIBS skuba_referee skuba_referee_options)
target_include_directories(test_referee PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_referee PRIVATE SKUBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
