# Contact solver unit tests: SolverBody and ContactConstraint values built by hand, no World and
# no FCL, so they need rigid::core alone (response/contact_solver.hpp speaks Eigen only).
rigid_add_test(NAME response_contact_solver SOURCES test_contact_solver.cpp LIBRARIES rigid::core)
