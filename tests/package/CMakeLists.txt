# rigid as another project sees it: installed and found with find_package(rigid CONFIG), with
# each component alone and all together; pulled in with add_subdirectory; through pkg-config;
# and what a consumer is told when a component it asks for cannot be had. Each test configures,
# builds and runs a tiny consumer (consumer/, driven by run_consumer.cmake).
set(work_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer-runs)
set(prefix ${work_dir}/prefix)
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set(common -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER})

# The components this build has (core, and the modules whose dependencies were found).
set(components ${RIGID_BUILT_COMPONENTS})
string(REPLACE ";" "," all_components "${components}")

add_test(NAME "package: install into a prefix"
         COMMAND ${CMAKE_COMMAND} -DMODE=install -DRIGID_BINARY_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${prefix} -P ${driver})
set_tests_properties("package: install into a prefix" PROPERTIES LABELS package FIXTURES_SETUP rigid_prefix)

# rigid_consumer_test(<name> MODE find_package|add_subdirectory [args for the driver...])
function(rigid_consumer_test name mode)
  string(MAKE_C_IDENTIFIER "${name}" dir)
  set(test "package: ${name}")
  add_test(NAME "${test}"
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DWORK_DIR=${work_dir}/${dir} ${common}
                   -DPREFIX=${prefix} -DRIGID_SOURCE_DIR=${PROJECT_SOURCE_DIR} ${ARGN} -P ${driver})
  set_tests_properties("${test}" PROPERTIES LABELS package)
  if(mode STREQUAL "find_package")
    set_tests_properties("${test}" PROPERTIES FIXTURES_REQUIRED rigid_prefix)
  endif()
endfunction()

