# rigid::io: reading meshes from files (OBJ through tinyobjloader, STL by rigid itself).
# tinyobjloader is a compiled library, so this is a separate target and the Eigen-only core
# stays header-only; mesh mass properties themselves need only rigid::core. The double
# flavour of tinyobjloader keeps every digit of the file's coordinates (the plain one parses
# into float).
find_package(tinyobjloader QUIET)
if(tinyobjloader_FOUND AND TARGET tinyobjloader::tinyobjloader_double)
  add_library(rigid_io INTERFACE)
  add_library(rigid::io ALIAS rigid_io)
  set_target_properties(rigid_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(rigid_io INTERFACE rigid_core tinyobjloader::tinyobjloader_double)
  # Lets an umbrella header include the readers only where they can link.
  target_compile_definitions(rigid_io INTERFACE RIGID_HAS_IO=1)
  target_link_libraries(rigid_rigid INTERFACE rigid_io)
  list(APPEND RIGID_EXPORTED_TARGETS rigid_io)
  string(APPEND RIGID_CONFIG_DEPENDENCIES "find_dependency(tinyobjloader)\n")
else()
  message(STATUS "rigid: tinyobjloader not found, rigid::io (OBJ/STL reading) not built")
endif()
