# Tests of the field viewer, the match report and their log reader (docs/viewer.md).
add_executable(make_test_log make_test_log.cpp)
target_link_libraries(make_test_log PRIVATE skuba_common skuba_lcm_cpp)
target_compile_options(make_test_log PRIVATE -Wall -Wextra -Werror)

skuba_gtest(test_viewer_log SOURCES test_viewer_log.cpp LIBS skuba_viewer skuba_fw_robot LABELS unit)

find_program(SKUBA_CHROMIUM chromium HINTS /usr/bin)
find_program(SKUBA_TEST_PYTHON python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(SKUBA_CHROMIUM AND SKUBA_TEST_PYTHON)
  # A real browser against skuba-view replaying the test log: positions at seeked times,
  # seeks back and forth, frame steps, a screenshot with the team colours in place.
  add_test(NAME viewer.browser_replay
    COMMAND ${SKUBA_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer_browser.py
            --view $<TARGET_FILE:skuba-view> --make-log $<TARGET_FILE:make_test_log>
            --chromium ${SKUBA_CHROMIUM} --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(viewer.browser_replay PROPERTIES LABELS "unit;browser" TIMEOUT 180)
  # Live: skuba-view on udpm:// in a private network namespace while lcm-logplayer replays
  # the log onto the bus (root; skipped otherwise).
  find_program(SKUBA_LCM_LOGPLAYER lcm-logplayer)
  if(SKUBA_LCM_LOGPLAYER)
    add_test(NAME viewer.browser_live
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/in_netns.sh ${SKUBA_TEST_PYTHON}
              ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer_browser.py
              --view $<TARGET_FILE:skuba-view> --make-log $<TARGET_FILE:make_test_log>
              --chromium ${SKUBA_CHROMIUM} --out ${CMAKE_CURRENT_BINARY_DIR}/browser_live
              --live udpm://239.255.76.67:7667?ttl=0 --logplayer ${SKUBA_LCM_LOGPLAYER})
    set_tests_properties(viewer.browser_live PROPERTIES LABELS "unit;browser" TIMEOUT 180 SKIP_RETURN_CODE 77)
  endif()
endif()
if(SKUBA_TEST_PYTHON)
  add_test(NAME viewer.report
    COMMAND ${SKUBA_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py
            --report ${PROJECT_BINARY_DIR}/bin/skuba-report --make-log $<TARGET_FILE:make_test_log>
            --out ${CMAKE_CURRENT_BINARY_DIR}/report)
  set_tests_properties(viewer.report PROPERTIES LABELS unit TIMEOUT 180)
endif()

# The lcm-spy plugin under Xvfb (tools/check-lcm-spy.sh; root for its network namespace,
# skipped otherwise): its field views open from lcm-spy's menu and show both teams.
find_program(SKUBA_XVFB Xvfb)
if(SKUBA_XVFB)
  add_test(NAME viewer.lcm_spy_plugin
    COMMAND ${PROJECT_SOURCE_DIR}/tools/check-lcm-spy.sh ${CMAKE_CURRENT_BINARY_DIR}/lcm-spy-check.png)
  set_tests_properties(viewer.lcm_spy_plugin PROPERTIES LABELS "unit;gui" TIMEOUT 180 SKIP_RETURN_CODE 77
    RUN_SERIAL ON)
endif()
