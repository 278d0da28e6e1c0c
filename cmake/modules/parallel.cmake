# rigid::parallel: the oneTBB adapter of the world's executor seam (rigid/parallel/
# tbb_executor.hpp). The core never needs it: a world runs serially by default, and an
# application can hand it its own pool through the Executor concept instead.
find_package(TBB QUIET)
if(TBB_FOUND AND TARGET TBB::tbb)
  add_library(rigid_parallel INTERFACE)
  add_library(rigid::parallel ALIAS rigid_parallel)
  set_target_properties(rigid_parallel PROPERTIES EXPORT_NAME parallel)
  target_link_libraries(rigid_parallel INTERFACE rigid_core TBB::tbb)
  target_link_libraries(rigid_rigid INTERFACE rigid_parallel)
  list(APPEND RIGID_EXPORTED_TARGETS rigid_parallel)
  string(APPEND RIGID_CONFIG_DEPENDENCIES "find_dependency(TBB)\n")
else()
  message(STATUS "rigid: oneTBB not found, rigid::parallel (TbbExecutor) not built (Debian: libtbb-dev)")
endif()
