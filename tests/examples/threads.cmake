# The examples on threads (--threads N: the step on a rigid::TbbExecutor of N threads). The world
# promises a state bit-identical for any executor and thread count (world/executor.hpp), so
# the state_hash of a run on 2 and on 4 threads must be the one on 1 thread (and the one of a
# run without --threads). --threads 0 is refused. Examples built without oneTBB (no
# rigid::parallel) must refuse --threads 2 with a message and still run on 1; their
# comparisons are then registered DISABLED (ctest: "Not Run (Disabled)"), not failed.
#
# This file is both the tests' list (included by CMakeLists.txt, as every tests/examples/*.cmake)
# and, run with -P, the script they run:
#   cmake "-DCOMMAND=prog;args" "-DTHREADS=2;4" -P threads.cmake
#       runs prog args, then prog args --threads 1, --threads 2, ...: each must exit 0 and print
#       JSON with "threads" as asked (1 without --threads) and the same state_hash (16 hex digits);
#   cmake "-DCOMMAND=prog;args" "-DTHREADS=2" -DREFUSED=ON -P threads.cmake
#       prog args --threads 1 must run, prog args --threads 2 must exit non-zero saying it needs
#       oneTBB (a build without it).
if(CMAKE_SCRIPT_MODE_FILE)
  # run_threads(<n or empty> <out var>): the program's JSON; fails on a non-zero exit.
  function(run_threads n out_var)
    if(n STREQUAL "")
      set(cmd ${COMMAND})
    else()
      set(cmd ${COMMAND} --threads ${n})
    endif()
    execute_process(COMMAND ${cmd} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT result EQUAL 0)
      message(FATAL_ERROR "exit code ${result}: ${cmd}\n${out}\n${err}")
    endif()
    string(JSON threads ERROR_VARIABLE json_error GET "${out}" threads)
    if(json_error)
      message(FATAL_ERROR "no \"threads\" key: ${json_error}\n${cmd}\n${out}")
    endif()
    if(n STREQUAL "")
      set(n 1)
    endif()
    if(NOT threads EQUAL n)
      message(FATAL_ERROR "\"threads\" is ${threads}, not ${n}: ${cmd}\n${out}")
    endif()
    string(JSON hash ERROR_VARIABLE json_error GET "${out}" state_hash)
    if(json_error OR NOT hash MATCHES "^[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]$")
      message(FATAL_ERROR "state_hash is not 16 hexadecimal digits: '${hash}' ${json_error}\n${cmd}\n${out}")
    endif()
    set(${out_var} ${hash} PARENT_SCOPE)
  endfunction()

  if(REFUSED)
    run_threads(1 hash_1)
    foreach(n IN LISTS THREADS)
      execute_process(COMMAND ${COMMAND} --threads ${n} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
      if(result EQUAL 0)
        message(FATAL_ERROR "--threads ${n} ran in a build without oneTBB: ${COMMAND}\n${out}")
      endif()
      if(NOT err MATCHES "needs oneTBB")
        message(FATAL_ERROR "--threads ${n} refused (exit ${result}) without saying it needs oneTBB: ${COMMAND}\n${err}")
      endif()
      message(STATUS "--threads ${n} refused: ${err}")
    endforeach()
    message(STATUS "--threads 1: state_hash ${hash_1}")
    return()
  endif()

  run_threads("" hash_default)
  run_threads(1 hash_1)
  set(differ "")
  if(NOT hash_1 STREQUAL hash_default)
    string(APPEND differ "\n  --threads 1: ${hash_1}, without --threads: ${hash_default}")
  endif()
  foreach(n IN LISTS THREADS)
    run_threads(${n} hash_${n})
    if(NOT hash_${n} STREQUAL hash_1)
      string(APPEND differ "\n  --threads ${n}: ${hash_${n}}, --threads 1: ${hash_1}")
    endif()
  endforeach()
  if(differ)
    message(FATAL_ERROR "state_hash depends on the thread count: ${COMMAND}${differ}")
  endif()
  list(JOIN THREADS ", " threads_text)
  message(STATUS "state_hash ${hash_1} on 1, ${threads_text} threads and without --threads")
  return()
endif()

if(NOT TARGET rigid::collision OR NOT TARGET rigid_scenes)
  return()
endif()
# The examples link rigid::parallel exactly when it exists (examples/CMakeLists.txt, PARALLEL).
if(TARGET rigid::parallel)
  set(examples_have_tbb ON)
else()
  set(examples_have_tbb OFF)
endif()

# rigid_add_threads_test(NAME <name> PROGRAM <program> ARGS <args...>): <program> <args> gives
# the same state_hash on 1, 2 and 4 threads; without oneTBB, a DISABLED test and one that
# checks --threads 2 is refused.
function(rigid_add_threads_test)
  cmake_parse_arguments(ARG "" "NAME;PROGRAM" "ARGS" ${ARGN})
  set(command "$<TARGET_FILE:${ARG_PROGRAM}>;${ARG_ARGS}")
  add_test(NAME "${ARG_NAME}"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" "-DTHREADS=2;4" -P ${CMAKE_CURRENT_FUNCTION_LIST_FILE})
  set_tests_properties("${ARG_NAME}" PROPERTIES LABELS example)
  if(NOT examples_have_tbb)
    set_tests_properties("${ARG_NAME}" PROPERTIES DISABLED TRUE)
  endif()
endfunction()

rigid_add_threads_test(NAME "example: pile of 4^3 spheres gives the same state_hash on 1, 2 and 4 threads"
  PROGRAM pile ARGS --shape sphere --grid 4 --steps 200 --json)
rigid_add_threads_test(NAME "example: pile of 3^3 boxes, --sleep off, gives the same state_hash on 1, 2 and 4 threads"
  PROGRAM pile ARGS --shape box --grid 3 --steps 200 --sleep off --json)
rigid_add_threads_test(NAME "example: stack of 10 gives the same state_hash on 1, 2 and 4 threads"
  PROGRAM stack ARGS --boxes 10 --json)
rigid_add_threads_test(NAME "example: bounce gives the same state_hash on 1, 2 and 4 threads"
  PROGRAM bounce ARGS --radius 0.1 --height 1 --restitution 0.8 --json)

foreach(program IN ITEMS pile stack bounce)
  if(program STREQUAL "pile")
    set(args --shape box --grid 2 --steps 10)
  elseif(program STREQUAL "stack")
    set(args --boxes 2 --time 0.1)
  else()
    set(args --radius 0.1 --height 1 --restitution 0.5 --time 0.1)
  endif()
  rigid_add_example_rejects(NAME "example: ${program} rejects --threads 0"
    COMMAND $<TARGET_FILE:${program}> ${args} --threads 0)
  rigid_add_example_rejects(NAME "example: ${program} rejects --threads 257"
    COMMAND $<TARGET_FILE:${program}> ${args} --threads 257)
  if(NOT examples_have_tbb)
    set(name "example: ${program} without oneTBB refuses --threads 2 and runs on 1")
    add_test(NAME "${name}"
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${program}>;${args};--json" -DTHREADS=2 -DREFUSED=ON
                     -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties("${name}" PROPERTIES LABELS example)
  endif()
endforeach()
