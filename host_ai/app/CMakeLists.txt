# host_ai/app: TeamAI (vision -> strategy -> control -> radio over LCM) and the skuba-ai
# program. See docs/host_ai.md.
add_library(skuba_ai_team STATIC team_ai.cpp)
target_include_directories(skuba_ai_team PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_ai_team PUBLIC skuba_ai_strategy skuba_ai_control skuba_ai_vision
  skuba_ai_radio skuba_ai_calibration skuba_bus skuba_lcm_cpp)
target_compile_features(skuba_ai_team PUBLIC cxx_std_17)
target_compile_options(skuba_ai_team PRIVATE -Wall -Wextra -Werror)

add_executable(skuba-ai skuba_ai_main.cpp)
target_link_libraries(skuba-ai PRIVATE skuba_ai_team skuba_ai_calibration skuba_interop)
target_compile_options(skuba-ai PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-ai PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
