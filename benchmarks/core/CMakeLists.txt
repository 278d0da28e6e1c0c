rigid_add_benchmark(NAME bench_step
  SOURCES bench_step.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBRARIES rigid::core SMOKE_FILTER "/1$|/8$")
target_include_directories(bench_step PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
