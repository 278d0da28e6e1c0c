# The project's own programs (tests, examples) share the Worlds they build: a header declares
# each `extern template class rigid::World<...>;` and a static library instantiates them once,
# instead of every program instantiating the step at -O3 (docs/build_time.md).
#
# rigid_add_world_instances(<target> HEADER <header> INCLUDE <dir> LINK <library> WORLDS <arguments>...)
#   <target>    the static library, one translation unit a World so that they compile in parallel
#   <header>    the header of the extern template declarations, found under <dir> (the
#               library's PUBLIC include directory, so its programs find it too)
#   <library>   what the Worlds need (rigid::core, or rigid::collision for FclDetector)
#   <arguments> each World's template arguments, e.g. "double" or
#               "double, rigid::ExactFreeKick, rigid::FclDetector<double>"
function(rigid_add_world_instances target)
  cmake_parse_arguments(ARG "" "HEADER;INCLUDE;LINK" "WORLDS" ${ARGN})
  set(RIGID_WORLDS_HEADER ${ARG_HEADER})
  set(RIGID_WORLDS_TARGET ${target})
  set(sources)
  set(n 0)
  foreach(arguments IN LISTS ARG_WORLDS)
    set(RIGID_WORLD_ARGUMENTS "${arguments}")
    set(source ${CMAKE_CURRENT_BINARY_DIR}/${target}_${n}.cpp)
    configure_file(${PROJECT_SOURCE_DIR}/cmake/world_instance.cpp.in ${source} @ONLY)
    list(APPEND sources ${source})
    math(EXPR n "${n} + 1")
  endforeach()
  add_library(${target} STATIC ${sources})
  target_link_libraries(${target} PUBLIC ${ARG_LINK} PRIVATE rigid_warnings)
  target_include_directories(${target} PUBLIC ${ARG_INCLUDE})
endfunction()

# rigid_link_world_instances(<program> <core target> <collision target> <libraries>...): links
# the core Worlds, and the collision ones when the program has the detector among <libraries>
# (a core-only program must link nothing of FCL).
function(rigid_link_world_instances program core collision)
  target_link_libraries(${program} PRIVATE ${core})
  foreach(library IN ITEMS rigid::collision rigid::rigid rigid_scenes)
    if(TARGET ${collision} AND library IN_LIST ARGN)
      target_link_libraries(${program} PRIVATE ${collision})
      return()
    endif()
  endforeach()
endfunction()

# rigid_use_world_instances(<program> <header> <core target> <collision target> <libraries>...):
# puts <header>, the Worlds' `extern template` declarations, in front of each of the program's
# files (-include) and links their instances as rigid_link_world_instances does.
function(rigid_use_world_instances program header core collision)
  target_compile_options(${program} PRIVATE -include ${header})
  rigid_link_world_instances(${program} ${core} ${collision} ${ARGN})
endfunction()
