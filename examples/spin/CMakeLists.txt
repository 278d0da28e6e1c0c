add_executable(spin main.cpp)
target_include_directories(spin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(spin PRIVATE rigid::core CLI11::CLI11 nlohmann_json::nlohmann_json rigid_warnings)
