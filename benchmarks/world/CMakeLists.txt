if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_benchmark(NAME bench_world SOURCES bench_world.cpp LIBRARIES rigid_scenes SMOKE_FILTER "/2$")
endif()
