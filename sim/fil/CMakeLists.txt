# Firmware in the loop: the simulated clock and scheduler, the binding of firmware
# instances to simulated robots, the simulation that schedules everything, skuba-sim.
add_library(skuba_sim_fil STATIC scheduler.cpp fil_robot.cpp simulation.cpp)
target_include_directories(skuba_sim_fil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skuba_sim_fil PUBLIC skuba_sim skuba_bus skuba_fw_app skuba_hal_sim skuba_kicker_hal_sim)
target_compile_options(skuba_sim_fil PRIVATE -Wall -Wextra -Werror)
