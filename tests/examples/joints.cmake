# Jointed examples (issue 19). Expected values: the pendulum's targets, L = 1 m, h = 1/240,
# 100 s: period within 1e-4 of the closed form (4 sqrt(I / (m g L)) K), energy within 1e-3, the
# joint within 1e-6 m (measured -2.4e-5 / -2.0e-5, 6.4e-5 / 8.5e-5, 1e-12 m at 90 / 170
# degrees); the chain of 20 links of 0.1 m at h = 1/60 for 10 s: joints within 1e-4 m, and
# within 1e-3 m with a 10 kg end mass (measured 1e-12 m).
# (examples/ is added after tests/: the programs are named by generator expressions, resolved
# once every target exists.)
if(NOT TARGET rigid_scenes)
  return()
endif()
set(pendulum $<TARGET_FILE:pendulum>)
set(chain $<TARGET_FILE:chain>)
foreach(joint hinge ball distance)
  foreach(amplitude 90 170)
    rigid_add_example_test(NAME "example: pendulum on a ${joint} joint at ${amplitude} degrees keeps its period"
      COMMAND ${pendulum} --length 1 --amplitude ${amplitude} --dt 0.0041666666666666667 --time 100 --joint ${joint} --json
      CHECKS period_rel_error LESS 1e-4 period_rel_error GREATER -1e-4 energy_rel_drift LESS 1e-3
             max_joint_error LESS 1e-6 exact_period GREATER 0 period GREATER 0 state_hash EXISTS 0)
  endforeach()
endforeach()
rigid_add_example_test(NAME "example: chain of 20 links keeps its joints"
  COMMAND ${chain} --links 20 --link-length 0.1 --end-mass 0 --dt 0.016666666666666667 --time 10 --json
  CHECKS max_joint_error LESS 1e-4 energy_rel_drift LESS 0.05 ms_per_step GREATER 0)
rigid_add_example_test(NAME "example: chain of 20 links with a 10 kg end keeps its joints"
  COMMAND ${chain} --links 20 --link-length 0.1 --end-mass 10 --dt 0.016666666666666667 --time 10 --json
  CHECKS max_joint_error LESS 1e-3 ms_per_step GREATER 0)
rigid_add_example_rejects(NAME "example: pendulum rejects an unknown joint"
  COMMAND ${pendulum} --length 1 --amplitude 90 --joint rope)
rigid_add_example_rejects(NAME "example: pendulum rejects an amplitude of 180 degrees"
  COMMAND ${pendulum} --length 1 --amplitude 180)
rigid_add_example_rejects(NAME "example: chain rejects zero links"
  COMMAND ${chain} --links 0)

# The door (scenes::door: 20 kg, 1 m x 2 m, on a vertical hinge with stops at 0 and --limit)
# swung at 5 rad/s into its 90-degree stop at h = 1/60 (the target: overshoot below 0.5
# degrees), and at 20 rad/s with h = 1/30 (a 38-degree step). Measured: no overshoot at all
# (0 to round-off: the stop's row is solved with the joint projection, to 1e-12), resting on
# the stop to 1e-12 degrees at 1e-14 rad/s, the hinge within 1e-13 m. The bounds: the target
# for the overshoot; the stop reached (widest within 1e-6 degrees of it: a stop that caught
# the panel early would show no overshoot either); at rest on it within the same 0.5 degrees
# and below 1e-6 rad/s (the unit test's bound); the hinge within 1e-9 m, 1000 times its
# projection's tolerance.
set(door $<TARGET_FILE:door>)
rigid_add_example_test(NAME "example: door swung at 5 rad/s into its stop overshoots by less than 0.5 degrees"
  COMMAND ${door} --speed 5 --limit 90 --dt 0.016666666666666667 --time 2 --json
  CHECKS overshoot_deg LESS 0.5 widest_deg GREATER 89.999999 rest_angle_deg GREATER 89.5 rest_angle_deg LESS 90.5
         rest_speed LESS 1e-6 max_joint_error LESS 1e-9 limit_deg EQUAL 90 state_hash EXISTS 0)
rigid_add_example_test(NAME "example: door swung at 20 rad/s with h = 1/30 still stops within 0.5 degrees"
  COMMAND ${door} --speed 20 --limit 90 --dt 0.033333333333333333 --time 2 --json
  CHECKS overshoot_deg LESS 0.5 widest_deg GREATER 89.999999 rest_speed LESS 1e-6 max_joint_error LESS 1e-9)
rigid_add_example_rejects(NAME "example: door rejects a zero time step"
  COMMAND ${door} --dt 0)
rigid_add_example_rejects(NAME "example: door rejects a negative speed"
  COMMAND ${door} --speed -5)
rigid_add_example_rejects(NAME "example: door rejects a stop at 180 degrees"
  COMMAND ${door} --limit 180)
rigid_add_example_rejects(NAME "example: door rejects a run shorter than a step"
  COMMAND ${door} --dt 0.1 --time 0.01)

