# Bad-input suite of spot_gait (issue 15): exit code, message on stderr, nothing written, nothing
# clobbered (spot_add_cli_test in spot_common). Included from CMakeLists.txt.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_sg $<TARGET_FILE:spot_gait>)
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
set(_base_t ${SPOT_HOSTILE_BASE_TERRAIN})
set(_base_p ${_h}/plan/base.json)
set(_outs --out @DIR@/gait.json --svg @DIR@/gait.svg)

# Hostile documents as --plan and as --terrain: exit 2, the outputs neither written nor
# clobbered (an existing gait.json stays).
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(sg_plan_${_n} EXPECT 2 STDERR "${_n}.json: " KEEP @DIR@/gait.json
    ABSENT @DIR@/gait.svg COMMAND ${_sg} --plan ${_h}/generic/${_n}.json --terrain ${_base_t} ${_outs})
  spot_add_cli_test(sg_terrain_${_n} EXPECT 2 STDERR "${_n}.json: " KEEP @DIR@/gait.json
    ABSENT @DIR@/gait.svg COMMAND ${_sg} --plan ${_base_p} --terrain ${_h}/generic/${_n}.json ${_outs})
endforeach()
# The terrains footstep_plan rejects, rejected the same way (terrain_io's reader).
foreach(_n IN LISTS SPOT_HOSTILE_TERRAINS)
  spot_add_cli_test(sg_terrain_${_n} EXPECT 2 STDERR "${_n}.json: ${SPOT_HOSTILE_TERRAIN_RE_${_n}}"
    KEEP @DIR@/gait.json ABSENT @DIR@/gait.svg
    COMMAND ${_sg} --plan ${_base_p} --terrain ${_h}/terrain/${_n}.json ${_outs})
endforeach()
# Plans that do not fit the terrain (footholds off every stone, unknown stones, ...) or are
# malformed.
foreach(_n IN LISTS SPOT_HOSTILE_PLANS)
  spot_add_cli_test(sg_plan_${_n} EXPECT 2 STDERR "${_n}.json: .*${SPOT_HOSTILE_PLAN_RE_${_n}}"
    KEEP @DIR@/gait.json ABSENT @DIR@/gait.svg
    COMMAND ${_sg} --plan ${_h}/plan/${_n}.json --terrain ${_base_t} ${_outs})
endforeach()
# A plan made on another terrain: its stones are unknown here.
spot_add_cli_test(sg_plan_of_another_terrain EXPECT 2 STDERR "unknown stone|is not on"
  ABSENT @DIR@/gait.json
  COMMAND ${_sg} --plan ${_d}/default_plan_recommended.json --terrain ${_d}/terrain.json --out @DIR@/gait.json)
# A missing input, a folder, an endless one (/dev/zero): for each of --plan, --terrain, --urdf.
foreach(_in plan terrain urdf)
  set(_args --plan ${_base_p} --terrain ${_base_t})
  if(_in STREQUAL "plan")
    set(_args --terrain ${_base_t})
  elseif(_in STREQUAL "terrain")
    set(_args --plan ${_base_p})
  endif()
  spot_add_cli_test(sg_${_in}_missing EXPECT 2 STDERR "none: cannot open" ABSENT @DIR@/gait.json
    COMMAND ${_sg} ${_args} --${_in} @DIR@/none --out @DIR@/gait.json)
  spot_add_cli_test(sg_${_in}_folder EXPECT 2 STDERR "it is a directory" ABSENT @DIR@/gait.json
    COMMAND ${_sg} ${_args} --${_in} @DIR@ --out @DIR@/gait.json)
  spot_add_cli_test(sg_${_in}_dev_zero EXPECT 2 STDERR "/dev/zero: .* holds more than the limit"
    ABSENT @DIR@/gait.json COMMAND ${_sg} ${_args} --${_in} /dev/zero --out @DIR@/gait.json)
endforeach()
foreach(_n empty not_json truncated top_array)
  spot_add_cli_test(sg_urdf_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/gait.json
    COMMAND ${_sg} --plan ${_base_p} --terrain ${_base_t} --urdf ${_h}/generic/${_n}.json
      --out @DIR@/gait.json)
endforeach()

# Options out of range: exit 2 naming the option, before any work.
set(_c ${_sg} --plan ${_d}/plan.json --terrain ${_d}/terrain.json --out @DIR@/gait.json)
function(bad_option option values)
  set(_i 0)
  foreach(_v IN LISTS values)
    string(MAKE_C_IDENTIFIER "sg_opt_${option}_${_i}" _id)
    spot_add_cli_test(${_id} EXPECT 2 STDERR "${option}" KEEP @DIR@/gait.json
      COMMAND ${_c} ${option} ${_v})
    math(EXPR _i "${_i} + 1")
  endforeach()
