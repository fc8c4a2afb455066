# Runs one processor-in-the-loop program natively and under QEMU and requires that both
# print the same result lines (lines starting with "= "). Lines starting with "# " are
# informational (instruction counts) and are shown but not compared.
# Inputs: NATIVE (host executable), ELF (rv32 guest), QEMU (emulator command list).
execute_process(COMMAND ${NATIVE} RESULT_VARIABLE native_rc OUTPUT_VARIABLE native_out
  ERROR_VARIABLE native_err)
execute_process(COMMAND ${QEMU} ${ELF} RESULT_VARIABLE guest_rc OUTPUT_VARIABLE guest_out
  ERROR_VARIABLE guest_err INPUT_FILE /dev/null)
# The guest's semihosting console goes to QEMU's standard error.
set(guest_all "${guest_out}${guest_err}")

function(result_lines text out)
  string(REPLACE "\r" "" text "${text}")
  string(REGEX MATCHALL "(^|\n)= [^\n]*" lines "${text}")
  set(clean "")
  foreach(l IN LISTS lines)
    string(STRIP "${l}" l)
    list(APPEND clean "${l}")
  endforeach()
  set(${out} "${clean}" PARENT_SCOPE)
endfunction()

result_lines("${native_out}" native_lines)
result_lines("${guest_all}" guest_lines)
list(LENGTH native_lines n)
message("native exit ${native_rc}, guest exit ${guest_rc}, ${n} result lines")
string(REGEX MATCHALL "(^|\n)# [^\n]*" info "${guest_all}")
foreach(l IN LISTS info)
  string(STRIP "${l}" l)
  message("guest ${l}")
endforeach()
if(NOT native_rc EQUAL 0 OR NOT guest_rc EQUAL 0)
  message(FATAL_ERROR "a run failed\n--- native\n${native_out}${native_err}\n--- guest\n${guest_all}")
endif()
if(n EQUAL 0)
  message(FATAL_ERROR "no result lines to compare")
endif()
if(NOT native_lines STREQUAL guest_lines)
  message(FATAL_ERROR "native and rv32 results differ\n--- native\n${native_out}\n--- guest\n${guest_all}")
endif()
message("identical: ${n} result lines")
