# rigid::io: reading meshes from files (OBJ through tinyobjloader, STL by rigid itself) and,
# when libtinygltf-dev is found, writing recordings as animated glTF 2.0 (io/gltf_writer.hpp).
# tinyobjloader and tinygltf are compiled libraries, so this is a separate target and the
# Eigen-only core stays header-only; mesh mass properties themselves need only rigid::core.
# The double flavour of tinyobjloader keeps every digit of the file's coordinates (the plain
# one parses into float). glTF export comes with the target, so it needs tinyobjloader too.
find_package(tinyobjloader QUIET)
if(tinyobjloader_FOUND AND TARGET tinyobjloader::tinyobjloader_double)
  add_library(rigid_io INTERFACE)
  add_library(rigid::io ALIAS rigid_io)
  set_target_properties(rigid_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(rigid_io INTERFACE rigid_core tinyobjloader::tinyobjloader_double)
  target_link_libraries(rigid_rigid INTERFACE rigid_io)
  list(APPEND RIGID_EXPORTED_TARGETS rigid_io)
  string(APPEND RIGID_CONFIG_DEPENDENCIES "find_dependency(tinyobjloader)\n")
  # glTF export joins the same target (it needs tinygltf only; recording.hpp needs nothing).
  find_package(TinyGLTF QUIET)
  if(TinyGLTF_FOUND AND TARGET TinyGLTF::TinyGLTF)
    target_link_libraries(rigid_io INTERFACE TinyGLTF::TinyGLTF)
    target_compile_definitions(rigid_io INTERFACE RIGID_HAS_GLTF=1)
    string(APPEND RIGID_CONFIG_DEPENDENCIES "find_dependency(TinyGLTF)\n")
    set(RIGID_HAVE_GLTF ON)
  else()
    message(STATUS "rigid: tinygltf not found, glTF export (--gltf in the examples) not built")
    set(RIGID_HAVE_GLTF OFF)
  endif()
else()
  set(RIGID_HAVE_GLTF OFF)
  message(STATUS "rigid: tinyobjloader not found, rigid::io (OBJ/STL reading) not built")
endif()
