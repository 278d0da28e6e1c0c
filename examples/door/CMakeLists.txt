if(NOT TARGET rigid_scenes)
  return()
endif()
rigid_add_example(NAME door LIBRARIES rigid_scenes)
