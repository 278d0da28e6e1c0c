# libFuzzer programs for the mesh readers and mesh validation (fuzz/README.md). A project of
# its own, configured with clang:
#   cmake -S fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
# It can also be pulled into rigid's own build (add_subdirectory(fuzz)) by a configuration
# that uses clang; it needs only the headers, Eigen and tinyobjloader's header.
cmake_minimum_required(VERSION 3.25)
if(PROJECT_IS_TOP_LEVEL OR NOT DEFINED PROJECT_NAME)
  project(rigid_fuzz LANGUAGES CXX)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "rigid fuzz: libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++); "
                      "the g++ driver of the same targets is built by tests/stress")
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)  # -O2 -g: fast, and readable sanitizer reports
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_path(RIGID_FUZZ_TINYOBJ_INCLUDE tiny_obj_loader.h)

set(rigid_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# The harness with coverage instrumentation but without libFuzzer's main; each program links it.
add_library(rigid_fuzz_harness STATIC harness_mesh.cpp)
target_include_directories(rigid_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigid_fuzz_harness PUBLIC Eigen3::Eigen)
target_compile_features(rigid_fuzz_harness PUBLIC cxx_std_20)
target_compile_options(rigid_fuzz_harness PUBLIC -fsanitize=fuzzer-no-link ${rigid_fuzz_sanitizers} -Wall -Wextra -Wpedantic)
target_link_options(rigid_fuzz_harness PUBLIC ${rigid_fuzz_sanitizers})
set(rigid_fuzz_targets stl mesh)
if(RIGID_FUZZ_TINYOBJ_INCLUDE)
  target_sources(rigid_fuzz_harness PRIVATE harness_obj.cpp tinyobj_impl.cpp)
  target_include_directories(rigid_fuzz_harness SYSTEM PUBLIC ${RIGID_FUZZ_TINYOBJ_INCLUDE})
  target_compile_definitions(rigid_fuzz_harness PUBLIC TINYOBJLOADER_USE_DOUBLE)
  list(APPEND rigid_fuzz_targets obj)
else()
  message(STATUS "rigid fuzz: tiny_obj_loader.h not found, no OBJ fuzzer")
endif()

foreach(target IN LISTS rigid_fuzz_targets)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE rigid_fuzz_harness)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Pulled into another build (tests/stress does, with clang): tell it which programs there are.
get_directory_property(rigid_fuzz_parent PARENT_DIRECTORY)
if(rigid_fuzz_parent)
  set(rigid_fuzz_targets ${rigid_fuzz_targets} PARENT_SCOPE)
endif()
