rigid_add_test(NAME core_math SOURCES test_math.cpp LIBRARIES rigid::core)
rigid_add_test(NAME core_body SOURCES test_body.cpp LIBRARIES rigid::core)
rigid_add_test(NAME core_integrators SOURCES test_integrators.cpp LIBRARIES rigid::core)
rigid_add_test(NAME core_free_body SOURCES test_free_body.cpp LIBRARIES rigid::core)
rigid_add_test(NAME core_bad_input SOURCES test_bad_input.cpp LIBRARIES rigid::core)
rigid_add_test(NAME core_allocation
  SOURCES test_no_allocation.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/allocation_counter.cpp
  LIBRARIES rigid::core)
target_include_directories(core_allocation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
