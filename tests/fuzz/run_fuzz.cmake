# Runs one libFuzzer target for a bounded time from a fresh work directory, so that the
# seed corpus stays as generated and a run does not depend on the previous ones.
# Inputs: FUZZER (executable), WORK (scratch corpus dir), SEEDS (seed corpus dir),
#         TIME (seconds), SEED (libFuzzer -seed), ARTIFACTS (crash output prefix dir).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK} ${ARTIFACTS})
execute_process(COMMAND ${FUZZER} -max_total_time=${TIME} -seed=${SEED} -print_final_stats=1
                        -artifact_prefix=${ARTIFACTS}/ ${WORK} ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (exit ${rc}); reproducer in ${ARTIFACTS}")
endif()
