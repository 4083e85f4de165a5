# Runs COMMAND with ARGS and fails unless it exits with EXPECTED. Used by the CLI tests, which
# check exact exit codes (0 ok, 1 failure, 2 bad input) rather than just non-zero.
# ARGS, MUST_EXIST and MUST_NOT_EXIST are '|'-separated (';' would split the -D value):
# MUST_EXIST and MUST_NOT_EXIST files are removed first; MUST_EXIST files must be there afterwards; MUST_NOT_EXIST files must not
# be there after the run (nothing is left behind by a failure). STDERR_REGEX, when given, must
# match what the command wrote to stderr (the error names its location).
string(REPLACE "|" ";" ARGS "${ARGS}")
string(REPLACE "|" ";" MUST_EXIST "${MUST_EXIST}")
string(REPLACE "|" ";" MUST_NOT_EXIST "${MUST_NOT_EXIST}")
foreach(file ${MUST_EXIST} ${MUST_NOT_EXIST})  # leftovers of an earlier run prove nothing
    if(NOT IS_DIRECTORY "${file}")
        file(REMOVE "${file}")
    endif()
endforeach()
execute_process(COMMAND ${COMMAND} ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT code EQUAL EXPECTED)
    message(FATAL_ERROR "exit code ${code}, expected ${EXPECTED}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED STDERR_REGEX AND NOT err MATCHES "${STDERR_REGEX}")
    message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}':\n${err}")
endif()
foreach(file ${MUST_EXIST})
    if(NOT EXISTS "${file}")
        message(FATAL_ERROR "expected output ${file} is missing\n${out}\n${err}")
    endif()
endforeach()
foreach(file ${MUST_NOT_EXIST})
    if(EXISTS "${file}")
        message(FATAL_ERROR "${file} exists after a failed run")
    endif()
endforeach()
message(STATUS "exit code ${code} as expected\n${out}\n${err}")
