# The AABB tree needs only Eigen (it is compared with the world's sweep and prune, also Eigen only).
rigid_add_benchmark(NAME bench_aabb_tree SOURCES bench_aabb_tree.cpp LIBRARIES rigid::core
                    SMOKE_FILTER "pile_(tree|sap)/10/|_tree$")
if(NOT TARGET rigid::collision)
  return()
endif()
rigid_add_benchmark(NAME collision_bench SOURCES bench_collision.cpp LIBRARIES rigid::collision
                    SMOKE_FILTER "narrow/(sphere-sphere|box-ground|box-box)$|broad_narrow/100/")
# Box-box manifolds: the closed form against the FCL + clipping path it replaced, same poses.
rigid_add_benchmark(NAME bench_box_box SOURCES bench_box_box.cpp LIBRARIES rigid::collision
                    SMOKE_FILTER "box_box/resting/")
