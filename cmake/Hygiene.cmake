# Hygiene targets of the native build:
#   format        rewrite every C/C++ source with clang-format (.clang-format)
#   format-check  fail when a source is not formatted
#   cppcheck      static analysis of firmware/ and hal/; fails on any finding
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
find_program(CPPCHECK cppcheck)

file(GLOB_RECURSE skuba_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/firmware/*.[ch] ${PROJECT_SOURCE_DIR}/hal/*.[ch]
  ${PROJECT_SOURCE_DIR}/sim/*.[ch]pp ${PROJECT_SOURCE_DIR}/sim/*.h
  ${PROJECT_SOURCE_DIR}/host_ai/*.[ch]pp ${PROJECT_SOURCE_DIR}/host_ai/*.h
  ${PROJECT_SOURCE_DIR}/common/*.[ch]pp ${PROJECT_SOURCE_DIR}/referee/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/match/*.[ch]pp ${PROJECT_SOURCE_DIR}/interop/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/viewer/*.[ch]pp ${PROJECT_SOURCE_DIR}/lcm_types/bus/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/tests/*.[ch] ${PROJECT_SOURCE_DIR}/tests/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/bench/*.[ch] ${PROJECT_SOURCE_DIR}/bench/*.[ch]pp)

if(CLANG_FORMAT)
  add_custom_target(format COMMAND ${CLANG_FORMAT} -i ${skuba_sources}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "clang-format -i" VERBATIM)
  add_custom_target(format-check COMMAND ${CLANG_FORMAT} --dry-run --Werror ${skuba_sources}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "clang-format --dry-run --Werror" VERBATIM)
endif()

if(CPPCHECK)
  add_custom_target(cppcheck
    COMMAND ${CPPCHECK} --std=c11 --language=c --enable=warning,style,performance,portability
      --error-exitcode=1 --inline-suppr --quiet --max-configs=1
      --suppress=missingIncludeSystem --suppress=unusedFunction
      -D__GNUC__ -I firmware -I hal/include -I hal/target -I hal/sim
      firmware hal
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "cppcheck firmware/ hal/" VERBATIM)
endif()
