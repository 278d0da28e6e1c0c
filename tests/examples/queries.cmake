# The raycast example (issue 20): a ray from the camera (3, -2, 2.5) through (0, 0, 0.3) picks
# a body of a landed 4 x 4 x 4 pile and throws it at 5 m/s along the ray. Expected geometry:
# the hit point lies on the hit body's surface (its distance by closest_point, another query,
# within 1e-9 m) and on the ray (within 1e-9 m); the normal is unit and faces the ray (cosine
# < 0); the ray reaches the ground z = 0 after 2.5 / (2.2 / |(3, 2, 2.2)|) = 4.80 m, so a body
# resting on it is hit before that and above z = 0; the thrown body moves along the ray.
# A ray aimed away from the pile hits nothing.
if(NOT TARGET rigid::collision OR NOT TARGET rigid_scenes)
  return()
endif()
set(raycast $<TARGET_FILE:raycast>)
foreach(shape sphere box)
  rigid_add_example_test(NAME "example: raycast picks a ${shape} on its surface and throws it"
    COMMAND ${raycast} --shape ${shape} --json
    CHECKS hit IS true bodies_on_ray GREATER 0 body EXISTS 0 point_surface_distance LESS 1e-9 point_off_ray LESS 1e-9
           normal_length GREATER 0.999999999999 normal_length LESS 1.000000000001 normal_dot_ray LESS 0
           distance GREATER 0 distance LESS 4.80 point[2] GREATER 0 normal[0] EXISTS 0
           thrown_along_ray GREATER 0 thrown_speed_end EXISTS 0 state_hash EXISTS 0)
endforeach()
rigid_add_example_test(NAME "example: raycast aimed away from the pile hits nothing"
  COMMAND ${raycast} --origin 10,10,5 --target 20,20,6 --settle 10 --json
  CHECKS hit IS false bodies_on_ray EQUAL 0)
rigid_add_example_rejects(NAME "example: raycast rejects a target at the origin"
  COMMAND ${raycast} --origin 1,1,1 --target 1,1,1)
rigid_add_example_rejects(NAME "example: raycast rejects a negative speed"
  COMMAND ${raycast} --speed -1)
