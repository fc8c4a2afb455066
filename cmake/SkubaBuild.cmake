# Build helpers shared by every directory. Each function works in both configurations:
#  - native   (host compiler): firmware libraries, unit/pil/hil tests, simulator, host AI
#  - soft-core (rv32 toolchain, SKUBA_SOFTCORE=ON): firmware libraries, images, pil guests
include_guard(GLOBAL)

# Compile options every firmware translation unit gets (C11, warnings are errors).
add_library(skuba_fw_flags INTERFACE)
target_compile_features(skuba_fw_flags INTERFACE c_std_11)
target_compile_options(skuba_fw_flags INTERFACE $<$<COMPILE_LANGUAGE:C>:
  -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla
  -Wundef -Wdouble-promotion -Wcast-align -Wpointer-arith -Wswitch-enum>)
if(SKUBA_SOFTCORE)
  # Stack usage per function and the call graph, read by tools/fw_image_check.py (stack bound per entry point).
  target_compile_options(skuba_fw_flags INTERFACE $<$<COMPILE_LANGUAGE:C>:-fstack-usage -fcallgraph-info=su>)
elseif(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The soft core has no FPU. On the host, forbid the FP registers so that any
  # floating-point arithmetic in firmware fails to compile natively too.
  target_compile_options(skuba_fw_flags INTERFACE $<$<COMPILE_LANGUAGE:C>:-mgeneral-regs-only>)
endif()

# skuba_fw_library(<name> SOURCES <c files> [DEPS <libs>])
# A portable firmware library (no HAL, no globals); built for the host and for rv32.
function(skuba_fw_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
  target_link_libraries(${name} PRIVATE skuba_fw_flags PUBLIC ${A_DEPS})
endfunction()

# skuba_gtest(<name> SOURCES <files> [LIBS <libs>] [LABELS <labels>])
# A GoogleTest executable; each TEST becomes one ctest test with the given labels
# (default: unit). Native builds only.
function(skuba_gtest name)
  if(SKUBA_SOFTCORE)
    return()
  endif()
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT})
endfunction()

# skuba_pil_test(<name> SOURCES <c files> [LIBS <fw libs>] [COMPARE_NATIVE])
# A processor-in-the-loop test in C over tests/pil/pil.h. In the soft-core build it
# becomes pil_<name>.elf for qemu's virt machine; in the native build it registers
#   pil.<name>             the guest under qemu-system-riscv32 (fails when the guest fails)
#   pil.<name>.identical   (COMPARE_NATIVE) the same program built natively must print
#                          exactly the same "= " result lines as the guest.
function(skuba_pil_test name)
  cmake_parse_arguments(A "COMPARE_NATIVE" "" "SOURCES;LIBS" ${ARGN})
  set(target pil_${name})
  if(SKUBA_SOFTCORE)
    if(NOT SKUBA_PIL_GUESTS)
      return()
    endif()
    add_executable(${target} ${A_SOURCES} ${PROJECT_SOURCE_DIR}/tests/pil/pil.c)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/pil)
    target_link_libraries(${target} PRIVATE ${A_LIBS} skuba_fw_flags)
    # Image at the virt machine's RAM base; console and exit() through semihosting.
    target_link_options(${target} PRIVATE --oslib=semihost --crt0=semihost
      -Wl,--defsym=__flash=0x80000000 -Wl,--defsym=__flash_size=0x00400000
      -Wl,--defsym=__ram=0x80400000 -Wl,--defsym=__ram_size=0x00400000)
    return()
  endif()
  if(NOT SKUBA_ENABLE_PIL)
    return()
  endif()
  add_executable(${target}_native ${A_SOURCES} ${PROJECT_SOURCE_DIR}/tests/pil/pil.c)
  target_include_directories(${target}_native PRIVATE ${PROJECT_SOURCE_DIR}/tests/pil)
  target_link_libraries(${target}_native PRIVATE ${A_LIBS} skuba_fw_flags)
  file(RELATIVE_PATH rel ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set(elf ${SKUBA_SOFTCORE_BINARY_DIR}/${rel}/${target}.elf)
  add_test(NAME pil.${name} COMMAND ${SKUBA_QEMU_COMMAND} ${elf})
  set_tests_properties(pil.${name} PROPERTIES LABELS pil TIMEOUT 300)
  if(A_COMPARE_NATIVE)
    add_test(NAME pil.${name}.identical COMMAND ${CMAKE_COMMAND}
      -DNATIVE=$<TARGET_FILE:${target}_native> -DELF=${elf}
      "-DQEMU=${SKUBA_QEMU_COMMAND}" -P ${PROJECT_SOURCE_DIR}/cmake/pil_compare.cmake)
    set_tests_properties(pil.${name}.identical PROPERTIES LABELS pil TIMEOUT 300)
  endif()
endfunction()

# skuba_fw_image(<name> SOURCES <files> LIBS <fw libs> LDSCRIPT <file>)
# A bare-metal firmware image for the soft core (soft-core build only): own startup and
# linker script, size printed after the link, no floating-point routine allowed, and a
# worst-case stack report checked against the stack the linker script reserves.
function(skuba_fw_image name)
  if(NOT SKUBA_SOFTCORE)
    return()
  endif()
  cmake_parse_arguments(A "" "LDSCRIPT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} skuba_fw_flags)
  target_link_options(${name} PRIVATE -nostartfiles -T ${A_LDSCRIPT}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--print-memory-usage)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${A_LDSCRIPT})
  set(objs $<TARGET_OBJECTS:${name}>)
  foreach(lib IN LISTS A_LIBS)
    list(APPEND objs $<TARGET_OBJECTS:${lib}>)
  endforeach()
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/fw_image_check.py
      --elf $<TARGET_FILE:${name}> --nm ${CMAKE_NM} --size ${CMAKE_SIZE}
      --report $<TARGET_FILE_DIR:${name}>/${name}.report.txt
      --objects ${objs}
    COMMAND_EXPAND_LISTS VERBATIM)
endfunction()
