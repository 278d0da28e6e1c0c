rigid_add_test(NAME core_math SOURCES test_math.cpp LIBRARIES rigid::core)
