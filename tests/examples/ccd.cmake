# Continuous collision (shoot). Expected values: the sphere's surface starts 1 m from the plate
# and they close at V + U, so they meet at 1 / (V + U) s: 1 / 1020 = 9.80392156862745e-4 s at
# 1000 m/s against 20 m/s, 1 / 520 = 1.92307692307692e-3 s at 500 m/s. With the sweep the
# sphere stops at the plate's surface (the issue's bound: 1 mm, met to the 1e-6 m tolerance);
# without it (and without speculative contacts) one step of 1/60 s carries it 8 to 17 m, past.
# Bouncing (e = 0.5) off the 19.5 kg plate, the 4.08 g sphere leaves at
# v1 - (1 + e) m2 / (m1 + m2) (v1 - v2) = 500 - 1.5 (19.5 / 19.50408) 520 = -279.837 m/s.
if(NOT TARGET rigid::collision OR NOT TARGET rigid_scenes)
  return()
endif()
set(shoot $<TARGET_FILE:shoot>)
rigid_add_example_test(NAME "example: shoot at 1000 m/s with ccd hits the moving plate at its exact time"
  COMMAND ${shoot} --speed 1000 --target-speed 20 --dt 0.016666666666666666 --ccd on --json
  CHECKS hit IS true max_penetration LESS 1e-3
         impact_time GREATER 9.8039215686e-4 impact_time LESS 9.8039215687e-4 state_hash EXISTS 0)
rigid_add_example_test(NAME "example: shoot at 500 m/s bouncing off the plate with ccd"
  COMMAND ${shoot} --speed 500 --target-speed 20 --restitution 0.5 --json
  CHECKS hit IS true max_penetration LESS 1e-3
         impact_time GREATER 1.9230769230e-3 impact_time LESS 1.9230769231e-3
         bullet_velocity_x GREATER -279.84 bullet_velocity_x LESS -279.83)
rigid_add_example_test(NAME "example: shoot without ccd tunnels through the plate"
  COMMAND ${shoot} --speed 1000 --target-speed 20 --dt 0.016666666666666666 --ccd off --json
  CHECKS hit IS false impact_time IS null)
rigid_add_example_rejects(NAME "example: shoot needs a speed" COMMAND ${shoot} --target-speed 20)
rigid_add_example_rejects(NAME "example: shoot rejects an unknown ccd mode" COMMAND ${shoot} --speed 100 --ccd maybe)
rigid_add_example_rejects(NAME "example: shoot rejects a negative target speed" COMMAND ${shoot} --speed 100 --target-speed -1)
