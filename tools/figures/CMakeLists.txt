# Programs that produce the figures of docs/ (docs/results.md says how).
add_executable(fig3_dribbler_stall fig3_dribbler_stall.cpp)
target_link_libraries(fig3_dribbler_stall PRIVATE skuba_sim_fil skuba_ai_radio)
target_compile_options(fig3_dribbler_stall PRIVATE -Wall -Wextra -Werror)

# Figs. 15-19 of the paper (trajectories and planners) from skuba-traj, drawn with Debian's
# matplotlib into docs/figures/ (docs/experiments.md):
#   cmake --build --preset native --target figures-trajectory
add_custom_target(figures-trajectory
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_figures.py
          --skuba-traj $<TARGET_FILE:skuba-traj> --out ${PROJECT_SOURCE_DIR}/docs/figures
  DEPENDS skuba-traj ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_figures.py
  COMMENT "Drawing Figs. 15-19 into docs/figures/"
  VERBATIM)
