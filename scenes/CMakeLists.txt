# Scenes shared by the examples, tests and benchmarks (header-only, namespace rigid::scenes):
# each scene is defined once here. Include as "scenes/<name>.hpp".
add_library(rigid_scenes INTERFACE)
target_include_directories(rigid_scenes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rigid_scenes INTERFACE rigid::rigid)
