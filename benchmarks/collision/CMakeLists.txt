if(NOT TARGET rigid::collision)
  return()
endif()
rigid_add_benchmark(NAME collision_bench SOURCES bench_collision.cpp LIBRARIES rigid::collision
                    SMOKE_FILTER "narrow/(sphere-sphere|box-ground|box-box)$|broad_narrow/100/")
