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

# Bad-input hardening (issue 7): the entry points given checks, with the values named.
rigid_add_test(NAME hardening_core SOURCES test_hardening_core.cpp LIBRARIES rigid::core LABELS hardening)
if(TARGET rigid_scenes AND TARGET rigid::collision AND TARGET rigid::io)
  rigid_add_test(NAME hardening_collision SOURCES test_hardening_collision.cpp LIBRARIES rigid_scenes rigid::io
                 LABELS hardening)
endif()
