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
