# Firmware in the loop: the simulated clock and scheduler, the binding of firmware
# instances to simulated robots, and the skuba-sim program.
add_library(skuba_sim_fil STATIC scheduler.cpp)
target_include_directories(skuba_sim_fil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(skuba_sim_fil PRIVATE -Wall -Wextra -Werror)
