# cmake -DDOXYGEN=... -DDOXYFILE=... -DLOG=<its WARN_LOGFILE> -P run_doxygen.cmake
# Runs doxygen; fails, listing them, on any warning.
file(REMOVE ${LOG})
get_filename_component(dir ${DOXYFILE} DIRECTORY)
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} WORKING_DIRECTORY ${dir} RESULT_VARIABLE result
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(warnings "")
if(EXISTS ${LOG})
  file(READ ${LOG} warnings)
endif()
if(NOT result EQUAL 0 OR NOT warnings STREQUAL "")
  string(REGEX MATCHALL "warning:" count "${warnings}")
  list(LENGTH count count)
  message(FATAL_ERROR "doxygen: ${count} warnings (exit ${result}):\n${warnings}\n${err}")
endif()
message(STATUS "doxygen: no warnings; ${dir}/html/index.html")
