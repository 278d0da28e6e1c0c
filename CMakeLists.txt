cmake_minimum_required(VERSION 3.25)
project(rigid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 rigid body dynamics")

# Tests, examples and benchmarks are for people working on rigid itself; a project that
# pulls rigid in with add_subdirectory gets only the targets.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" RIGID_IS_TOP_LEVEL)
option(RIGID_BUILD_TESTS "Build the Catch2 test suite" ${RIGID_IS_TOP_LEVEL})
option(RIGID_BUILD_EXAMPLES "Build the example programs" ${RIGID_IS_TOP_LEVEL})
option(RIGID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${RIGID_IS_TOP_LEVEL})
option(RIGID_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in rigid's own programs" OFF)
option(RIGID_INSTALL "Generate the install and export rules" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# rigid::core: everything that needs only Eigen.
add_library(rigid_core INTERFACE)
add_library(rigid::core ALIAS rigid_core)
set_target_properties(rigid_core PROPERTIES EXPORT_NAME core)
target_compile_features(rigid_core INTERFACE cxx_std_20)
target_include_directories(rigid_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rigid_core INTERFACE Eigen3::Eigen)

# rigid::rigid: the all-in-one target. Optional modules join it in cmake/modules/*.cmake
# (one file a module, so that each module owns its own build rules).
add_library(rigid_rigid INTERFACE)
add_library(rigid::rigid ALIAS rigid_rigid)
set_target_properties(rigid_rigid PROPERTIES EXPORT_NAME rigid)
target_link_libraries(rigid_rigid INTERFACE rigid_core)

set(RIGID_EXPORTED_TARGETS rigid_core rigid_rigid)
set(RIGID_CONFIG_DEPENDENCIES "find_dependency(Eigen3 3.4 NO_MODULE)\n")
file(GLOB RIGID_MODULE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/modules/*.cmake)
list(SORT RIGID_MODULE_FILES)
foreach(module_file IN LISTS RIGID_MODULE_FILES)
  include(${module_file})
endforeach()

# Warning flags for rigid's own programs (never pushed onto consumers).
add_library(rigid_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rigid_warnings INTERFACE -Wall -Wextra -Wpedantic
    $<$<BOOL:${RIGID_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

if(RIGID_INSTALL)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS ${RIGID_EXPORTED_TARGETS} EXPORT rigidTargets)
  install(EXPORT rigidTargets NAMESPACE rigid::
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
  configure_package_config_file(cmake/rigidConfig.cmake.in
    ${PROJECT_BINARY_DIR}/rigidConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
  # Header-only and architecture-independent: the version file must not pin the pointer size.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/rigidConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/rigidConfig.cmake
                ${PROJECT_BINARY_DIR}/rigidConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
endif()

# Scenes shared by examples, tests and benchmarks (defined once; not part of the installed
# library): an INTERFACE target rigid_scenes when the folder has build rules.
if((RIGID_BUILD_TESTS OR RIGID_BUILD_EXAMPLES OR RIGID_BUILD_BENCHMARKS) AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_subdirectory(scenes)
endif()

if(RIGID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIGID_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RIGID_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
