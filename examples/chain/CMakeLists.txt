if(NOT TARGET rigid_scenes)
  return()
endif()
rigid_add_example(NAME chain LIBRARIES rigid_scenes)
