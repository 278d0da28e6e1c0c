# README.md's C++ blocks, compiled and run, so that the README cannot go stale: each block is a
# program (extract_blocks.cmake states the convention), rebuilt when README.md changes.
# RIGID_BUILD_README_TESTS=OFF leaves them out (the debug-sanitize preset: what they run is
# library code the unit tests already run under the sanitizers).
if(NOT RIGID_BUILD_README_TESTS)
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/extract_blocks.cmake)
set(readme ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})
set(blocks_dir ${CMAKE_CURRENT_BINARY_DIR}/blocks)
rigid_readme_blocks(${readme} ${blocks_dir})

foreach(block IN LISTS RIGID_README_BLOCKS)
  string(REPLACE ":" ";" fields "${block}")
  list(GET fields 0 n)
  list(GET fields 1 line)
  list(GET fields 2 needs)
  set(test "readme: C++ block ${n} (README.md line ${line}) compiles and runs")
  if(needs STREQUAL "rigid" AND NOT TARGET rigid::collision)
    add_test(NAME "${test}" COMMAND ${CMAKE_COMMAND} -E echo "needs rigid::collision (FCL, libccd): skipped")
    set_tests_properties("${test}" PROPERTIES LABELS readme SKIP_REGULAR_EXPRESSION "skipped")
    continue()
  endif()
  add_executable(readme_block_${n} ${blocks_dir}/block_${n}.cpp)
  target_link_libraries(readme_block_${n} PRIVATE rigid::${needs} rigid_warnings)
  # The blocks run tiny scenes: -O1 compiles them in a fraction of -O3's time (after the
  # configuration's flags, so it wins), and they still run in milliseconds.
  target_compile_options(readme_block_${n} PRIVATE $<$<CONFIG:Release>:-O1>)
  # The suite's World instances spare a block the step's instantiation, most of its compile
  # time (the 10 blocks took 456 s of CPU in a Release build, 150 s so): support/worlds.hpp, its
  # explicit instantiation declarations, is put in front of the block. Only in front of a block
  # whose own includes already bring in all that header includes (rigid/rigid.hpp; for a
  # core block, world/world.hpp), so that a block missing an include still fails here. The
  # block's text is compiled as written; programs that instantiate their worlds themselves are
  # the package tests' (tests/package).
  file(READ ${blocks_dir}/block_${n}.cpp block_text)
  string(FIND "${block_text}" "#include <rigid/rigid.hpp>" umbrella)
  string(FIND "${block_text}" "#include <rigid/world/world.hpp>" core_world)
  if(umbrella GREATER -1 OR (needs STREQUAL "core" AND core_world GREATER -1))
    rigid_use_world_instances(readme_block_${n} ${PROJECT_SOURCE_DIR}/tests/support/worlds.hpp rigid_test_worlds_core
                              rigid_test_worlds_collision rigid::${needs})
  endif()
  add_test(NAME "${test}" COMMAND readme_block_${n})
  set_tests_properties("${test}" PROPERTIES LABELS readme)
endforeach()

add_test(NAME "readme: the blocks built are README.md's as it is now"
         COMMAND ${CMAKE_COMMAND} -DREADME=${readme} -DBUILT=${blocks_dir}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/blocks-now -P ${CMAKE_CURRENT_SOURCE_DIR}/extract_blocks.cmake)
set_tests_properties("readme: the blocks built are README.md's as it is now" PROPERTIES LABELS readme)
