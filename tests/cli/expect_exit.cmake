# Runs CMD with ARGS (separated by '|': add_test would split a ';' list into arguments of its
# own) and fails unless it exits with EXPECT and prints something on stderr.
string(REPLACE "|" ";" ARG_LIST "${ARGS}")
execute_process(COMMAND ${CMD} ${ARG_LIST} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "expected exit ${EXPECT}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(err STREQUAL "")
  message(FATAL_ERROR "expected a message on stderr")
endif()
message(STATUS "exit ${rc}: ${err}")
