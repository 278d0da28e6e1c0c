find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One compiled Catch2 main shared by every test program.
add_library(rigid_catch_main STATIC catch_main.cpp)
target_link_libraries(rigid_catch_main PUBLIC Catch2::Catch2)
target_compile_features(rigid_catch_main PUBLIC cxx_std_20)

# The Worlds of support/worlds.hpp, instantiated once for every test program.
rigid_add_world_instances(rigid_test_worlds_core HEADER worlds.hpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/support LINK rigid::core WORLDS float double "long double")
if(TARGET rigid::collision)
  rigid_add_world_instances(rigid_test_worlds_collision HEADER worlds.hpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/support LINK rigid::collision WORLDS
    "float, rigid::ExactFreeKick, rigid::FclDetector<float>"
    "double, rigid::ExactFreeKick, rigid::FclDetector<double>"
    "long double, rigid::ExactFreeKick, rigid::FclDetector<long double>")
endif()

# rigid_add_test(NAME <name> SOURCES <files...> LIBRARIES <targets...> [LABELS <labels...>])
# One test program; every TEST_CASE in it becomes its own ctest test.
function(rigid_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE rigid_catch_main rigid_warnings ${ARG_LIBRARIES})
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  rigid_link_world_instances(${ARG_NAME} rigid_test_worlds_core rigid_test_worlds_collision ${ARG_LIBRARIES})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  # catch_discover_tests hands PROPERTIES to set_tests_properties unquoted, so a second label
  # would be read as a property name: refused here rather than silently dropped.
  list(LENGTH labels label_count)
  if(label_count GREATER 1)
    message(FATAL_ERROR "rigid_add_test(${ARG_NAME}): one label per test program, got '${labels}'")
  endif()
  # Each ctest test runs its program with the test case's name as the filter. Catch2 (2.13)
  # exits 0 when a filter matches nothing, and its discovery splits a name at every ';' (a CMake
  # list), so a name with a ';' became two tests that ran nothing and passed. -w NoTests makes a
  # filter that matches nothing fail.
  catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "${labels}")
endfunction()

# Each area keeps its tests, and their build rules, in its own folder.
file(GLOB area_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT area_lists)
foreach(area_list IN LISTS area_lists)
  get_filename_component(area_dir ${area_list} DIRECTORY)
  add_subdirectory(${area_dir})
endforeach()
