# skuba-tournament: seeded matches on Dask distributed (docs/tournament.md).
configure_file(skuba-tournament.in ${PROJECT_BINARY_DIR}/bin/skuba-tournament @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
add_test(NAME tournament.local_cluster_survives_a_killed_worker_and_resumes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_tournament.py
          $<TARGET_FILE:skuba-match> ${CMAKE_CURRENT_BINARY_DIR}/test-work)
set_tests_properties(tournament.local_cluster_survives_a_killed_worker_and_resumes PROPERTIES
  LABELS hil TIMEOUT 900 PASS_REGULAR_EXPRESSION "ok: 4 matches")
