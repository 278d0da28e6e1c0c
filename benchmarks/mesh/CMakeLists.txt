rigid_add_benchmark(NAME bench_mesh_mass SOURCES bench_mesh_mass.cpp LIBRARIES rigid::core
                    SMOKE_FILTER "/48$")

# Not a timed benchmark: prints the convergence table of the tessellated solids.
add_executable(mesh_convergence mesh_convergence.cpp)
target_link_libraries(mesh_convergence PRIVATE rigid::core rigid_warnings)
