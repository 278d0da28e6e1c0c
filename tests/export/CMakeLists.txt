# Issue 9, "see the simulation": the debug-draw hook, recordings and glTF export (C++), the
# Khronos glTF validator on a file from every example, the viewer in headless Chromium, and
# the CSV plot script. Tools that are not installed make their test skip (exit 77) with a
# message that says what to install.
if(NOT RIGID_HAVE_GLTF OR NOT TARGET rigid_scenes OR NOT TARGET rigid::collision)
  message(STATUS "rigid: tinygltf or collision missing, export tests skipped")
  return()
endif()
rigid_add_test(NAME export SOURCES test_export.cpp LIBRARIES rigid_scenes)

if(NOT RIGID_BUILD_EXAMPLES)
  return()
endif()

set(viewer_dir ${PROJECT_SOURCE_DIR}/tools/viewer)
set(export_out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(skip_code 77)

# rigid_export_skip(NAME <test> REASON <text>): a test that says why it cannot run and skips.
function(rigid_export_skip)
  cmake_parse_arguments(ARG "" "NAME;REASON" "" ${ARGN})
  add_test(NAME "${ARG_NAME}" COMMAND sh -c "echo 'SKIPPED: ${ARG_REASON}'; exit ${skip_code}")
  set_tests_properties("${ARG_NAME}" PROPERTIES SKIP_RETURN_CODE ${skip_code} LABELS export)
endfunction()

# The fixture: every example records a short run (--gltf, and --csv where there is time).
add_test(NAME "export: every example records a glTF file and a CSV"
         COMMAND ${CMAKE_COMMAND} -DOUT=${export_out} -DMESH=${PROJECT_SOURCE_DIR}/tests/mesh/data/box_1x2x4.obj
                 -DSPIN=$<TARGET_FILE:spin> -DINERTIA=$<TARGET_FILE:inertia> -DBOUNCE=$<TARGET_FILE:bounce>
                 -DSTACK=$<TARGET_FILE:stack> -DPILE=$<TARGET_FILE:pile> -DCRADLE=$<TARGET_FILE:cradle>
                 -DINCLINE=$<TARGET_FILE:incline> -DDOOR=$<TARGET_FILE:door> -DRAGDOLL=$<TARGET_FILE:ragdoll>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/record_examples.cmake)
set_tests_properties("export: every example records a glTF file and a CSV" PROPERTIES
  FIXTURES_SETUP rigid_export_files LABELS "export;example")
set(example_files spin inertia bounce stack pile cradle incline door ragdoll)
list(TRANSFORM example_files PREPEND ${export_out}/)
list(TRANSFORM example_files APPEND .glb)

# Khronos glTF validator (npm gltf-validator, in tools/viewer after `npm ci`).
find_program(RIGID_NODE node)
if(RIGID_NODE AND NOT EXISTS "${RIGID_NODE}")
  set(RIGID_NODE "")
endif()
set(validator_name "export: the Khronos glTF validator finds no error in any example's file")
if(NOT RIGID_NODE)
  rigid_export_skip(NAME "${validator_name}" REASON "node not found (apt-get install nodejs)")
elseif(NOT EXISTS ${viewer_dir}/node_modules/gltf-validator/package.json)
  rigid_export_skip(NAME "${validator_name}" REASON "gltf-validator not installed (npm ci --prefix tools/viewer)")
else()
  add_test(NAME "${validator_name}" COMMAND ${RIGID_NODE} ${viewer_dir}/test/validate.mjs ${example_files})
  set_tests_properties("${validator_name}" PROPERTIES FIXTURES_REQUIRED rigid_export_files LABELS export)
endif()

# The viewer in headless Chromium: bounce (the ball moves) and stack (nothing moves).
find_program(RIGID_CHROMIUM chromium)
if(RIGID_CHROMIUM AND NOT EXISTS "${RIGID_CHROMIUM}")
  set(RIGID_CHROMIUM "")
endif()
set(e2e_name "export: the viewer in headless Chromium shows the bodies moving and reports no error")
if(NOT RIGID_NODE OR NOT RIGID_CHROMIUM)
  rigid_export_skip(NAME "${e2e_name}" REASON "node or chromium not found (apt-get install nodejs chromium)")
elseif(NOT EXISTS ${viewer_dir}/node_modules/playwright-core/package.json OR NOT EXISTS ${viewer_dir}/node_modules/three/package.json)
  rigid_export_skip(NAME "${e2e_name}" REASON "playwright-core or three not installed (npm ci --prefix tools/viewer)")
else()
  add_test(NAME "${e2e_name}"
           COMMAND ${RIGID_NODE} ${viewer_dir}/test/e2e.mjs --chromium ${RIGID_CHROMIUM} --files ${export_out}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/screenshots bounce=bounce.glb@0.1,0.45 stack=stack.glb@0,2)
  set_tests_properties("${e2e_name}" PROPERTIES FIXTURES_REQUIRED rigid_export_files LABELS export
                       SKIP_RETURN_CODE ${skip_code} TIMEOUT 180)
endif()

# The plot script, with the first python3 that has matplotlib (pyenv's may not; Debian's
# python3-matplotlib is in /usr/bin).
set(plot_name "export: plot_timeseries.py turns an example's CSV into a PNG")
set(RIGID_PLOT_PYTHON "")
find_program(python_on_path NAMES python3)
foreach(candidate IN ITEMS ${python_on_path} /usr/bin/python3)
  if(candidate AND EXISTS ${candidate} AND NOT RIGID_PLOT_PYTHON)
    execute_process(COMMAND ${candidate} -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
    if(no_matplotlib EQUAL 0)
      set(RIGID_PLOT_PYTHON ${candidate})
    endif()
  endif()
endforeach()
if(NOT RIGID_PLOT_PYTHON)
  rigid_export_skip(NAME "${plot_name}" REASON "no python3 with matplotlib (apt-get install python3-matplotlib)")
else()
  add_test(NAME "${plot_name}"
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${RIGID_PLOT_PYTHON} -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/plot_timeseries.py
                   -DOUT=${export_out} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plot.cmake)
  set_tests_properties("${plot_name}" PROPERTIES FIXTURES_REQUIRED rigid_export_files LABELS export)
endif()
