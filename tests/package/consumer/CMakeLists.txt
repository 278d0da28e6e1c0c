cmake_minimum_required(VERSION 3.25)
project(rigid_consumer LANGUAGES CXX)

if(RIGID_SOURCE_DIR)
  add_subdirectory(${RIGID_SOURCE_DIR} rigid)
  # Pulled in as a subproject, rigid must not build its own tests, examples or benchmarks.
  if(TARGET rigid_catch_main OR TARGET spin)
    message(FATAL_ERROR "rigid built its own tests or examples as a subproject")
  endif()
else()
  find_package(rigid 0.1 CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rigid::core)
