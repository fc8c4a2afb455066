# The field viewer (docs/viewer.md): skuba-view serves the page under web/ and streams the
# live bus or a log to it; skuba-report writes a match report; spy/ is the lcm-spy plugin
# (built into the project's Java jar by lcm_types/CMakeLists.txt).
find_package(Boost 1.74 REQUIRED)

add_library(skuba_viewer STATIC log_index.cpp decode.cpp)
target_include_directories(skuba_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_viewer PUBLIC skuba_common skuba_lcm_cpp PRIVATE skuba_fw_robot)
target_compile_options(skuba_viewer PRIVATE -Wall -Wextra -Werror)

add_executable(skuba-view skuba_view_main.cpp server.cpp)
target_link_libraries(skuba-view PRIVATE skuba_viewer Boost::headers)
target_compile_options(skuba-view PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The page's files, next to the binary: bin/../share/skuba/viewer.
file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(web_out ${PROJECT_BINARY_DIR}/share/skuba/viewer)
set(web_copies "")
foreach(f IN LISTS web_files)
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${web_out}/${n}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${web_out}/${n}
    DEPENDS ${f} VERBATIM)
  list(APPEND web_copies ${web_out}/${n})
endforeach()
add_custom_target(skuba_view_web ALL DEPENDS ${web_copies})
add_dependencies(skuba-view skuba_view_web)

# skuba-report: Debian's Python (it has matplotlib) with the generated LCM types.
set(SKUBA_REPORT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/report/skuba_report.py)
configure_file(report/skuba-report.in ${PROJECT_BINARY_DIR}/bin/skuba-report @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
