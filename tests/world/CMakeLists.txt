# World and response tests. world_core links rigid::core alone: a world without collision
# must build and run without FCL. The others need rigid::collision and the shared scenes.
rigid_add_test(NAME world_core SOURCES test_core_only.cpp LIBRARIES rigid::core)
if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_test(NAME world_impulse SOURCES test_impulse.cpp LIBRARIES rigid_scenes)
  rigid_add_test(NAME world_scenes SOURCES test_scenes.cpp LIBRARIES rigid_scenes)
  rigid_add_test(NAME world_behaviour SOURCES test_behaviour.cpp LIBRARIES rigid_scenes)
endif()
if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_test(NAME world_textbook SOURCES test_textbook.cpp LIBRARIES rigid_scenes)
endif()
if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_test(NAME world_api SOURCES test_api.cpp LIBRARIES rigid_scenes)
endif()
