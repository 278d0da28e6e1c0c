# The example programs' command lines and JSON keys are an interface: these tests run them as
# a user would and check what they print against known answers.
if(NOT RIGID_BUILD_EXAMPLES)
  return()
endif()

# rigid_add_example_test(NAME <name> COMMAND <program> <args...> [CHECKS <key> <op> <value> ...])
# Runs the program with --json and checks each numeric key against a bound (op: LESS, GREATER,
# EQUAL) with check_json.cmake; [index] in a key selects an array element.
function(rigid_add_example_test)
  cmake_parse_arguments(ARG "" "NAME" "COMMAND;CHECKS" ${ARGN})
  add_test(NAME "${ARG_NAME}"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${ARG_COMMAND}" "-DCHECKS=${ARG_CHECKS}"
                   -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_json.cmake)
  set_tests_properties("${ARG_NAME}" PROPERTIES LABELS example)
endfunction()

# rigid_add_example_rejects(NAME <name> COMMAND <program> <args...>): bad arguments exit non-zero.
function(rigid_add_example_rejects)
  cmake_parse_arguments(ARG "" "NAME" "COMMAND" ${ARGN})
  add_test(NAME "${ARG_NAME}" COMMAND ${ARG_COMMAND})
  set_tests_properties("${ARG_NAME}" PROPERTIES WILL_FAIL TRUE LABELS example)
endfunction()

file(GLOB example_test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(REMOVE_ITEM example_test_files ${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake
     ${CMAKE_CURRENT_SOURCE_DIR}/same_hash_twice.cmake)
list(SORT example_test_files)
foreach(example_test_file IN LISTS example_test_files)
  include(${example_test_file})
endforeach()
