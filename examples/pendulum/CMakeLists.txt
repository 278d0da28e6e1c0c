if(NOT TARGET rigid_scenes)
  return()
endif()
rigid_add_example(NAME pendulum LIBRARIES rigid_scenes)
