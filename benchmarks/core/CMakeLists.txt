# bench_step: the free-body step loop, one translation unit per scalar.
rigid_add_benchmark(NAME bench_step
  SOURCES step_double.cpp step_float.cpp
          ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBRARIES rigid::core benchmark::benchmark_main SMOKE_FILTER "/1$")
target_include_directories(bench_step PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/examples)
