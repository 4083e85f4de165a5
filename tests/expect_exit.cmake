# Runs COMMAND with ARGS (separated by '|', since ';' would split the -D value) and fails unless
# it exits with EXPECTED. Used by the CLI tests, which check exact exit codes (0 ok, 1 failure,
# 2 bad input) rather than just non-zero.
string(REPLACE "|" ";" ARGS "${ARGS}")
execute_process(COMMAND ${COMMAND} ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT code EQUAL EXPECTED)
    message(FATAL_ERROR "exit code ${code}, expected ${EXPECTED}\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "exit code ${code} as expected\n${err}")
