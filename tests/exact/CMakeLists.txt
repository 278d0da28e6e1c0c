# Exact and structure-preserving rotation integrators (issue 8): the elliptic functions, the
# closed-form torque-free motion they build, and the integrators built on it.
rigid_add_test(NAME exact_elliptic SOURCES test_elliptic.cpp LIBRARIES rigid::core)
rigid_add_test(NAME exact_torque_free SOURCES test_torque_free.cpp LIBRARIES rigid::core)
rigid_add_test(NAME exact_free_integrators SOURCES test_exact_free.cpp LIBRARIES rigid::core)
rigid_add_test(NAME exact_splitting SOURCES test_splitting.cpp LIBRARIES rigid::core)
