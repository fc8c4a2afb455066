add_executable(bench_fil bench_fil.cpp)
target_link_libraries(bench_fil PRIVATE skuba_sim_fil skuba_ai_radio)
target_compile_options(bench_fil PRIVATE -Wall -Wextra -Werror)
set_target_properties(bench_fil PROPERTIES SKUBA_LTO ON) # sim/fil/CMakeLists.txt: link-time optimisation

# Prints the simulator's speed (simulated seconds per wall-clock and CPU second, 1 and 2
# threads) and its instructions per simulated second (callgrind); CI prints it.
add_custom_target(bench-report
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_report.sh $<TARGET_FILE:bench_fil> 3
  DEPENDS bench_fil
  USES_TERMINAL
  COMMENT "bench_fil: speed and instruction counts")
