# Tools that need build-tree paths get them from here.
configure_file(skuba-env.sh.in ${PROJECT_BINARY_DIR}/skuba-env.sh @ONLY)

add_executable(skuba-lcm-example lcm_example.c)
target_link_libraries(skuba-lcm-example PRIVATE skuba_lcm_c)
target_compile_options(skuba-lcm-example PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-lcm-example PROPERTIES C_STANDARD 11 RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(skuba-lcm-example skuba_lcm_cpp_headers)
add_subdirectory(figures)

# Every repository path named in README.md and docs/*.md exists (also run by .ci/run).
add_test(NAME docs.paths_exist COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check-doc-paths.py
  ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.paths_exist PROPERTIES LABELS unit)
