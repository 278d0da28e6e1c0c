# The stress suite (issue 7): `ctest -L stress`. Each scenario prints the figure it measured
# against its criterion ("[stress] ..." lines; `ctest -L stress -V` shows them). One program
# per concern, so they compile in parallel and the rotation scenarios need no FCL.
rigid_add_test(NAME stress_rotation SOURCES test_rotation_stress.cpp LIBRARIES rigid::core LABELS stress)
if(TARGET rigid_scenes AND TARGET rigid::collision)
  rigid_add_test(NAME stress_world SOURCES test_world_stress.cpp LIBRARIES rigid_scenes LABELS stress)
  rigid_add_test(NAME stress_large_coordinates SOURCES test_large_coordinates.cpp LIBRARIES rigid_scenes LABELS stress)
endif()

# The seeded random-input driver of the fuzz targets (fuzz/driver.cpp): the committed corpus,
# synthesised huge inputs and a fixed number of seeded mutations, with g++, in every build
# (under ASan + UBSan in the sanitizer build). Label "fuzz". The libFuzzer programs on the same
# targets are built by fuzz/CMakeLists.txt with clang (see fuzz/README.md).
set(rigid_fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz)
add_executable(fuzz_driver ${rigid_fuzz_dir}/driver.cpp ${rigid_fuzz_dir}/harness_mesh.cpp)
target_link_libraries(fuzz_driver PRIVATE rigid::core rigid_warnings)
if(TARGET rigid::io)
  # tinyobjloader compiled from its header in this program (as the libFuzzer build does), so
  # the sanitizers see inside it; rigid::io's prebuilt library is not linked.
  target_sources(fuzz_driver PRIVATE ${rigid_fuzz_dir}/harness_obj.cpp ${rigid_fuzz_dir}/tinyobj_impl.cpp)
  target_compile_definitions(fuzz_driver PRIVATE RIGID_FUZZ_HAS_OBJ=1 TINYOBJLOADER_USE_DOUBLE)
endif()
add_test(NAME "fuzz: seeded random inputs on the OBJ, STL and mesh targets"
         COMMAND fuzz_driver ${rigid_fuzz_dir}/corpus --seed 7
                 # Sized for a few seconds: the unoptimised sanitizer build is ~30x slower.
                 --iterations $<IF:$<CONFIG:Debug>,1500,4000> --huge-scale $<IF:$<CONFIG:Debug>,0.25,1>)
set_tests_properties("fuzz: seeded random inputs on the OBJ, STL and mesh targets" PROPERTIES LABELS fuzz TIMEOUT 300)

# With clang (the sanitizer build), the libFuzzer programs themselves, each fuzzed for a few
# seconds from the committed corpus as part of ctest; new inputs go to a scratch corpus in
# the build folder, a crash to fuzz-findings/ there (fuzz/run.sh does the same for longer).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(${rigid_fuzz_dir} fuzz)
  set(rigid_fuzz_seconds 8 CACHE STRING "seconds of libFuzzer per target in ctest")
  foreach(target IN LISTS rigid_fuzz_targets)
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus/${target})
    file(MAKE_DIRECTORY ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/fuzz-findings)
    add_test(NAME "fuzz: libFuzzer on the ${target} target"
             COMMAND fuzz_${target} -max_total_time=${rigid_fuzz_seconds} -seed=1 -timeout=10 -rss_limit_mb=2048
                     -max_len=65536 -print_final_stats=1
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz-findings/${target}-
                     ${scratch} ${rigid_fuzz_dir}/corpus/${target})
    set_tests_properties("fuzz: libFuzzer on the ${target} target" PROPERTIES LABELS fuzz TIMEOUT 120)
  endforeach()
endif()

# Bad-input hardening (issue 7): the entry points given checks, with the values named.
rigid_add_test(NAME hardening_core SOURCES test_hardening_core.cpp LIBRARIES rigid::core LABELS hardening)
if(TARGET rigid_scenes AND TARGET rigid::collision AND TARGET rigid::io)
  rigid_add_test(NAME hardening_collision SOURCES test_hardening_collision.cpp LIBRARIES rigid_scenes rigid::io
                 LABELS hardening)
endif()
