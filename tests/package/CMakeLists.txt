# rigid as another project sees it: installed and found with find_package(rigid CONFIG), and
# pulled in with add_subdirectory. Each test configures, builds and runs a tiny consumer.
set(work_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer-runs)
add_test(NAME "package: find_package(rigid) from an installed prefix"
         COMMAND ${CMAKE_COMMAND} -DMODE=find_package -DRIGID_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DRIGID_BINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${work_dir}/installed
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME "package: add_subdirectory(rigid)"
         COMMAND ${CMAKE_COMMAND} -DMODE=add_subdirectory -DRIGID_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DRIGID_BINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${work_dir}/subdirectory
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties("package: find_package(rigid) from an installed prefix" "package: add_subdirectory(rigid)"
                     PROPERTIES LABELS package RUN_SERIAL TRUE)
