# The paper's experiments in the firmware-in-the-loop simulator (docs/experiments.md).
add_library(skuba_experiments STATIC table2.cpp calibration_run.cpp)
target_include_directories(skuba_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_experiments PUBLIC skuba_sim_fil skuba_ai_radio skuba_ai_calibration skuba_fw_robot)
target_compile_options(skuba_experiments PRIVATE -Wall -Wextra -Werror)

add_executable(skuba-experiment skuba_experiment_main.cpp)
target_link_libraries(skuba-experiment PRIVATE skuba_experiments)
target_compile_options(skuba-experiment PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-experiment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(skuba-calibrate skuba_calibrate_main.cpp)
target_link_libraries(skuba-calibrate PRIVATE skuba_experiments)
target_compile_options(skuba-calibrate PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-calibrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
