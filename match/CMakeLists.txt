# The match: simulator, referee and AIs composed in one deterministic process.
add_library(skuba_match STATIC match.cpp)
target_include_directories(skuba_match PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_match PUBLIC skuba_sim_fil skuba_referee skuba_ai_team skuba_common PRIVATE skuba_sim_options skuba_ssl_log skuba_gc skuba_interop_sim)
target_compile_options(skuba_match PRIVATE -Wall -Wextra -Werror)
# match.cpp includes the league log headers, which include generated protobuf headers.
add_dependencies(skuba_match skuba_gc_proto)

add_executable(skuba-match skuba_match_main.cpp)
target_link_libraries(skuba-match PRIVATE skuba_match)
target_compile_options(skuba-match PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-match PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                                             SKUBA_LTO ON) # sim/fil/CMakeLists.txt: link-time optimisation
add_subdirectory(tournament)
