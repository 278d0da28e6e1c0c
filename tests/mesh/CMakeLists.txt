rigid_add_test(NAME mesh_mass SOURCES test_mesh_mass.cpp LIBRARIES rigid::core)
rigid_add_test(NAME mesh_validation SOURCES test_mesh_validation.cpp LIBRARIES rigid::core)
rigid_add_test(NAME mesh_principal SOURCES test_mesh_principal.cpp LIBRARIES rigid::core)
if(TARGET rigid::io)
  rigid_add_test(NAME mesh_io SOURCES test_io.cpp LIBRARIES rigid::io)
  target_compile_definitions(mesh_io PRIVATE RIGID_MESH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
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

# The inertia example on the reader's hard cases (data/, written by hand: see the test names).
# rigid_inertia_test(NAME <name> ARGS <args...> [CHECKS <key> <op> <value> ...]): JSON checks
# as tests/examples/check_json.cmake does them; rigid_inertia_rejects(NAME <name> ARGS <args...>
# MESSAGE <regex>): a non-zero exit and a message matching <regex>.
if(TARGET rigid::io AND RIGID_BUILD_EXAMPLES)
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  function(rigid_inertia_test)
    cmake_parse_arguments(ARG "" "NAME" "ARGS;CHECKS" ${ARGN})
    rigid_add_example_test(NAME "inertia example: ${ARG_NAME}" COMMAND $<TARGET_FILE:inertia> ${ARG_ARGS} --json
                           CHECKS ${ARG_CHECKS})
  endfunction()
  function(rigid_inertia_rejects)
    cmake_parse_arguments(ARG "" "NAME;MESSAGE" "ARGS" ${ARGN})
    add_test(NAME "inertia example: ${ARG_NAME}"
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:inertia>;${ARG_ARGS}" "-DMESSAGE=${ARG_MESSAGE}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_rejection.cmake)
    set_tests_properties("inertia example: ${ARG_NAME}" PROPERTIES LABELS example)
  endfunction()

  # A tetrahedron with a corner split in two, 2^-23 (one float32 ulp) apart: five vertices,
  # volume (1 + 2^-23) / 6 = 0.16666668653488159 (the pyramid over a quadrilateral of area
  # (1 + 2^-23) / 2); welding them would give 1/6 = 0.16666666666666666.
  rigid_inertia_test(NAME "corners one float ulp apart stay apart" ARGS ${data}/one_ulp_corners.stl
    CHECKS vertices EQUAL 5 volume GREATER 0.1666666860 volume LESS 0.1666666870 dropped_triangles EXISTS 0)
  # Welding on request: at 1e-6 m the two corners are one (and the two facets between them,
  # now zero-area slivers, are left out): the tetrahedron of volume 1/6.
  rigid_inertia_test(NAME "--weld merges corners within the tolerance" ARGS ${data}/one_ulp_corners.stl --weld 1e-6
    CHECKS vertices EQUAL 4 volume GREATER 0.1666666666 volume LESS 0.1666666667
           dropped_triangles[0] EQUAL 2 dropped_triangles[1] EQUAL 5)
  rigid_inertia_rejects(NAME "--weld rejects a negative tolerance" ARGS ${data}/one_ulp_corners.stl --weld -1
    MESSAGE "weld_tolerance must be finite and >= 0, got -1")
  # A unit cube with a vertex on one edge, both faces at it fanned: facets 5 and 12 have zero
  # area and pair each other's edges, so the cube (volume 1, I = 1/6 about its centre) remains.
  rigid_inertia_test(NAME "zero-area fan triangles are left out" ARGS ${data}/cube_fan_zero_area.stl
    CHECKS volume GREATER 0.999999999999 volume LESS 1.000000000001
           principal_moments[0] GREATER 0.166666666666 principal_moments[2] LESS 0.166666666667
           dropped_triangles[0] EQUAL 5 dropped_triangles[1] EQUAL 12)
  rigid_inertia_rejects(NAME "--degenerate reject names the zero-area facet" ARGS ${data}/cube_fan_zero_area.stl --degenerate reject
    MESSAGE "facet 5 .vertices [0-9, ]+. is degenerate .zero area.: its corners .* are collinear")
  rigid_inertia_rejects(NAME "a needle in a T-junction cannot be dropped" ARGS ${data}/cube_t_junction_needle.stl
    MESSAGE "facet 14 .* is degenerate .*cannot be dropped.*T-junction")
  # The cube with every facet reversed: refused by default (signed volume -1), taken flipped
  # with --flip.
  rigid_inertia_rejects(NAME "an inside-out mesh is refused, pointing at --flip" ARGS ${data}/cube_inside_out.stl
    MESSAGE "inward orientation.*signed volume -1 .*--flip")
  rigid_inertia_test(NAME "--flip takes an inside-out mesh flipped" ARGS ${data}/cube_inside_out.stl --flip
    CHECKS volume EQUAL 1 signed_volume EQUAL -1 flipped EXISTS 0 com[0] EQUAL 0.5)
  # Two unit cubes as two `o` objects sharing a face: one mesh is non-manifold, the compound is
  # the 2x1x1 box (volume 2; at density 3, mass 6 and I = m/12 (2, 5, 5) = (1, 2.5, 2.5)).
  rigid_inertia_rejects(NAME "pieces sharing a face are refused as one mesh" ARGS ${data}/two_cubes_sharing_a_face.obj
    MESSAGE "non-manifold")
  rigid_inertia_test(NAME "--compound sums pieces that share a face" ARGS ${data}/two_cubes_sharing_a_face.obj
    --compound --density 3
    CHECKS pieces EQUAL 2 convex_pieces EQUAL 2 volume GREATER 1.999999999999 volume LESS 2.000000000001
           mass GREATER 5.99999999999 mass LESS 6.00000000001
           principal_moments[0] GREATER 0.999999999999 principal_moments[0] LESS 1.000000000001
           principal_moments[2] GREATER 2.499999999999 principal_moments[2] LESS 2.500000000001)
  # Bullet's V-HACD duck (data/README.md): 5 convex pieces that share no face, so read as one
  # mesh it has the same volume, 1.2537402086 m^3 (measured by this example without --compound);
  # the hull of the original mesh, duck_hull.obj, encloses 1.5206.
  rigid_inertia_test(NAME "--compound reads the V-HACD duck" ARGS ${data}/duck_vhacd.obj --compound
    CHECKS pieces EQUAL 5 convex_pieces EQUAL 5 volume GREATER 1.2537 volume LESS 1.2538)
  rigid_inertia_rejects(NAME "--compound names an open piece" ARGS ${data}/two_cubes_one_open.obj --compound
    MESSAGE "piece 2 of 2 .'right'.*open")
  rigid_inertia_rejects(NAME "--compound refuses an STL file" ARGS ${data}/cube_inside_out.stl --compound
    MESSAGE "--compound needs an OBJ file")
  rigid_inertia_rejects(NAME "--compound refuses --shell" ARGS ${data}/two_cubes_sharing_a_face.obj --compound --shell
    MESSAGE "excludes")
endif()
