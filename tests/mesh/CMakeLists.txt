rigid_add_test(NAME mesh_mass SOURCES test_mesh_mass.cpp LIBRARIES rigid::core)
rigid_add_test(NAME mesh_validation SOURCES test_mesh_validation.cpp LIBRARIES rigid::core)
rigid_add_test(NAME mesh_principal SOURCES test_mesh_principal.cpp LIBRARIES rigid::core)
if(TARGET rigid::io)
  rigid_add_test(NAME mesh_io SOURCES test_io.cpp LIBRARIES rigid::io)
else()
  message(STATUS "rigid: tinyobjloader missing, mesh_io test skipped")
endif()

# The inertia example on committed files: a box (its JSON volume and mass) and an open mesh
# (a clear message and a non-zero exit). The example's target is defined after the tests, so
# the test names it by generator expression.
if(TARGET rigid::io AND RIGID_BUILD_EXAMPLES)
  add_test(NAME "inertia example: box json"
           COMMAND $<TARGET_FILE:inertia> ${CMAKE_CURRENT_SOURCE_DIR}/data/box_1x2x4.obj --density 2 --json)
  set_tests_properties("inertia example: box json" PROPERTIES LABELS example
    PASS_REGULAR_EXPRESSION "\"mass\": 16\\.0.*\"volume\": 8\\.0")
  add_test(NAME "inertia example: open mesh rejected"
           COMMAND $<TARGET_FILE:inertia> ${CMAKE_CURRENT_SOURCE_DIR}/data/open_triangle.stl)
  set_tests_properties("inertia example: open mesh rejected" PROPERTIES LABELS example WILL_FAIL TRUE)
endif()
