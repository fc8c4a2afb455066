skuba_gtest(test_common SOURCES test_common.cpp LIBS skuba_fw_common)
# The two HAL sides define the same functions: one test program each.
skuba_gtest(test_hal_target SOURCES test_hal_target.cpp LIBS skuba_hal_target)
skuba_gtest(test_hal_sim SOURCES test_hal_sim.cpp LIBS skuba_hal_sim)

# LCM: a message encoded by the C bindings decodes to the same values in Python.
add_test(NAME lcm.c_to_python
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lcm_python_decode.py
          $<TARGET_FILE:skuba-lcm-example> ${SKUBA_LCM_PYTHON_DIR})
set_tests_properties(lcm.c_to_python PROPERTIES LABELS unit TIMEOUT 60)

add_subdirectory(motor)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(fil)
add_subdirectory(bus)
add_subdirectory(app)
add_subdirectory(host_ai)
add_subdirectory(referee)
