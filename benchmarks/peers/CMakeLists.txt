# The same scenes in Bullet, ODE and MuJoCo (RIGID_BENCH_PEERS, off by default), and in Jolt
# (RIGID_BENCH_JOLT as well). One shared driver (scenes, measurements, command line; compiled
# once) and one small file per engine.
# Packages: libbullet-dev (its float64 build is used), libode-dev, libmujoco-dev.
if(NOT RIGID_BENCH_PEERS)
  return()
endif()
if(NOT TARGET rigid_scenes OR NOT TARGET rigid::collision)
  message(FATAL_ERROR "RIGID_BENCH_PEERS needs the collision module (FCL) and scenes/")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# Not find_package(mujoco): Debian's mujocoConfig.cmake (2.2.2-3) names /usr/include/libqhull_r/
# as an include directory, which only libqhull-dev creates; the headers and library suffice.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(rigid_peer_mujoco_lib INTERFACE)
target_include_directories(rigid_peer_mujoco_lib SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(rigid_peer_mujoco_lib INTERFACE ${MUJOCO_LIBRARY})
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(rigid_peer_driver STATIC peer_driver.cpp)
target_include_directories(rigid_peer_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
# GCC 12 reports std::variant's index as "maybe uninitialized" when the recorder copies a
# BodyDesc whose optional<Shape> was just assigned (a false positive of its inliner, the shape
# is always engaged and constructed); only this file copies BodyDesc values around.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(rigid_peer_driver PRIVATE -Wno-maybe-uninitialized)
endif()
target_link_libraries(rigid_peer_driver PUBLIC rigid_scenes rigid_warnings PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

function(rigid_add_peer NAME SOURCE)
  add_executable(${NAME} ${SOURCE})
  target_link_libraries(${NAME} PRIVATE rigid_peer_driver ${ARGN})
endfunction()
rigid_add_peer(peer_bullet bullet_engine.cpp PkgConfig::BULLET64)
rigid_add_peer(peer_ode ode_engine.cpp PkgConfig::ODE)
rigid_add_peer(peer_mujoco mujoco_engine.cpp rigid_peer_mujoco_lib)
if(RIGID_BENCH_JOLT)
  find_package(Jolt CONFIG REQUIRED)
  rigid_add_peer(peer_jolt jolt_engine.cpp Jolt::Jolt)
endif()
