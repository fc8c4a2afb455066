# Firmware in the loop: the simulated clock and scheduler, the binding of firmware
# instances to simulated robots, the simulation that schedules everything, skuba-sim.
add_library(skuba_sim_fil STATIC scheduler.cpp hal_bridge.cpp fil_robot.cpp simulation.cpp run_loop.cpp replay.cpp)
target_link_libraries(skuba_sim_fil PUBLIC skuba_sim skuba_bus skuba_fw_app skuba_hal_sim skuba_kicker_hal_sim)
target_compile_options(skuba_sim_fil PRIVATE -Wall -Wextra -Werror)

add_library(skuba_sim_options STATIC skuba_sim_options.cpp)
target_link_libraries(skuba_sim_options PUBLIC skuba_sim_fil)
target_compile_options(skuba_sim_options PRIVATE -Wall -Wextra -Werror)

add_executable(skuba-sim skuba_sim_main.cpp)
target_link_libraries(skuba-sim PRIVATE skuba_sim_options skuba_interop_sim)
target_compile_options(skuba-sim PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The simulator and the firmware it runs natively, optimised for speed (the firmware's
# code is unchanged; -O3 keeps its integer semantics and the simulator's IEEE arithmetic).
#
# Link-time optimisation across them (GCC): the firmware's and the HAL's small functions
# (quadrature_step, pi_step, the queues, the frame parser) are inlined into the
# simulator's calls across translation units. The objects carry both GCC's IR and native
# code (-ffat-lto-objects): an executable with the property SKUBA_LTO (bench_fil, skuba-match,
# skuba-sim; `set_target_properties(X PROPERTIES SKUBA_LTO ON)` for another) links them
# with -flto, every other one (the tests) with -fno-lto, from the native code, as fast as
# before (unless it is built with INTERPROCEDURAL_OPTIMIZATION itself). No fast-math and
# no FMA contraction on x86-64's baseline: the same IEEE results.
set(skuba_sim_lto_targets skuba_sim skuba_sim_fil skuba_fw_app skuba_fw_robot skuba_fw_kicker skuba_fw_motor
    skuba_fw_control skuba_fw_common skuba_hal_sim skuba_kicker_hal_sim)
include(CheckIPOSupported)
check_ipo_supported(RESULT skuba_sim_lto LANGUAGES C CXX)
if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(skuba_sim_lto OFF)
endif()
foreach(t ${skuba_sim_lto_targets})
  if(TARGET ${t})
    target_compile_options(${t} PRIVATE -O3)
    if(skuba_sim_lto)
      target_compile_options(${t} PRIVATE -flto=auto -ffat-lto-objects)
      target_link_options(${t} INTERFACE "$<IF:$<OR:$<BOOL:$<TARGET_PROPERTY:SKUBA_LTO>>,$<BOOL:$<TARGET_PROPERTY:INTERPROCEDURAL_OPTIMIZATION>>>,-flto=auto,-fno-lto>")
    endif()
  endif()
endforeach()
set_target_properties(skuba-sim PROPERTIES SKUBA_LTO ON)
