# spin: torque-free motion. Expected values:
# - steps = T / dt exactly;
# - RK4 at h = 1 ms on |w| ~ 10 rad/s: energy error ~ (h |w|)^4 per radian turned ~ 1e-10 over
#   10 rad, bounded here by 1e-8; world L is untouched without torque, so its drift is exactly 0;
#   re-orthonormalised R stays within 1e-12 of SO(3);
# - without re-orthonormalisation, explicit Euler's R drifts measurably (> 1e-6);
# - the exact quaternion of a pure spin about body z by w t is (cos(wt/2), 0, 0, sin(wt/2)):
#   w = 2 rad/s for 1 s gives w = cos(1) = 0.5403023..., z = sin(1) = 0.8414709...
set(spin $<TARGET_FILE:spin>)
rigid_add_example_test(NAME "example: spin rk4 conserves energy and L"
  COMMAND ${spin} --box 1,2,3 --omega 0.1,10,0.1 --dt 1e-3 --time 1 --integrator rk4 --json
  CHECKS steps EQUAL 1000 energy_rel_drift LESS 1e-8 momentum_rel_drift EQUAL 0
         max_orthonormality_error LESS 1e-12 wall_seconds GREATER 0 final_omega_body[1] EXISTS 0)
rigid_add_example_test(NAME "example: spin pure axis spin matches the closed form"
  COMMAND ${spin} --inertia 1,2,3 --omega 0,0,2 --dt 1e-2 --time 1 --integrator lie-rk4 --rotation quaternion --json
  CHECKS final_quaternion[0] GREATER 0.5403023058 final_quaternion[0] LESS 0.5403023060
         final_quaternion[3] GREATER 0.8414709847 final_quaternion[3] LESS 0.8414709849)
rigid_add_example_test(NAME "example: spin without re-orthonormalisation shows the drift"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-2 --time 2 --integrator euler --reorthonormalize no --json
  CHECKS max_orthonormality_error GREATER 1e-6)
rigid_add_example_test(NAME "example: spin in float and long double"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 0.5 --scalar float --json
  CHECKS steps EQUAL 500 energy_rel_drift LESS 1e-5)
rigid_add_example_test(NAME "example: spin long double"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 0.5 --scalar long-double --integrator heun --json
  CHECKS steps EQUAL 500 energy_rel_drift LESS 1e-5)
rigid_add_example_rejects(NAME "example: spin rejects a negative step" COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt -1 --time 1)
rigid_add_example_rejects(NAME "example: spin rejects an unknown integrator"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 1 --integrator nope)
rigid_add_example_rejects(NAME "example: spin needs a body" COMMAND ${spin} --omega 1,2,3 --dt 1e-3 --time 1)
rigid_add_example_rejects(NAME "example: spin rejects impossible moments"
  COMMAND ${spin} --inertia 1,1,3 --omega 1,2,3 --dt 1e-3 --time 1)
rigid_add_example_rejects(NAME "example: spin rejects both --box and --inertia"
  COMMAND ${spin} --inertia 1,2,3 --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 1)
# The 1:100 thin plate at h |w| = 1.7 (tests/stress/test_rotation_stress.cpp): with the implicit
# gyroscopic solve iterated the energy only decays (to 0.64 E0 after 10 s, so a drift of 0.36;
# one Newton step would end above E0: 600 steps gain 2x).
rigid_add_example_test(NAME "example: spin thin plate, gyroscopic-implicit-euler with Newton iterated"
  COMMAND ${spin} --inertia 0.01,0.99,1 --omega 57.735026918962575,57.735026918962575,57.735026918962575
          --dt 0.016666666666666666 --time 10 --integrator gyroscopic-implicit-euler --newton-iterations 8 --json
  CHECKS steps EQUAL 600 newton_iterations EQUAL 8 energy_rel_drift GREATER 0.3 energy_rel_drift LESS 0.4)
rigid_add_example_rejects(NAME "example: spin rejects --newton-iterations without the implicit gyroscopic integrator"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 1 --integrator rk4 --newton-iterations 3)
rigid_add_example_rejects(NAME "example: spin rejects zero Newton iterations"
  COMMAND ${spin} --box 1,2,3 --omega 1,2,3 --dt 1e-3 --time 1 --integrator gyroscopic-implicit-euler --newton-iterations 0)
