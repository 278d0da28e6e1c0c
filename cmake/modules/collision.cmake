# rigid::collision: shapes, the FCL/libccd bridge, narrow and broad phase, time of impact.
# Optional: without FCL, libccd and Qhull the target is simply absent and rigid::rigid is core
# only. Qhull builds convex hulls (collision/convex_hull.hpp): its reentrant C library,
# Qhull::qhull_r (Debian's libqhull-dev).
find_package(fcl QUIET)
find_package(ccd QUIET)
find_package(Qhull QUIET CONFIG)
if(fcl_FOUND AND ccd_FOUND AND TARGET Qhull::qhull_r)
  add_library(rigid_collision INTERFACE)
  add_library(rigid::collision ALIAS rigid_collision)
  set_target_properties(rigid_collision PROPERTIES EXPORT_NAME collision)
  target_link_libraries(rigid_collision INTERFACE rigid_core fcl ccd Qhull::qhull_r)
  # For code that must know whether it was given rigid::collision (the core-only benchmark
  # checks that it was not); no header of rigid needs it.
  target_compile_definitions(rigid_collision INTERFACE RIGID_HAS_COLLISION=1)
  target_link_libraries(rigid_rigid INTERFACE rigid_collision)
  list(APPEND RIGID_EXPORTED_TARGETS rigid_collision)
  string(APPEND RIGID_CONFIG_DEPENDENCIES "find_dependency(fcl)\nfind_dependency(ccd)\nfind_dependency(Qhull CONFIG)\n")
  set(RIGID_HAVE_COLLISION ON)
else()
  message(STATUS "rigid: FCL, libccd or Qhull (libqhull_r) not found, rigid::collision is not built")
  set(RIGID_HAVE_COLLISION OFF)
endif()
