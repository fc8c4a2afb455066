# skuba-match: simulator, referee and AIs composed in one deterministic process.
add_executable(skuba-match skuba_match_main.cpp)
target_link_libraries(skuba-match PRIVATE skuba_sim_options skuba_ai_team)
target_compile_options(skuba-match PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-match PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
