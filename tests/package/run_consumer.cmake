# Drives the consumer project (consumer/) the way a user would use rigid:
#
#   cmake -DMODE=install -DRIGID_BINARY_DIR=... -DPREFIX=... -P run_consumer.cmake
#       cmake --install rigid's build into PREFIX (the fixture of the find_package tests)
#   cmake -DMODE=find_package|add_subdirectory -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#         [-DPREFIX=...] [-DRIGID_SOURCE_DIR=...] [-DCOMPONENTS=a,b] [-DOPTIONAL_COMPONENTS=c]
#         [-DALL=ON] [-DEXTRA_ARGS=-DX=Y,...] [-DEXPECT_FAILURE=<regex>] -P run_consumer.cmake
#       configure, build and run every program of the consumer; with EXPECT_FAILURE the
#       configure must fail and its output match the regex (a missing component's message)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "command failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run(${CMAKE_COMMAND} --install ${RIGID_BINARY_DIR} --prefix ${PREFIX})
  return()
endif()

file(REMOVE_RECURSE ${WORK_DIR})
# The consumer is built without the sanitizer flags a test preset may use for rigid's own build.
set(args -S ${CMAKE_CURRENT_LIST_DIR}/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
    -DCOMPONENTS=${COMPONENTS} -DOPTIONAL_COMPONENTS=${OPTIONAL_COMPONENTS} -DALL=${ALL})
if(EXTRA_ARGS)
  string(REPLACE "," ";" extra "${EXTRA_ARGS}")
  list(APPEND args ${extra})
endif()
if(MODE STREQUAL "find_package")
  list(APPEND args -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
elseif(MODE STREQUAL "add_subdirectory")
  list(APPEND args -DRIGID_SOURCE_DIR=${RIGID_SOURCE_DIR})
else()
  message(FATAL_ERROR "MODE must be install, find_package or add_subdirectory, got '${MODE}'")
endif()

if(DEFINED EXPECT_FAILURE)
  execute_process(COMMAND ${CMAKE_COMMAND} ${args} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(result EQUAL 0)
    message(FATAL_ERROR "the consumer configured, but it should have failed:\n${out}\n${err}")
  endif()
  string(REGEX REPLACE "[ \t\r\n]+" " " flat "${out} ${err}")  # CMake wraps long messages
  if(NOT flat MATCHES "${EXPECT_FAILURE}")
    message(FATAL_ERROR "the consumer failed, but without a message matching '${EXPECT_FAILURE}':\n${out}\n${err}")
  endif()
  message(STATUS "failed as expected:\n${err}")
  return()
endif()

run(${CMAKE_COMMAND} ${args})
message(STATUS "${last_output}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
file(READ ${WORK_DIR}/build/programs.txt programs)
if(NOT programs)
  message(FATAL_ERROR "the consumer built no program")
endif()
foreach(program IN LISTS programs)
  run(${WORK_DIR}/build/${program})
  if(NOT last_output MATCHES "${program}: ok")
    message(FATAL_ERROR "${program} ran but did not report success:\n${last_output}")
  endif()
  message(STATUS "${last_output}")
endforeach()
