# Bad-input suite of spot_wbc (issue 15): exit code, message on stderr, nothing written, nothing
# clobbered (spot_add_cli_test in spot_common). Included from CMakeLists.txt.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_w $<TARGET_FILE:spot_wbc_cli>)
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
set(_gait ${_d}/gait_short.json)

# Gaits: every generic hostile document, and well-formed JSON that is not a usable gait
# (variants of gait_short.json written at configure time).
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(wbc_gait_${_n} EXPECT 2 STDERR "${_n}.json: " KEEP @DIR@/traj.json
    COMMAND ${_w} --gait ${_h}/generic/${_n}.json --out @DIR@/traj.json)
endforeach()
file(READ ${_gait} _text)
set(_g ${CMAKE_CURRENT_BINARY_DIR}/hostile/gait)
file(MAKE_DIRECTORY ${_g})
# variant(name regex from to): gait_short.json with the first "from" replaced by "to".
function(variant name re from to)
  string(FIND "${_text}" "${from}" _at)
  if(_at LESS 0)
    message(FATAL_ERROR "bad_input.cmake: '${from}' not in gait_short.json")
  endif()
  string(LENGTH "${from}" _len)
  string(SUBSTRING "${_text}" 0 ${_at} _a)
  math(EXPR _b_at "${_at} + ${_len}")
  string(SUBSTRING "${_text}" ${_b_at} -1 _b)
  file(WRITE ${_g}/${name}.json "${_a}${to}${_b}")
  spot_add_cli_test(wbc_gait_${name} EXPECT 2 STDERR "${name}.json: .*${re}" KEEP @DIR@/traj.json
    COMMAND ${_w} --gait ${_g}/${name}.json --out @DIR@/traj.json)
endfunction()
variant(status_unreachable "/status: the gait.s status is \"unreachable\"" "\"status\": \"ok\"" "\"status\": \"unreachable\"")
variant(swing_unknown "swing" "\"swing\": \"front_left\"" "\"swing\": \"tail\"")
variant(swing_number "swing" "\"swing\": \"front_left\"" "\"swing\": 3")
variant(second_swing_null "/stances/1/swing: a stance after the first needs its swing leg" "\"swing\": \"front_left\"" "\"swing\": null")
variant(huge_coordinate "/stances/0/body/xyz/0: magnitude above 10.6" "0.091505" "1e300")
variant(stances_object "JSON|stances" "\"stances\": [" "\"stances\": {\"a\": [")
variant(yaw_string "yaw" "\"yaw\": 0.0" "\"yaw\": \"north\"")
variant(yaw_overflow "JSON" "\"yaw\": 0.0" "\"yaw\": 1e400")
variant(xyz_two "xyz" "\"xyz\": [" "\"xyz\": [1, ")
variant(feet_missing_leg "front_left" "\"front_left\": [" "\"front_leftx\": [")
variant(q_short "/q" "\"q\": [" "\"q\": [1e9], \"qx\": [")
file(WRITE ${_g}/one_stance.json [=[{"status": "ok", "stances": [{"feet": {"front_left": [0.3, 0.17, 0], "front_right": [0.3, -0.17, 0], "rear_left": [-0.3, 0.17, 0], "rear_right": [-0.3, -0.17, 0]}, "swing": null, "body": {"xyz": [0, 0, 0.45], "yaw": 0}, "q": [0, 0.8, -1.6, 0, 0.8, -1.6, 0, 0.8, -1.6, 0, 0.8, -1.6]}]}]=])
spot_add_cli_test(wbc_gait_one_stance EXPECT 2 STDERR "one_stance.json: a gait of 1 stance.s. has no step"
  KEEP @DIR@/traj.json COMMAND ${_w} --gait ${_g}/one_stance.json --out @DIR@/traj.json)
# --terrain: the gait is checked against its terrain before any step is solved (issue 15: gaits
# validated against their terrain wherever they are read).
file(WRITE ${_g}/far_terrain.json [=[{"stones": [{"name": "far", "polygon": [[4, -1], [6, -1], [6, 1], [4, 1]], "z": 0}], "start": {"left": [4.5, 0.17], "right": [4.5, -0.17]}, "goal": {"polygon": [[5.5, -1], [6, -1], [6, 1], [5.5, 1]]}}]=])
spot_add_cli_test(wbc_gait_off_terrain EXPECT 2
  STDERR "gait_short.json: /stances/0/feet/front_left .* is on no stone of .*far_terrain.json" ABSENT @DIR@/traj.json
  COMMAND ${_w} --gait ${_gait} --terrain ${_g}/far_terrain.json --out @DIR@/traj.json)
spot_add_cli_test(wbc_terrain_missing EXPECT 2 STDERR "none.json" ABSENT @DIR@/traj.json
  COMMAND ${_w} --gait ${_gait} --terrain @DIR@/none.json --out @DIR@/traj.json)