endfunction()
bad_option(--height "-1;nan;inf;-inf;0;0.05;5;1e308;abc")
bad_option(--com-margin "-1;nan;inf;0.5;abc")
bad_option(--max-yaw-change "0;-1;nan;inf;10;abc")
spot_add_cli_test(sg_unknown_option EXPECT 2 STDERR "--frobnicate" ABSENT @DIR@/gait.json
  COMMAND ${_c} --frobnicate)
spot_add_cli_test(sg_no_terrain EXPECT 2 STDERR "--terrain" ABSENT @DIR@/gait.json
  COMMAND ${_sg} --plan ${_d}/plan.json --out @DIR@/gait.json)

# Exit 3 (the gait cannot be built) writes nothing and clobbers nothing.
spot_add_cli_test(sg_unreachable_writes_nothing EXPECT 3 STDERR "gait cannot be built: .*nothing written"
  KEEP @DIR@/gait.json KEEP @DIR@/gait.svg
  COMMAND ${_sg} --plan ${_d}/plan_unreachable.json --terrain ${_d}/terrain.json ${_outs})

# Outputs: --out equal to --plan must never destroy the plan (issue 15).
set(_p ${_sg} --terrain ${_d}/terrain.json)
spot_add_cli_test(sg_out_is_plan EXPECT 2 STDERR "--out is the same file as the input --plan"
  COPY ${_d}/plan.json @DIR@/plan.json KEEP @DIR@/plan.json
  COMMAND ${_p} --plan @DIR@/plan.json --out @DIR@/plan.json)
spot_add_cli_test(sg_out_is_plan_spelled_differently EXPECT 2 STDERR "--out is the same file as the input --plan"
  COPY ${_d}/plan.json @DIR@/plan.json KEEP @DIR@/plan.json
  COMMAND ${_p} --plan @DIR@/plan.json --out @DIR@/../sg_out_is_plan_spelled_differently/./plan.json)
spot_add_cli_test(sg_svg_is_plan EXPECT 2 STDERR "--svg is the same file as the input --plan"
  COPY ${_d}/plan.json @DIR@/plan.json KEEP @DIR@/plan.json ABSENT @DIR@/gait.json
  COMMAND ${_p} --plan @DIR@/plan.json --out @DIR@/gait.json --svg @DIR@/plan.json)
spot_add_cli_test(sg_out_is_terrain EXPECT 2 STDERR "--out is the same file as the input --terrain"
  COPY ${_d}/terrain.json @DIR@/t.json KEEP @DIR@/t.json
  COMMAND ${_sg} --plan ${_d}/plan.json --terrain @DIR@/t.json --out @DIR@/t.json)
spot_add_cli_test(sg_svg_is_out EXPECT 2 STDERR "--svg is the same file as --out"
  KEEP @DIR@/gait.json COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/gait.json --svg @DIR@/gait.json)
spot_add_cli_test(sg_out_missing_folder EXPECT 2 STDERR "--out: cannot write: the folder"
  COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/no/gait.json)
spot_add_cli_test(sg_out_is_folder EXPECT 2 STDERR "--out: cannot write: it is a directory"
  COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@)
spot_add_cli_test(sg_out_in_proc EXPECT 2 STDERR "--out" COMMAND ${_p} --plan ${_d}/plan.json --out /proc/version/g.json)
spot_add_cli_test(sg_svg_missing_folder EXPECT 2 STDERR "--svg: cannot write: the folder"
  ABSENT @DIR@/gait.json COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/gait.json --svg @DIR@/no/g.svg)
spot_add_cli_test(sg_out_full_disk EXPECT 2 STDERR "No space left on device"
  TMPFS 256k KEEP @DIR@/full/gait.json ABSENT @DIR@/full/gait.svg
  COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/full/gait.json --svg @DIR@/full/gait.svg)
spot_add_cli_test(sg_svg_full_disk EXPECT 2 STDERR "gait.svg: cannot write .*No space left on device"
  TMPFS 256k ABSENT @DIR@/gait.json KEEP @DIR@/full/gait.svg
  COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/gait.json --svg @DIR@/full/gait.svg)
# The positive control: the same inputs and outputs work.
spot_add_cli_test(sg_ok EXPECT 0 STDOUT "stances from .* plan steps"
  COMMAND ${_p} --plan ${_d}/plan.json --out @DIR@/gait.json --svg @DIR@/gait.svg)
