# work_precision: the run-time-against-error sweep on exact free-body problems (not a Google
# Benchmark: each point is a whole trajectory). One translation unit per scalar and
# representation. The ctest smoke run does one step size of the short projectile problem.
# Off by default (RIGID_BENCH_SWEEPS, see benchmarks/CMakeLists.txt).
if(NOT RIGID_BENCH_SWEEPS)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(work_precision work_precision.cpp sweep_double_matrix.cpp sweep_double_quaternion.cpp
                              sweep_float_matrix.cpp sweep_float_quaternion.cpp)
target_include_directories(work_precision PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_link_libraries(work_precision PRIVATE rigid::core CLI11::CLI11 nlohmann_json::nlohmann_json rigid_warnings)
if(RIGID_BUILD_TESTS)
  add_test(NAME "work_precision: smoke"
           COMMAND work_precision --problem projectile --steps 1 --min-time 0 --reference-check no)
  set_tests_properties("work_precision: smoke" PROPERTIES LABELS benchmark-smoke)
endif()
