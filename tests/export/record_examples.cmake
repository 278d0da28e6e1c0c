# cmake -DOUT=dir -DMESH=file.obj -DSPIN=... -DINERTIA=... -DBOUNCE=... -DSTACK=... -DPILE=...
#       -DCRADLE=... -DINCLINE=... -DDOOR=... -DRAGDOLL=... -P record_examples.cmake
# Runs every example on a short run with --gltf OUT/<name>.glb (and --csv OUT/<name>.csv where
# the example has time), and checks what can be checked without a glTF reader:
# - each run exits 0 and writes a non-empty .glb that starts with the glTF magic;
# - the world examples' CSV header is the documented one, and the row count is one per state:
#   cradle steps 240 times, so 241 rows;
# - bounce starts at rest with its lowest point 1 m up: potential energy m g (r + H) =
#   1 x 9.81 x 1.1 = 10.791 J, kinetic 0, in the t = 0 row.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

function(run name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit code ${rc}\n${ARGN}\n${out}\n${err}")
  endif()
  file(SIZE ${OUT}/${name}.glb size)
  file(READ ${OUT}/${name}.glb magic LIMIT 4 HEX)
  if(size LESS 100 OR NOT magic STREQUAL "676c5446")  # "glTF"
    message(FATAL_ERROR "${name}: ${OUT}/${name}.glb is not a glTF binary (${size} bytes)")
  endif()
  message(STATUS "${name}: ${size} bytes")
endfunction()

run(spin ${SPIN} --box 1,2,3 --omega 0.01,10,0.01 --dt 1e-3 --time 3 --gltf ${OUT}/spin.glb --csv ${OUT}/spin.csv --json)
run(inertia ${INERTIA} ${MESH} --json --gltf ${OUT}/inertia.glb)
run(bounce ${BOUNCE} --radius 0.1 --height 1 --restitution 0.5 --json --gltf ${OUT}/bounce.glb --csv ${OUT}/bounce.csv)
run(stack ${STACK} --boxes 5 --time 2 --json --gltf ${OUT}/stack.glb --csv ${OUT}/stack.csv)
run(pile ${PILE} --shape box --grid 2 --steps 240 --json --gltf ${OUT}/pile.glb --csv ${OUT}/pile.csv)
run(cradle ${CRADLE} --balls 5 --speed 2 --json --gltf ${OUT}/cradle.glb --csv ${OUT}/cradle.csv)
run(incline ${INCLINE} --angle 30 --friction 0.5 --json --gltf ${OUT}/incline.glb --csv ${OUT}/incline.csv)
run(door ${DOOR} --json --gltf ${OUT}/door.glb --csv ${OUT}/door.csv)
run(ragdoll ${RAGDOLL} --time 2 --json --gltf ${OUT}/ragdoll.glb --csv ${OUT}/ragdoll.csv)

set(header "t,kinetic_energy,potential_energy,total_energy,px,py,pz,Lx,Ly,Lz,contacts,max_penetration")
foreach(name bounce stack pile cradle incline door ragdoll)
  file(STRINGS ${OUT}/${name}.csv lines)
  list(GET lines 0 first)
  if(NOT first STREQUAL header)
    message(FATAL_ERROR "${name}.csv: header '${first}', expected '${header}'")
  endif()
endforeach()
file(STRINGS ${OUT}/spin.csv lines)
list(GET lines 0 first)
if(NOT first STREQUAL "t,qw,qx,qy,qz,w1,w2,w3,energy,Lx,Ly,Lz")
  message(FATAL_ERROR "spin.csv: header '${first}' is not the one issue 1 fixed")
endif()
file(STRINGS ${OUT}/cradle.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 242)  # header + 241 states
  message(FATAL_ERROR "cradle.csv: ${n} lines, expected 242 (a header and 241 states)")
endif()
file(STRINGS ${OUT}/bounce.csv lines LIMIT_COUNT 2)
list(GET lines 1 row)
string(REPLACE "," ";" row "${row}")
list(GET row 0 t)
list(GET row 1 kinetic)
list(GET row 2 potential)
execute_process(COMMAND awk "BEGIN { exit !(${t} == 0 && ${kinetic} == 0 && ${potential} > 10.791 - 1e-9 && ${potential} < 10.791 + 1e-9) }"
                RESULT_VARIABLE cmp)
if(NOT cmp EQUAL 0)
  message(FATAL_ERROR "bounce.csv first row: t = ${t}, kinetic ${kinetic}, potential ${potential}; expected 0, 0, 10.791 J")
endif()
