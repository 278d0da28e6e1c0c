# ns per step of one free body in double: the exact and splitting integrators of issue 8
# beside the classical RK4.
rigid_add_benchmark(NAME bench_exact_integrators SOURCES bench_exact.cpp LIBRARIES rigid::core
                    SMOKE_FILTER ".")
