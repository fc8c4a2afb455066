add_library(skuba_gc_fake_peer STATIC fake_peer.cpp)
target_include_directories(skuba_gc_fake_peer PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(skuba_gc_fake_peer PUBLIC Threads::Threads)

skuba_gtest(gc_protocol_test SOURCES gc_protocol_test.cpp LIBS skuba_gc skuba_gc_fake_peer LABELS unit)
skuba_gtest(gc_game_event_map_test SOURCES game_event_map_test.cpp LIBS skuba_gc LABELS unit)

# The generated Python decodes what the C++ mapping writes (a Referee after a goal).
add_executable(gc_write_referee write_referee.cpp)
target_link_libraries(gc_write_referee PRIVATE skuba_gc)
target_compile_options(gc_write_referee PRIVATE -Wall -Wextra -Werror)
add_test(NAME gc.python_decodes_referee
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/decode_referee.py $<TARGET_FILE:gc_write_referee>)
set_tests_properties(gc.python_decodes_referee PROPERTIES LABELS unit
  ENVIRONMENT "PYTHONPATH=${SKUBA_GC_PYTHON_DIR}")

# A wrong option stops with a message naming it (exit 2), never a crash.
add_test(NAME gc.skuba_gc_needs_the_controller_path COMMAND skuba-gc ci)
set_tests_properties(gc.skuba_gc_needs_the_controller_path PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--game-controller PATH is required")
add_test(NAME gc.skuba_gc_port_out_of_range COMMAND skuba-gc autoref --port 70000)
set_tests_properties(gc.skuba_gc_port_out_of_range PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "--port")
add_test(NAME gc.skuba_gc_missing_binary COMMAND skuba-gc ci --game-controller ${CMAKE_CURRENT_BINARY_DIR}/no-such-controller
  --workdir ${CMAKE_CURRENT_BINARY_DIR}/gc-work)
set_tests_properties(gc.skuba_gc_missing_binary PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "cannot execute")

# skuba-match --game-controller against a stand-in for the official controller's CI mode
# (generated Python code), its error paths included, in a private network namespace.
add_test(NAME hil.match_game_controller_ci
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_match_game_controller.sh ${PROJECT_BINARY_DIR}/bin
          ${CMAKE_CURRENT_SOURCE_DIR}/fake_ci_controller.py)
set_tests_properties(hil.match_game_controller_ci PROPERTIES LABELS hil TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${SKUBA_GC_PYTHON_DIR}")

# skuba-referee's league options: a bad one stops with a message naming it (exit 2).
add_test(NAME gc.skuba_referee_autoref_address_checked COMMAND skuba-referee --autoref nohost)
set_tests_properties(gc.skuba_referee_autoref_address_checked PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "skuba-referee: --autoref:")
add_test(NAME gc.skuba_referee_help_lists_league_options COMMAND skuba-referee --help)
set_tests_properties(gc.skuba_referee_help_lists_league_options PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--league-referee.*--autoref HOST:PORT")

# skuba-referee --league-referee --autoref against skuba-sim, a status board and a stand-in
# for the controller's autoref port, in a private network namespace.
add_test(NAME hil.referee_league_interfaces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_referee_league.sh ${PROJECT_BINARY_DIR}/bin
          ${CMAKE_CURRENT_SOURCE_DIR}/league_referee_peer.py)
set_tests_properties(hil.referee_league_interfaces PROPERTIES LABELS hil TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=${SKUBA_GC_PYTHON_DIR}")
