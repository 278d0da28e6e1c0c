if(TARGET rigid_scenes AND TARGET rigid::collision)
  # The core-only half of the free-flight skip, compiled with rigid::core's include paths and
  # definitions only (no RIGID_HAS_COLLISION), linked into bench_world.
  add_library(bench_world_core_only OBJECT free_flight_core.cpp)
  target_link_libraries(bench_world_core_only PRIVATE rigid::core benchmark::benchmark rigid_warnings)
  if(TARGET rigid_examples_worlds_core)  # its World<double> from the examples' instances, as bench_world's
    target_compile_options(bench_world_core_only PRIVATE -include ${PROJECT_SOURCE_DIR}/examples/common/worlds.hpp)
  endif()
  rigid_add_benchmark(NAME bench_world SOURCES bench_world.cpp $<TARGET_OBJECTS:bench_world_core_only>
                      LIBRARIES rigid_scenes benchmark::benchmark_main SMOKE_FILTER "/2(/|$)")
endif()
if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_benchmark(NAME bench_queries SOURCES bench_queries.cpp
                      LIBRARIES rigid_scenes benchmark::benchmark_main SMOKE_FILTER "/1000$")
endif()
if(TARGET rigid_scenes AND TARGET rigid::collision AND TARGET rigid::io)
  rigid_add_benchmark(NAME bench_compound SOURCES bench_compound.cpp
                      LIBRARIES rigid_scenes benchmark::benchmark_main SMOKE_FILTER "/0$")
  target_compile_definitions(bench_compound PRIVATE RIGID_MESH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/mesh/data")
endif()
if(TARGET rigid_scenes AND TARGET rigid::collision AND TARGET rigid::parallel)
  rigid_add_benchmark(NAME bench_threads SOURCES bench_threads.cpp
                      LIBRARIES rigid_scenes rigid::parallel benchmark::benchmark_main SMOKE_FILTER "/4/[12](/|$)|/bounce/2(/|$)")
endif()
