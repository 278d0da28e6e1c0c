# World examples (issue 5). Expected values:
# - bounce from 1 m, e = 0.5, dt = 1/240, exact collision times with rk4 (exact for the
#   ballistic quadratic): apexes 0.25, 0.0625, 0.015625 m to 1e-9 relative, first impact at
#   sqrt(2/9.81) = 0.45152364098573 s;
# - without exact times (semi-implicit Euler) the first apex is within 2 v dt = 0.037 m;
# - stack of 10 for 10 s at 1/60: drift < 1e-6 m sideways, < 1e-4 m down;
# - cradle of 5 with e = 1: the last ball leaves at the first one's speed, the others rest;
# - incline: 30 degrees, mu = 0.5 slides at 9.81 (sin 30 - 0.5 cos 30) = 0.657145 m/s^2 (1 %);
#   20 degrees, mu = 0.5 (tan = 0.36 < 0.5) holds.
if(NOT TARGET rigid::collision OR NOT TARGET rigid_scenes)
  return()
endif()
set(bounce $<TARGET_FILE:bounce>)
rigid_add_example_test(NAME "example: bounce exact collision times give e^(2k) H"
  COMMAND ${bounce} --radius 0.1 --height 1 --restitution 0.5 --toi exact --json
  CHECKS apex_heights[0] GREATER 0.24999999975 apex_heights[0] LESS 0.25000000025
         apex_heights[1] GREATER 0.0624999999375 apex_heights[1] LESS 0.0625000000625
         apex_heights[2] GREATER 0.015624999984375 apex_heights[2] LESS 0.015625000015625
         impact_times[0] GREATER 0.4515236409 impact_times[0] LESS 0.4515236411
         max_penetration LESS 1e-4 wall_seconds GREATER 0 state_hash EXISTS 0)
rigid_add_example_test(NAME "example: bounce without exact times stays within 2 v dt"
  COMMAND ${bounce} --radius 0.1 --height 1 --restitution 0.5 --toi none --integrator semi-implicit-euler --json
  CHECKS apex_heights[0] GREATER 0.213 apex_heights[0] LESS 0.287 max_penetration LESS 0.02)
rigid_add_example_rejects(NAME "example: bounce rejects a negative radius"
  COMMAND ${bounce} --radius -1 --height 1 --restitution 0.5)
rigid_add_example_rejects(NAME "example: bounce rejects restitution above 1"
  COMMAND ${bounce} --radius 0.1 --height 1 --restitution 1.5)
rigid_add_example_rejects(NAME "example: bounce rejects an unknown toi mode"
  COMMAND ${bounce} --radius 0.1 --height 1 --restitution 0.5 --toi sometimes)

set(stack $<TARGET_FILE:stack>)
rigid_add_example_test(NAME "example: stack of 10 stands"
  COMMAND ${stack} --boxes 10 --json
  CHECKS top_drift_xy LESS 1e-6 top_drift_z GREATER -1e-4 max_penetration LESS 1e-4 ms_per_step GREATER 0 stood EXISTS 0
         state_hash EXISTS 0)
rigid_add_example_rejects(NAME "example: stack needs a box count" COMMAND ${stack} --size 1)
rigid_add_example_rejects(NAME "example: stack rejects zero boxes" COMMAND ${stack} --boxes 0)

set(cradle $<TARGET_FILE:cradle>)
rigid_add_example_test(NAME "example: cradle passes the speed to the last ball"
  COMMAND ${cradle} --balls 5 --speed 2 --json
  CHECKS final_velocities[4] GREATER 1.999999999 final_velocities[4] LESS 2.000000001
         final_velocities[0] LESS 1e-9 final_velocities[0] GREATER -1e-9
         final_velocities[3] LESS 1e-9 final_velocities[3] GREATER -1e-9)
rigid_add_example_rejects(NAME "example: cradle rejects one ball" COMMAND ${cradle} --balls 1)

set(incline $<TARGET_FILE:incline>)
rigid_add_example_test(NAME "example: incline slides at g (sin - mu cos)"
  COMMAND ${incline} --angle 30 --friction 0.5 --json
  CHECKS acceleration GREATER 0.650573 acceleration LESS 0.663717 displacement GREATER 1e-3 sliding EXISTS 0)
rigid_add_example_test(NAME "example: incline holds when tan < mu"
  COMMAND ${incline} --angle 20 --friction 0.5 --json
  CHECKS acceleration LESS 1e-9 acceleration GREATER -1e-9 displacement LESS 1e-5 sliding EXISTS 0)
rigid_add_example_rejects(NAME "example: incline rejects negative friction"
  COMMAND ${incline} --angle 30 --friction -0.5)

set(pile $<TARGET_FILE:pile>)
rigid_add_example_test(NAME "example: pile of 3x3x3 boxes comes to rest"
  COMMAND ${pile} --shape box --grid 3 --steps 1200 --json
  CHECKS bodies_moving_end EQUAL 0 max_penetration LESS 5e-4 ms_per_step GREATER 0 contacts_end GREATER 0 wall_seconds GREATER 0)
rigid_add_example_test(NAME "example: pile of 3x3x3 boxes falls asleep"
  COMMAND ${pile} --shape box --grid 3 --steps 1200 --json
  CHECKS bodies_asleep_end EQUAL 27 ms_per_step_end GREATER 0 state_hash EXISTS 0)
rigid_add_example_test(NAME "example: pile --sleep off: every body awake, still at rest"
  COMMAND ${pile} --shape box --grid 3 --steps 1200 --sleep off --json
  CHECKS bodies_asleep_end EQUAL 0 bodies_moving_end EQUAL 0 max_penetration LESS 5e-4 ms_per_step_end GREATER 0)
# --stage-times: the stages' laps lie inside the step's own timing, so their sum is below it, and
# they cover most of it (the rest is the step's input check and state copy); the contact stages
# of a resting pile take time.
rigid_add_example_test(NAME "example: pile --stage-times: the stages account for the step"
  COMMAND ${pile} --shape box --grid 3 --steps 600 --sleep off --stage-times --json
  CHECKS stage_share_of_step_end LESS 1 stage_share_of_step_end GREATER 0.5 stage_ms_end.velocities GREATER 0
         stage_ms_end.contacts GREATER 0 stage_ms_end.continuous EXISTS 0 stage_ms_end.diagnostics EXISTS 0)
rigid_add_example_rejects(NAME "example: pile rejects an unknown shape" COMMAND ${pile} --shape cone)
rigid_add_example_rejects(NAME "example: pile rejects an unknown sleep mode" COMMAND ${pile} --shape box --sleep maybe)

# The same run twice gives the same state_hash (16 hex digits): the examples' determinism key.
foreach(program IN ITEMS pile stack bounce)
  if(program STREQUAL "pile")
    set(args --shape box --grid 3 --steps 300 --json)
  elseif(program STREQUAL "stack")
    set(args --boxes 3 --time 2 --json)
  else()
    set(args --radius 0.1 --height 1 --restitution 0.5 --json)
  endif()
  add_test(NAME "example: ${program} gives the same state_hash twice"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${program}>;${args}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/same_hash_twice.cmake)
  set_tests_properties("example: ${program} gives the same state_hash twice" PROPERTIES LABELS example)
endforeach()