# The ragdoll (scenes::ragdoll: 11 bodies, 77.7 kg) released standing, leaning 15 degrees,
# 0.5 m up, at h = 1/240 with the default solver: it lands, buckles, falls and is asleep by
# t = 5.3 s. Measured: deepest contact 6.5 mm (the landing), joints within 0.36 mm, stops
# passed by 0.054 degrees, pelvis at 0.135 m at the end. The fall is chaotic, so the bounds
# come from the worst of a sweep (leans 0, 15, 30, 90 degrees from 0.05, 0.5 and 1 m: 9.9 mm,
# 1.1 mm, 0.46 degrees) rather than this run's figures, rounded up by 1.5 to 2: the ground
# within 15 mm, the joints within 2 mm, the stops within 1 degree; at rest at the end by the example's
# measure (below 0.01 m/s and 0.05 rad/s); the pelvis fallen (below 0.3 m, from 1.5 m) and
# above the ground (its centre at least 0.09 m up: 0.1 m is its half-thickness).
# Lying flat (--lean 90) the fall is a flat landing: measured 0.28 mm, 1.2e-5 m, 7e-4
# degrees, asleep from t = 0.4 s; bounded at 1 mm, 1e-4 m, 0.01 degrees, all 11 asleep by 2 s.
if(TARGET rigid::collision)
  set(ragdoll $<TARGET_FILE:ragdoll>)
  rigid_add_example_test(NAME "example: ragdoll falls, lands and comes to rest with its joints and stops held"
    COMMAND ${ragdoll} --height 0.5 --lean 15 --dt 0.0041666666666666667 --time 8 --json
    CHECKS max_penetration LESS 0.015 lowest_z GREATER -0.015 max_joint_error LESS 2e-3 max_limit_violation_deg LESS 1
           max_speed_end LESS 0.01 max_angular_speed_end LESS 0.05 pelvis_z_end LESS 0.3 pelvis_z_end GREATER 0.09
           bodies EQUAL 11 joints EQUAL 10 ms_per_step GREATER 0 state_hash EXISTS 0)
  rigid_add_example_test(NAME "example: ragdoll falling flat lands within 1 mm and sleeps"
    COMMAND ${ragdoll} --height 0.5 --lean 90 --dt 0.0041666666666666667 --time 8 --json
    CHECKS max_penetration LESS 1e-3 lowest_z GREATER -1e-3 max_joint_error LESS 1e-4 max_limit_violation_deg LESS 0.01
           bodies_asleep_end EQUAL 11 rest_time LESS 2)
  add_test(NAME "example: ragdoll gives the same state_hash twice"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${ragdoll};--time;2;--json"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/same_hash_twice.cmake)
  set_tests_properties("example: ragdoll gives the same state_hash twice" PROPERTIES LABELS example)
  rigid_add_example_rejects(NAME "example: ragdoll rejects a zero time step"
    COMMAND ${ragdoll} --dt 0)
  rigid_add_example_rejects(NAME "example: ragdoll rejects a lean beyond 90 degrees"
    COMMAND ${ragdoll} --lean 100)
  rigid_add_example_rejects(NAME "example: ragdoll rejects a release below the ground"
    COMMAND ${ragdoll} --height -0.1)
endif()

# Recorded (--gltf): the same bounds, the physics recorded and not disturbed. That the files
# are glTF binaries the Khronos validator accepts is tests/export's part.
if(NOT RIGID_HAVE_GLTF)
  return()
endif()
set(joints_record_dir ${CMAKE_CURRENT_BINARY_DIR}/recording-joints)
file(MAKE_DIRECTORY ${joints_record_dir})
rigid_add_example_test(NAME "example: door with --gltf still overshoots by less than 0.5 degrees"
  COMMAND ${door} --speed 5 --limit 90 --dt 0.016666666666666667 --time 2 --json --gltf ${joints_record_dir}/door.glb
  CHECKS overshoot_deg LESS 0.5 widest_deg GREATER 89.999999 rest_speed LESS 1e-6 max_joint_error LESS 1e-9)
if(TARGET rigid::collision)
  rigid_add_example_test(NAME "example: ragdoll with --gltf still comes to rest with its joints and stops held"
    COMMAND ${ragdoll} --height 0.5 --lean 15 --dt 0.0041666666666666667 --time 8 --json
            --gltf ${joints_record_dir}/ragdoll.glb --fps 30
    CHECKS max_penetration LESS 0.015 lowest_z GREATER -0.015 max_joint_error LESS 2e-3 max_limit_violation_deg LESS 1
           max_speed_end LESS 0.01 max_angular_speed_end LESS 0.05)
  rigid_add_example_rejects(NAME "example: ragdoll refuses a --gltf file it cannot write"
    COMMAND ${ragdoll} --gltf ${joints_record_dir}/no-such-directory/ragdoll.glb)
endif()
