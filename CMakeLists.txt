cmake_minimum_required(VERSION 3.25)
project(rigid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 rigid body dynamics")

# Tests, examples and benchmarks are for people working on rigid itself; a project that
# pulls rigid in with add_subdirectory gets only the targets.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" RIGID_IS_TOP_LEVEL)
option(RIGID_BUILD_TESTS "Build the Catch2 test suite" ${RIGID_IS_TOP_LEVEL})
option(RIGID_BUILD_EXAMPLES "Build the example programs" ${RIGID_IS_TOP_LEVEL})
option(RIGID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${RIGID_IS_TOP_LEVEL})
option(RIGID_BUILD_README_TESTS "Build README.md's C++ blocks as test programs (with the tests)" ON)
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
# Each module file is one package component, named by the file (collision.cmake: component
# `collision`, target rigid_collision). What a module appends to RIGID_EXPORTED_TARGETS and to
# RIGID_CONFIG_DEPENDENCIES while it is included becomes that component's own export set and
# dependency block in rigidConfig.cmake (cmake/rigidConfig.cmake.in), so that
# find_package(rigid COMPONENTS <c>) finds exactly what <c> needs. A new component is a new
# file here (and its name in the config template's table of known components).
set(RIGID_core_TARGETS rigid_core)
set(RIGID_BUILT_COMPONENTS core)
file(GLOB RIGID_MODULE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/modules/*.cmake)
list(SORT RIGID_MODULE_FILES)
foreach(module_file IN LISTS RIGID_MODULE_FILES)
  get_filename_component(rigid_component ${module_file} NAME_WE)
  set(rigid_targets_before ${RIGID_EXPORTED_TARGETS})
  set(rigid_dependencies_before "${RIGID_CONFIG_DEPENDENCIES}")
  include(${module_file})
  string(LENGTH "${rigid_dependencies_before}" rigid_length)
  string(SUBSTRING "${RIGID_CONFIG_DEPENDENCIES}" ${rigid_length} -1 rigid_added_dependencies)
  set(RIGID_CONFIG_DEPENDENCIES "${rigid_dependencies_before}")
  set(rigid_added_targets ${RIGID_EXPORTED_TARGETS})
  list(REMOVE_ITEM rigid_added_targets ${rigid_targets_before})
  if(rigid_added_targets)
    list(APPEND RIGID_BUILT_COMPONENTS ${rigid_component})
    set(RIGID_${rigid_component}_TARGETS ${rigid_added_targets})
    set(RIGID_${rigid_component}_DEPENDENCIES "${rigid_added_dependencies}")
  endif()
endforeach()

# Warning flags for rigid's own programs (never pushed onto consumers).
add_library(rigid_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rigid_warnings INTERFACE -Wall -Wextra -Wpedantic
    $<$<BOOL:${RIGID_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

if(RIGID_INSTALL)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # One export set a component (rigid-<component>-targets.cmake), loaded by the config only
  # when that component is asked for and its dependencies are found. rigid::rigid is not
  # exported: the config makes it from the components it found.
  set(RIGID_CONFIG_COMPONENTS "")
  foreach(component IN LISTS RIGID_BUILT_COMPONENTS)
    install(TARGETS ${RIGID_${component}_TARGETS} EXPORT rigid-${component}-targets)
    install(EXPORT rigid-${component}-targets NAMESPACE rigid::
            DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
    if(component STREQUAL "core")
      set(block "${RIGID_CONFIG_DEPENDENCIES}")
    else()
      set(block "${RIGID_${component}_DEPENDENCIES}")
    endif()
    # find_dependency() would stop the whole package at the first missing dependency (and
    # fail hard under REQUIRED, with the dependency's message): the config records it per
    # component instead and names the Debian package.
    string(REPLACE "find_dependency(" "_rigid_find_dependency(${component} " block "${block}")
    string(APPEND RIGID_CONFIG_COMPONENTS
           "list(APPEND _rigid_built_components ${component})\n"
           "macro(_rigid_find_dependencies_of_${component})\n${block}endmacro()\n")
  endforeach()
  configure_package_config_file(cmake/rigidConfig.cmake.in
    ${PROJECT_BINARY_DIR}/rigidConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
  # Header-only and architecture-independent: the version file must not pin the pointer size.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/rigidConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/rigidConfig.cmake
                ${PROJECT_BINARY_DIR}/rigidConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/rigid)
  # pkg-config (the core: Eigen only). Header-only, so architecture-independent: datadir. The
  # file finds its prefix from where it is installed (${pcfiledir}), so any --prefix works.
  file(RELATIVE_PATH RIGID_PC_PREFIX_FROM_PCFILEDIR ${CMAKE_INSTALL_FULL_DATADIR}/pkgconfig
       ${CMAKE_INSTALL_PREFIX})
  string(REGEX REPLACE "/$" "" RIGID_PC_PREFIX_FROM_PCFILEDIR "${RIGID_PC_PREFIX_FROM_PCFILEDIR}")
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(RIGID_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(RIGID_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file(cmake/rigid.pc.in ${PROJECT_BINARY_DIR}/rigid.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/rigid.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
endif()

# Scenes shared by examples, tests and benchmarks (defined once; not part of the installed
# library): an INTERFACE target rigid_scenes when the folder has build rules.
if((RIGID_BUILD_TESTS OR RIGID_BUILD_EXAMPLES OR RIGID_BUILD_BENCHMARKS) AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_subdirectory(scenes)
endif()

if(RIGID_BUILD_TESTS OR RIGID_BUILD_EXAMPLES)
  include(cmake/world_instances.cmake)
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
# The API reference (target docs, when doxygen is found), for rigid's own build only.
if(RIGID_IS_TOP_LEVEL)
  add_subdirectory(docs)
endif()
