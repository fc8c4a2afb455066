skuba_gtest(ssl_log_test SOURCES ssl_log_test.cpp LIBS skuba_ssl_log skuba_gc_fake_peer LABELS unit)

# An independent Python reader reads what the C++ writer writes.
add_executable(ssl_log_write_sample write_sample_log.cpp)
target_link_libraries(ssl_log_write_sample PRIVATE skuba_ssl_log)
target_compile_options(ssl_log_write_sample PRIVATE -Wall -Wextra -Werror)
add_test(NAME ssl_log.python_reads_league_log
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/read_log.py $<TARGET_FILE:ssl_log_write_sample>)
set_tests_properties(ssl_log.python_reads_league_log PROPERTIES LABELS unit
  ENVIRONMENT "PYTHONPATH=${SKUBA_GC_PYTHON_DIR}")

# Vision in the league logs of a match (skuba-match --ssl-log, skuba-log ssl), read back
# with the generated Python code.
add_test(NAME ssl_log.match_vision_records
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/read_match_vision.py
          ${PROJECT_BINARY_DIR}/bin/skuba-match $<TARGET_FILE:skuba-log>)
set_tests_properties(ssl_log.match_vision_records PROPERTIES LABELS hil TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${skuba_ssl_proto_PYTHON_DIR}:${SKUBA_GC_PYTHON_DIR}")
