if(NOT TARGET rigid_scenes OR NOT TARGET rigid::collision)
  return()
endif()
rigid_add_example(NAME bounce LIBRARIES rigid_scenes PARALLEL)
