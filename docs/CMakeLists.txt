# The API reference from the headers (Doxygen; Debian's doxygen): target `docs` writes
# <build>/docs/html, and the test `docs: the API reference builds without a warning` (label
# docs) runs the same with every warning an error, undocumented public API included.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "rigid: doxygen not found, no docs target (Debian: doxygen)")
  return()
endif()

# The headers whose every public type and function has its one line (what it is, units,
# frames). A header joins this list when it is complete; the rest are listed below it so that
# the gap is visible, not hidden.
set(RIGID_DOCUMENTED_HEADERS
  core.hpp rigid.hpp collision.hpp io.hpp version.hpp error.hpp inlining.hpp
  math/types.hpp math/skew.hpp math/quaternion.hpp math/so3.hpp math/symmetric_eigen.hpp math/elliptic.hpp
  math/counting_sort.hpp
  body/state.hpp body/orientation.hpp body/mass_properties.hpp body/derived.hpp body/forces.hpp
  integrate/all.hpp integrate/butcher_tableau.hpp integrate/exact_free.hpp integrate/gyroscopic_implicit_euler.hpp
  integrate/integrator.hpp integrate/lie_runge_kutta.hpp integrate/load_splitting.hpp integrate/runge_kutta.hpp
  integrate/semi_implicit_euler.hpp integrate/splitting.hpp integrate/step_common.hpp integrate/torque_free_solution.hpp
  collision/contact.hpp collision/pose.hpp collision/shapes.hpp collision/mass.hpp collision/manifold.hpp
  collision/time_of_impact.hpp collision/collider.hpp
  collision/narrow_phase.hpp collision/contact_options.hpp collision/contact_sink.hpp
  collision/closest_on_segment_triangle.hpp collision/primitive_contacts.hpp collision/half_space_contacts.hpp
  collision/mesh_contacts.hpp collision/convex_hull.hpp collision/qhull.hpp collision/filter.hpp collision/box_box.hpp
  collision/aabb_tree.hpp collision/aabb_tree_balance.hpp collision/aabb_tree_pairs.hpp collision/aabb_tree_queries.hpp
  collision/aabb_tree_validate.hpp
  collision/ray_cast.hpp collision/advancement.hpp collision/compound.hpp collision/compound_contacts.hpp
  collision/point_query.hpp collision/shape_cast.hpp
  world/queries/common.hpp world/queries/ray.hpp world/queries/overlap.hpp world/queries/closest_point.hpp
  world/queries/shape_cast.hpp
  debug/drawer.hpp debug/draw_world.hpp debug/shape_mesh.hpp
  mesh/all.hpp mesh/triangle_mesh.hpp mesh/integrals.hpp mesh/mass_properties.hpp mesh/numbering.hpp
  mesh/operations.hpp mesh/principal_axes.hpp mesh/principal_body.hpp mesh/validation.hpp mesh/weld.hpp
  mesh/primitives/tessellation.hpp
  io/mesh_reader.hpp io/obj_reader.hpp io/stl_reader.hpp io/read_options.hpp io/recording.hpp
  io/gltf_writer.hpp io/write_error.hpp
  response/impulse.hpp response/material.hpp response/contact_solver.hpp response/contact_positions.hpp
  response/contact_constraint.hpp response/contact_rows.hpp response/velocity_row.hpp response/solver_body.hpp
  response/solver_settings.hpp
  world/all.hpp world/body.hpp world/broad_phase.hpp world/no_contacts.hpp world/fcl_detector.hpp
  world/collision_world.hpp world/world.hpp world/step.hpp world/body_edits.hpp world/state_hash.hpp world/settings.hpp world/body_id.hpp world/queries.hpp
  world/body_store.hpp world/stages/margins.hpp world/stages/find_pairs.hpp world/stages/narrow_phase.hpp
  world/stages/build_constraints.hpp world/stages/speculative.hpp world/stages/contact_levels.hpp
  world/stages/solve_contacts.hpp world/stages/integrate.hpp world/stages/free_flight.hpp world/stages/sleep.hpp
  world/stages/diagnostics.hpp world/stages/local_numbers.hpp world/stages/solver_bodies.hpp
  world/stages/constraint_batch.hpp world/stages/solve_joints.hpp world/stages/solve_joints_projection.hpp
  world/stages/solve_joints_rattle.hpp world/stages/continuous_collision.hpp world/joint_store.hpp
  world/executor.hpp world/stage_times.hpp world/stages/solve_schedule.hpp parallel/tbb_executor.hpp
  joints/joint_row.hpp joints/ball.hpp joints/hinge.hpp joints/slider.hpp joints/fixed.hpp joints/distance.hpp
)
# Every public header is in the list above; a new one joins it with its /// lines.

set(RIGID_DOCS_OUTPUT ${CMAKE_CURRENT_BINARY_DIR})
set(RIGID_DOCS_INPUT "${CMAKE_CURRENT_SOURCE_DIR}/api.md ${CMAKE_CURRENT_SOURCE_DIR}/namespaces.dox")
foreach(header IN LISTS RIGID_DOCUMENTED_HEADERS)
  string(APPEND RIGID_DOCS_INPUT " ${PROJECT_SOURCE_DIR}/include/rigid/${header}")
endforeach()
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
          -DLOG=${RIGID_DOCS_OUTPUT}/warnings.log -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake
  COMMENT "API reference: ${RIGID_DOCS_OUTPUT}/html/index.html"
  VERBATIM)

if(RIGID_BUILD_TESTS)
  add_test(NAME "docs: the API reference builds without a warning"
           COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                   -DLOG=${RIGID_DOCS_OUTPUT}/warnings.log -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake)
  set_tests_properties("docs: the API reference builds without a warning" PROPERTIES LABELS docs)
endif()
