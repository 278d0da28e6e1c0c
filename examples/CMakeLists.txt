find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# rigid_add_example(NAME <name> LIBRARIES <targets...>): the program <name> from main.cpp in
# the calling folder, with examples/ on its include path (for examples/common/) and the
# project's warning flags.
function(rigid_add_example)
  cmake_parse_arguments(ARG "" "NAME" "LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} main.cpp)
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES} CLI11::CLI11 nlohmann_json::nlohmann_json rigid_warnings)
endfunction()

# Each example program lives in its own folder with its own build rules.
file(GLOB example_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT example_lists)
foreach(example_list IN LISTS example_lists)
  get_filename_component(example_dir ${example_list} DIRECTORY)
  add_subdirectory(${example_dir})
endforeach()
