# Programs that produce the figures of docs/ (docs/results.md says how).
add_executable(fig3_dribbler_stall fig3_dribbler_stall.cpp)
target_link_libraries(fig3_dribbler_stall PRIVATE skuba_sim_fil skuba_ai_radio)
target_compile_options(fig3_dribbler_stall PRIVATE -Wall -Wextra -Werror)
