# LCM message types of the project, generated with lcm-gen for C, C++, Java and Python.
#   skuba_lcm_c     C library (the simulator's and tools' C code)
#   skuba_lcm_cpp   header-only C++ types
#   skuba_lcm_java  ${SKUBA_LCM_JAR}: the types for lcm-spy (tools/lcm-spy.sh), with the
#                   "Skuba field" lcm-spy plugin of spy/ (docs/viewer.md)
#   python          ${SKUBA_LCM_PYTHON_DIR}/skuba: put the directory on PYTHONPATH
# Each .lcm file holds one struct named like the file (checked below).
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java 11 REQUIRED COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java REQUIRED)

# The C++ headers are lcm-gen's with every declared string length and array count checked
# against the bytes left before it is used (harden_cpp.py): decode() returns -1 on hostile
# lengths instead of crashing or allocating gigabytes, and the Bus counts such a message
# undecodable. The script runs on every regeneration and fails the build on a layout it
# does not know.
find_program(SKUBA_LCM_PYTHON python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT SKUBA_LCM_PYTHON)
  set(SKUBA_LCM_PYTHON ${Python3_EXECUTABLE})
endif()
file(GLOB lcm_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(c_sources "")
set(cpp_headers "")
set(java_sources "")
set(py_sources ${gen}/python/skuba/__init__.py)
set(type_names "")
foreach(f IN LISTS lcm_files)
  get_filename_component(t ${f} NAME_WE)
  file(READ ${f} text)
  if(NOT text MATCHES "struct ${t}[ \t\r\n]")
    message(FATAL_ERROR "${f}: must define struct ${t}")
  endif()
  list(APPEND type_names ${t})
  list(APPEND c_sources ${gen}/c/skuba_${t}.c)
  list(APPEND cpp_headers ${gen}/cpp/skuba/${t}.hpp)
  list(APPEND java_sources ${gen}/java/skuba/${t}.java)
  list(APPEND py_sources ${gen}/python/skuba/${t}.py)
endforeach()
string(REPLACE ".c" ".h" c_headers "${c_sources}")

add_custom_command(
  OUTPUT ${c_sources} ${c_headers} ${cpp_headers} ${java_sources} ${py_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/c ${gen}/cpp_raw ${gen}/cpp ${gen}/java ${gen}/python
  COMMAND ${LCM_GEN} --lazy -c --c-cpath ${gen}/c --c-hpath ${gen}/c
                     -x --cpp-hpath ${gen}/cpp_raw
                     -j --jpath ${gen}/java
                     -p --ppath ${gen}/python
                     ${lcm_files}
  COMMAND ${SKUBA_LCM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/harden_cpp.py ${gen}/cpp_raw ${gen}/cpp
  DEPENDS ${lcm_files} ${CMAKE_CURRENT_SOURCE_DIR}/harden_cpp.py
  COMMENT "lcm-gen: ${type_names}"
  VERBATIM)

add_library(skuba_lcm_c STATIC ${c_sources})
target_include_directories(skuba_lcm_c PUBLIC ${gen}/c)
target_link_libraries(skuba_lcm_c PUBLIC PkgConfig::LCM)
target_compile_options(skuba_lcm_c PRIVATE -Wall -Wextra -Werror -Wno-unused-parameter)
set_target_properties(skuba_lcm_c PROPERTIES C_STANDARD 11)

add_library(skuba_lcm_cpp INTERFACE)
target_include_directories(skuba_lcm_cpp INTERFACE ${gen}/cpp)
target_link_libraries(skuba_lcm_cpp INTERFACE PkgConfig::LCM)
# lcm_coretypes.h decodes float and double members through int32_t* and int64_t* (type
# punning): with strict aliasing GCC may read the member before the decode wrote it (seen:
# robot_feedback_t's floats decoded as 0 at -O2). Every user of the C++ types gets the flag.
target_compile_options(skuba_lcm_cpp INTERFACE -fno-strict-aliasing)
add_custom_target(skuba_lcm_cpp_headers DEPENDS ${cpp_headers} ${py_sources})
add_dependencies(skuba_lcm_cpp skuba_lcm_cpp_headers)

set(SKUBA_LCM_JAR ${CMAKE_CURRENT_BINARY_DIR}/skuba_lcm_types.jar CACHE INTERNAL "")
set(SKUBA_LCM_PYTHON_DIR ${gen}/python CACHE INTERNAL "")
file(GLOB spy_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spy/skuba/spy/*.java)
add_custom_command(
  OUTPUT ${SKUBA_LCM_JAR}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/classes
  COMMAND ${Java_JAVAC_EXECUTABLE} --release 8 -Xlint:-options -cp ${LCM_JAR}
          -d ${CMAKE_CURRENT_BINARY_DIR}/classes ${java_sources} ${spy_sources}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${SKUBA_LCM_JAR} -C ${CMAKE_CURRENT_BINARY_DIR}/classes .
  DEPENDS ${java_sources} ${spy_sources}
  COMMENT "javac: skuba_lcm_types.jar"
  VERBATIM)
add_custom_target(skuba_lcm_java ALL DEPENDS ${SKUBA_LCM_JAR})

# The project's LCM bus for C++ programs (publish, subscribe, log in simulated time).
add_library(skuba_bus STATIC bus/bus.cpp bus/outbox.cpp)
target_include_directories(skuba_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_bus PUBLIC skuba_lcm_cpp PkgConfig::LCM)
target_compile_options(skuba_bus PRIVATE -Wall -Wextra -Werror)
