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
# code is unchanged; -O3 keeps its integer semantics and the simulator's IEEE arithmetic;
# skuba_optimise_for_speed in cmake/SkubaBuild.cmake).
skuba_optimise_for_speed(skuba_sim skuba_sim_fil skuba_fw_app skuba_fw_robot skuba_fw_kicker skuba_fw_motor
    skuba_fw_control skuba_fw_common skuba_hal_sim skuba_kicker_hal_sim)
set_target_properties(skuba-sim PROPERTIES SKUBA_LTO ON)
