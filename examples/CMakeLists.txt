find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Each example program lives in its own folder with its own build rules.
file(GLOB example_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT example_lists)
foreach(example_list IN LISTS example_lists)
  get_filename_component(example_dir ${example_list} DIRECTORY)
  add_subdirectory(${example_dir})
endforeach()