spot_add_cli_test(wbc_terrain_not_json EXPECT 2 STDERR "not_json.json" ABSENT @DIR@/traj.json
  COMMAND ${_w} --gait ${_gait} --terrain ${_h}/generic/not_json.json --out @DIR@/traj.json)
spot_add_cli_test(wbc_gait_bad_q EXPECT 2 STDERR "gait_bad_q.json" KEEP @DIR@/traj.json
  COMMAND ${_w} --gait ${_d}/gait_bad_q.json --out @DIR@/traj.json)
spot_add_cli_test(wbc_gait_missing EXPECT 2 STDERR "none.json: cannot open gait file"
  ABSENT @DIR@/traj.json COMMAND ${_w} --gait @DIR@/none.json --out @DIR@/traj.json)
spot_add_cli_test(wbc_gait_folder EXPECT 2 STDERR "it is a directory"
  ABSENT @DIR@/traj.json COMMAND ${_w} --gait @DIR@ --out @DIR@/traj.json)
spot_add_cli_test(wbc_gait_dev_zero EXPECT 2 STDERR "/dev/zero: gait file holds more than the limit"
  ABSENT @DIR@/traj.json COMMAND ${_w} --gait /dev/zero --out @DIR@/traj.json)
spot_add_cli_test(wbc_urdf_dev_zero EXPECT 2 STDERR "/dev/zero: URDF file holds more than the limit"
  ABSENT @DIR@/traj.json COMMAND ${_w} --gait ${_gait} --urdf /dev/zero --out @DIR@/traj.json)
spot_add_cli_test(wbc_urdf_not_xml EXPECT 2 STDERR "not_json.json" ABSENT @DIR@/traj.json
  COMMAND ${_w} --gait ${_gait} --urdf ${_h}/generic/not_json.json --out @DIR@/traj.json)

# Options out of range: exit 2 naming the option before any step is solved (issue 15: --rate
# inf exited 0 with a one-sample trajectory, --rate 1e9 and --duration 1e9 exited 1 after the
# whole solve).
set(_c ${_w} --gait ${_gait} --out @DIR@/traj.json)
function(bad_option option values)
  set(_i 0)
  foreach(_v IN LISTS values)
    string(MAKE_C_IDENTIFIER "wbc_opt_${option}_${_i}" _id)
    spot_add_cli_test(${_id} EXPECT 2 STDERR "${option}" KEEP @DIR@/traj.json TIMEOUT 30
      COMMAND ${_c} ${option} ${_v})
    math(EXPR _i "${_i} + 1")
  endforeach()
endfunction()
bad_option(--knots "3;0;-1;51;1.5;abc;99999999999")
bad_option(--duration "0;-1;nan;inf;1e9;10.5;abc")
bad_option(--mu "-1;nan;inf;10.5")
bad_option(--com-margin "-1;nan;inf;0.3")
bad_option(--torque-limit "-1;nan;inf;10.5")
bad_option(--max-iter "0;-1;200000;abc")
bad_option(--rate "0;-1;nan;inf;-inf;1e9;20000;abc")
bad_option(--hessian "approximate;''")
spot_add_cli_test(wbc_unknown_option EXPECT 2 STDERR "--frobnicate" ABSENT @DIR@/traj.json
  COMMAND ${_c} --frobnicate)
spot_add_cli_test(wbc_no_out EXPECT 2 STDERR "--out" COMMAND ${_w} --gait ${_gait})

# Outputs: checked before the solve.
spot_add_cli_test(wbc_out_is_gait EXPECT 2 STDERR "--out is the same file as the input --gait"
  COPY ${_gait} @DIR@/gait.json KEEP @DIR@/gait.json
  COMMAND ${_w} --gait @DIR@/gait.json --out @DIR@/gait.json)
spot_add_cli_test(wbc_out_missing_folder EXPECT 2 STDERR "--out: cannot write: the folder"
  TIMEOUT 30 COMMAND ${_w} --gait ${_gait} --out @DIR@/no/traj.json)
spot_add_cli_test(wbc_out_is_folder EXPECT 2 STDERR "--out: cannot write: it is a directory"
  TIMEOUT 30 COMMAND ${_w} --gait ${_gait} --out @DIR@)
spot_add_cli_test(wbc_out_in_proc EXPECT 2 STDERR "--out" TIMEOUT 30
  COMMAND ${_w} --gait ${_gait} --out /proc/version/traj.json)
# A full disk after the solve: exit 2, the old file kept.
spot_add_cli_test(wbc_out_full_disk EXPECT 2 STDERR "No space left on device"
  TMPFS 256k KEEP @DIR@/full/traj.json TIMEOUT 900
  COMMAND ${_w} --gait ${_gait} --out @DIR@/full/traj.json --rate 100)