# The consumers are built without the sanitizers, so a sanitizer build (CI's second stage, the
# one close to its time budget) runs only the core pair and the configure-only tests below.
set(full_matrix ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(full_matrix OFF)
  set(components core)
endif()
foreach(component IN LISTS components)
  rigid_consumer_test("find_package(rigid COMPONENTS ${component}) from the prefix" find_package -DCOMPONENTS=${component})
  rigid_consumer_test("add_subdirectory(rigid), rigid::${component}" add_subdirectory -DCOMPONENTS=${component})
endforeach()
if(full_matrix)
  # The World programs are the slow compiles (~25 s each at -O3): rigid::rigid's
  # (<rigid/rigid.hpp>) once from the prefix and once by hand below, parallel's (a World on
  # TbbExecutor) only in its own pair above. The tests of every component together find and
  # check rigid::parallel (and link it through rigid::rigid) without building its program again.
  set(skip_parallel "")
  if("parallel" IN_LIST components)
    set(skip_parallel -DEXTRA_ARGS=-DSKIP_PROGRAMS=parallel)
  endif()
  rigid_consumer_test("find_package(rigid COMPONENTS ${all_components}) and rigid::rigid from the prefix" find_package
                      -DCOMPONENTS=${all_components} -DALL=ON ${skip_parallel})
  rigid_consumer_test("add_subdirectory(rigid), every component" add_subdirectory -DCOMPONENTS=${all_components}
                      ${skip_parallel})
  rigid_consumer_test("find_package(rigid) with no components" find_package ${skip_parallel})
endif()

# What a consumer is told. A made-up name is unknown; a dependency hidden from the consumer
# (CMAKE_DISABLE_FIND_PACKAGE_<dep>) is missing there; a component this build lacks (parallel
# without oneTBB) is missing from the installation.
rigid_consumer_test("find_package(rigid COMPONENTS nonsense) names the known components" find_package
                    -DCOMPONENTS=nonsense "-DEXPECT_FAILURE=there is no component nonsense \\(rigid's components: core, collision, io, parallel\\)")
if("parallel" IN_LIST RIGID_BUILT_COMPONENTS)
  rigid_consumer_test("find_package(rigid COMPONENTS parallel) without TBB names libtbb-dev" find_package
                      -DCOMPONENTS=parallel -DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_TBB=ON
                      "-DEXPECT_FAILURE=component parallel needs TBB, which was not found: install the Debian package libtbb-dev")
  set(hide_tbb "-DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_TBB=ON,-DEXPECT_MISSING=parallel")
else()
  rigid_consumer_test("find_package(rigid COMPONENTS parallel) from a build without oneTBB names libtbb-dev" find_package
                      -DCOMPONENTS=parallel "-DEXPECT_FAILURE=built without its parallel component: it needs Intel oneTBB \\(Debian: libtbb-dev\\)")
  set(hide_tbb "-DEXTRA_ARGS=-DEXPECT_MISSING=parallel")
endif()
if(full_matrix)
  # Configures and builds the core program only: parallel is hidden (or not built) and must
  # come back not found without failing the search.
  rigid_consumer_test("find_package(rigid OPTIONAL_COMPONENTS parallel) still finds core" find_package
                      -DCOMPONENTS=core -DOPTIONAL_COMPONENTS=parallel ${hide_tbb})
endif()
if("collision" IN_LIST RIGID_BUILT_COMPONENTS)
  rigid_consumer_test("find_package(rigid COMPONENTS collision) without FCL names libfcl-dev" find_package
                      -DCOMPONENTS=collision -DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_fcl=ON
                      "-DEXPECT_FAILURE=component collision needs fcl, which was not found: install the Debian package libfcl-dev")
  if(full_matrix)
    rigid_consumer_test("find_package(rigid OPTIONAL_COMPONENTS collision) without FCL builds core" find_package
                        -DCOMPONENTS=core -DOPTIONAL_COMPONENTS=collision -DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_fcl=ON)
  endif()
endif()
if("collision" IN_LIST RIGID_BUILT_COMPONENTS AND TARGET Qhull::qhull_r)
  rigid_consumer_test("find_package(rigid COMPONENTS collision) without Qhull names libqhull-dev" find_package
                      -DCOMPONENTS=collision -DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_Qhull=ON
                      "-DEXPECT_FAILURE=component collision needs Qhull, which was not found: install the Debian package libqhull-dev")
endif()
if("io" IN_LIST RIGID_BUILT_COMPONENTS)
  rigid_consumer_test("find_package(rigid COMPONENTS io) without tinyobjloader names libtinyobjloader-dev" find_package
                      -DCOMPONENTS=io -DEXTRA_ARGS=-DCMAKE_DISABLE_FIND_PACKAGE_tinyobjloader=ON
                      "-DEXPECT_FAILURE=component io needs tinyobjloader, which was not found: install the Debian package libtinyobjloader-dev")
endif()
# Each consumer builds in a directory of its own, so they run side by side with the rest of
# the suite (no test times itself: speed is measured by the benchmarks). Run one at a time they
# took three of the Release run's four and a half minutes.

# pkg-config: rigid.pc from the prefix gives the flags of a core program compiled by hand.
add_test(NAME "package: pkg-config --cflags rigid compiles a core program"
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${prefix} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp -DWORK_DIR=${work_dir}/pkg_config
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pkg_config.cmake)
set_tests_properties("package: pkg-config --cflags rigid compiles a core program" PROPERTIES
                     LABELS package FIXTURES_REQUIRED rigid_prefix SKIP_REGULAR_EXPRESSION "pkg-config not found")

# include/rigid/version.hpp against project(VERSION).
add_test(NAME "package: rigid/version.hpp matches the CMake project version"
         COMMAND ${CMAKE_COMMAND} -DHEADER=${PROJECT_SOURCE_DIR}/include/rigid/version.hpp
                 -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
set_tests_properties("package: rigid/version.hpp matches the CMake project version" PROPERTIES LABELS package)

# The umbrella header as someone without CMake uses it: -I include, Eigen's and FCL's include
# directories, libfcl and libccd on the command line, no -D; rigid::CollisionWorld must be there.
if(TARGET rigid::collision AND full_matrix)
  set(by_hand_includes "")
  set(by_hand_libraries "")
  if(TARGET Qhull::qhull_r)  # convex hulls (collision/convex_hull.hpp)
    set(by_hand_includes "|$<JOIN:$<TARGET_PROPERTY:Qhull::qhull_r,INTERFACE_INCLUDE_DIRECTORIES>,|>")
    set(by_hand_libraries "|$<TARGET_FILE:Qhull::qhull_r>")
  endif()
  set(test "package: rigid/rigid.hpp compiled by hand (-I only, no -D) steps a CollisionWorld")
  add_test(NAME "${test}"
           COMMAND ${CMAKE_COMMAND} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/rigid.cpp -DOUTPUT=${work_dir}/by_hand/consumer_rigid
                   "-DINCLUDE_DIRS=${PROJECT_SOURCE_DIR}/include|$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,|>|$<JOIN:$<TARGET_PROPERTY:fcl,INTERFACE_INCLUDE_DIRECTORIES>,|>|$<JOIN:$<TARGET_PROPERTY:ccd,INTERFACE_INCLUDE_DIRECTORIES>,|>${by_hand_includes}"
                   "-DLIBRARIES=$<TARGET_FILE:fcl>|$<TARGET_FILE:ccd>${by_hand_libraries}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_by_hand.cmake)
  set_tests_properties("${test}" PROPERTIES LABELS package)
endif()
