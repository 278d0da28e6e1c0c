# Recording (issue 9): --gltf, --csv and --fps must not change what an example measures, and
# bad recording arguments are refused before the run. The same checks as the plain runs in
# world.cmake and spin.cmake, with recording on: the physics is recorded, not disturbed.
if(NOT TARGET rigid::collision OR NOT TARGET rigid_scenes OR NOT RIGID_HAVE_GLTF)
  return()
endif()
set(record_dir ${CMAKE_CURRENT_BINARY_DIR}/recording)
file(MAKE_DIRECTORY ${record_dir})
rigid_add_example_test(NAME "example: bounce with --gltf and --csv still gives e^(2k) H"
  COMMAND $<TARGET_FILE:bounce> --radius 0.1 --height 1 --restitution 0.5 --toi exact --json
          --gltf ${record_dir}/bounce.glb --fps 30 --csv ${record_dir}/bounce.csv
  CHECKS apex_heights[0] GREATER 0.24999999975 apex_heights[0] LESS 0.25000000025
         apex_heights[1] GREATER 0.0624999999375 apex_heights[1] LESS 0.0625000000625
         impact_times[0] GREATER 0.4515236409 impact_times[0] LESS 0.4515236411 wall_seconds GREATER 0)
rigid_add_example_test(NAME "example: stack of 10 with --gltf and --csv still stands"
  COMMAND $<TARGET_FILE:stack> --boxes 10 --time 2 --json --gltf ${record_dir}/stack.glb --csv ${record_dir}/stack.csv
  CHECKS top_drift_xy LESS 1e-6 top_drift_z GREATER -1e-4 max_penetration LESS 1e-4)
rigid_add_example_test(NAME "example: spin with --gltf still conserves energy and L"
  COMMAND $<TARGET_FILE:spin> --box 1,2,3 --omega 0.1,10,0.1 --dt 1e-3 --time 1 --integrator rk4 --json
          --gltf ${record_dir}/spin.glb --fps 24
  CHECKS steps EQUAL 1000 energy_rel_drift LESS 1e-8 momentum_rel_drift EQUAL 0)
rigid_add_example_rejects(NAME "example: bounce rejects a zero frame rate"
  COMMAND $<TARGET_FILE:bounce> --radius 0.1 --height 1 --restitution 0.5 --gltf ${record_dir}/x.glb --fps 0)
rigid_add_example_rejects(NAME "example: stack rejects --fps without --gltf"
  COMMAND $<TARGET_FILE:stack> --boxes 2 --fps 30)
rigid_add_example_rejects(NAME "example: cradle refuses a --gltf file it cannot write"
  COMMAND $<TARGET_FILE:cradle> --balls 3 --gltf ${record_dir}/no-such-directory/cradle.glb)
rigid_add_example_rejects(NAME "example: inertia refuses a --gltf file it cannot write"
  COMMAND $<TARGET_FILE:inertia> ${PROJECT_SOURCE_DIR}/tests/mesh/data/box_1x2x4.obj
          --gltf ${record_dir}/no-such-directory/inertia.glb)
