# cmake "-DCOMMAND=prog;args" "-DMESSAGE=regex" -P expect_rejection.cmake: the program must exit
# non-zero and print (stdout or stderr) something matching the regex.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result EQUAL 0)
  message(FATAL_ERROR "exit code 0, expected a rejection: ${COMMAND}\n${out}\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${MESSAGE}")
  message(FATAL_ERROR "the message does not match '${MESSAGE}':\n${out}\n${err}")
endif()
message(STATUS "rejected (exit ${result}): ${err}")
