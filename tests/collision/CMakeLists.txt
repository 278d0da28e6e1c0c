# The AABB tree needs only Eigen: it is built and tested without FCL as well.
rigid_add_test(NAME collision_aabb_tree
  SOURCES test_aabb_tree.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/allocation_counter.cpp
  LIBRARIES rigid::core)
if(NOT TARGET rigid::collision)
  message(STATUS "rigid: FCL/libccd missing, collision tests skipped")
  return()
endif()
rigid_add_test(NAME collision_shapes SOURCES test_shapes.cpp LIBRARIES rigid::collision)
rigid_add_test(NAME collision_narrow_phase SOURCES test_narrow_phase.cpp LIBRARIES rigid::collision)
rigid_add_test(NAME collision_box_box SOURCES test_box_box.cpp LIBRARIES rigid::collision)
rigid_add_test(NAME collision_time_of_impact SOURCES test_time_of_impact.cpp LIBRARIES rigid::collision)
rigid_add_test(NAME collision_convex_hull SOURCES test_convex_hull.cpp LIBRARIES rigid::collision)
rigid_add_test(NAME collision_ray_cast SOURCES test_ray_cast.cpp LIBRARIES rigid::collision LABELS query)
if(TARGET rigid::io)
  rigid_add_test(NAME collision_compound SOURCES test_compound.cpp LIBRARIES rigid::collision rigid::io LABELS compound)
endif()
