find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# The recording options' glTF writing (common/recording_options.cpp), compiled once for every
# example rather than in each: tinygltf's header and the writer cost ~10 s of compile a file.
add_library(rigid_examples_recording STATIC common/recording_options.cpp)
target_include_directories(rigid_examples_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigid_examples_recording PUBLIC CLI11::CLI11 PRIVATE rigid_warnings)
if(TARGET rigid::io)
  target_link_libraries(rigid_examples_recording PUBLIC rigid::io)
else()
  target_link_libraries(rigid_examples_recording PUBLIC rigid::core)
endif()

# The Worlds of common/worlds.hpp, instantiated once for every example.
rigid_add_world_instances(rigid_examples_worlds_core HEADER common/worlds.hpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR} LINK rigid::core WORLDS double)
if(TARGET rigid::collision)
  rigid_add_world_instances(rigid_examples_worlds_collision HEADER common/worlds.hpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR} LINK rigid::collision WORLDS
                            "double, rigid::ExactFreeKick, rigid::FclDetector<double>")
endif()

# rigid_add_example(NAME <name> LIBRARIES <targets...> [PARALLEL]): the program <name> from
# main.cpp in the calling folder, with examples/ on its include path (for examples/common/), the
# recording options (--gltf, --fps) and the project's warning flags. PARALLEL (a program with
# --threads): links rigid::parallel (rigid::TbbExecutor) and defines RIGID_EXAMPLES_HAVE_TBB=1
# when oneTBB was found, so that without it the program can refuse --threads above 1 and still
# run on one.
function(rigid_add_example)
  cmake_parse_arguments(ARG "PARALLEL" "NAME" "LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} main.cpp)
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES} rigid_examples_recording CLI11::CLI11
                        nlohmann_json::nlohmann_json rigid_warnings)
  rigid_link_world_instances(${ARG_NAME} rigid_examples_worlds_core rigid_examples_worlds_collision ${ARG_LIBRARIES})
  if(ARG_PARALLEL AND TARGET rigid::parallel)
    target_link_libraries(${ARG_NAME} PRIVATE rigid::parallel)
    target_compile_definitions(${ARG_NAME} PRIVATE RIGID_EXAMPLES_HAVE_TBB=1)
  endif()
endfunction()

# Each example program lives in its own folder with its own build rules.
file(GLOB example_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT example_lists)
foreach(example_list IN LISTS example_lists)
  get_filename_component(example_dir ${example_list} DIRECTORY)
  add_subdirectory(${example_dir})
endforeach()
