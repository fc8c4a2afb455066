cmake_minimum_required(VERSION 3.25)
project(skuba VERSION 0.1.0 DESCRIPTION "Skuba-style SSL robot: firmware, HIL simulator, host AI"
  LANGUAGES C)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
# Python for the build's scripts and tests: Debian's /usr/bin/python3, which sees Debian's
# python3-matplotlib, -protobuf and -distributed, ahead of another python3 earlier on PATH
# (a version manager's); on other systems the first python3 found.
find_program(SKUBA_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SKUBA_DEBIAN_PYTHON AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${SKUBA_DEBIAN_PYTHON})
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

if(SKUBA_SOFTCORE)
  # Cross build for the rv32 soft core: firmware images and processor-in-the-loop guests.
  enable_language(ASM)
  option(SKUBA_PIL_GUESTS "Build the processor-in-the-loop guests for qemu" ON)
  include(SkubaBuild)
  add_subdirectory(hal)
  add_subdirectory(firmware)
  add_subdirectory(tests/pil)
  return()
endif()

# ---- native build -------------------------------------------------------------------
enable_language(CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The math functions are not asked to set errno (nothing reads it): GCC then inlines sqrt as
# one instruction, without the test and library call for a negative argument, and may treat
# the other functions as pure. The IEEE results are the same (no fast-math, no contraction).
add_compile_options(-fno-math-errno)

option(SKUBA_ENABLE_PIL "Cross-compile and run processor-in-the-loop tests under qemu" ON)
option(SKUBA_ENABLE_FUZZ "Build libFuzzer targets with clang" ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
include(GoogleTest)
include(CTest)

if(SKUBA_ENABLE_PIL)
  find_program(SKUBA_RV32_GCC riscv64-unknown-elf-gcc)
  find_program(SKUBA_QEMU qemu-system-riscv32)
  if(NOT SKUBA_RV32_GCC OR NOT SKUBA_QEMU)
    message(FATAL_ERROR "PIL tests need riscv64-unknown-elf-gcc and qemu-system-riscv32 "
      "(tools/setup-debian.sh installs them), or configure with -DSKUBA_ENABLE_PIL=OFF")
  endif()
  set(SKUBA_QEMU_COMMAND ${SKUBA_QEMU} -M virt -bios none -nographic -no-reboot -monitor none
    -semihosting-config enable=on,target=native -icount shift=0 -kernel)
  set(SKUBA_SOFTCORE_BINARY_DIR ${PROJECT_BINARY_DIR}/softcore)
  # The same source tree, cross-compiled: firmware images and PIL guests.
  include(ExternalProject)
  ExternalProject_Add(softcore
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${SKUBA_SOFTCORE_BINARY_DIR}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchain-rv32.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    USES_TERMINAL_BUILD ON)
endif()

include(SkubaBuild)
include(Hygiene)

add_subdirectory(common)
add_subdirectory(lcm_types)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(sim)
add_subdirectory(sim/fil)
add_subdirectory(referee)
add_subdirectory(host_ai)
add_subdirectory(interop/gc) # first: interop/ reads its generated Python path
add_subdirectory(interop)
add_subdirectory(interop/ssl_log)
add_subdirectory(interop/radio_bridge)
add_subdirectory(match)
add_subdirectory(experiments)
add_subdirectory(viewer)
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(tools)
