find_package(benchmark REQUIRED)

# Bullet, ODE and MuJoCo running the same scenes (benchmarks/peers/): off by default, so that
# neither the library nor CI ever needs them.
option(RIGID_BENCH_PEERS "Build the peer programs (Bullet, ODE, MuJoCo) of the benchmarks" OFF)
# Jolt Physics is not a Debian package: peer_jolt is built, with the other peers, only when asked
# for and given Jolt's install prefix in CMAKE_PREFIX_PATH (benchmarks/peers/jolt_engine.cpp).
option(RIGID_BENCH_JOLT "Also build peer_jolt (needs RIGID_BENCH_PEERS and an installed Jolt)" OFF)
# The work-precision sweep (benchmarks/precision/) instantiates every integrator for two
# scalars, two representations and two force fields: about 95 s of compilation, more than all
# the other benchmarks together, so CI does not build it; tools/bench/run_all.sh does.
option(RIGID_BENCH_SWEEPS "Build the work-precision sweep program of the benchmarks" OFF)

# rigid_add_benchmark(NAME <name> SOURCES <files...> LIBRARIES <targets...> [SMOKE_FILTER <regex>])
# A Google Benchmark program, plus a ctest smoke run labelled "benchmark-smoke" so the
# benchmarks cannot rot: the benchmarks matching SMOKE_FILTER (default: all; give a regex that
# picks the tiny sizes) for one short repetition. It checks that they run, not how fast.
function(rigid_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME;SMOKE_FILTER" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SMOKE_FILTER)
    set(ARG_SMOKE_FILTER ".")
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE benchmark::benchmark rigid_warnings ${ARG_LIBRARIES})
  # With the examples in the build, a benchmark of worlds (one on the shared scenes) links their
  # World instances (examples/common/worlds.hpp, put in front of each file) rather than
  # compiling the step again: the same code at the same -O3, one call a step
  # (docs/build_time.md). Without the examples it compiles its own.
  if(TARGET rigid_examples_worlds_core AND rigid_scenes IN_LIST ARG_LIBRARIES)
    rigid_use_world_instances(${ARG_NAME} ${PROJECT_SOURCE_DIR}/examples/common/worlds.hpp rigid_examples_worlds_core
                              rigid_examples_worlds_collision ${ARG_LIBRARIES})
  endif()
  if(RIGID_BUILD_TESTS)
    add_test(NAME "${ARG_NAME}: smoke"
             COMMAND ${ARG_NAME} --benchmark_min_time=0.0001 "--benchmark_filter=${ARG_SMOKE_FILTER}")
    set_tests_properties("${ARG_NAME}: smoke" PROPERTIES LABELS benchmark-smoke)
  endif()
endfunction()

file(GLOB bench_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT bench_lists)
foreach(bench_list IN LISTS bench_lists)
  get_filename_component(bench_dir ${bench_list} DIRECTORY)
  add_subdirectory(${bench_dir})
endforeach()
