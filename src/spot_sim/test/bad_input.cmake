# Bad-input suite of spot_sim (issue 15): exit code, message on stderr, nothing written, nothing
# clobbered (spot_add_cli_test in spot_common). Included from CMakeLists.txt.
# test/data: terrain.json (a 2 x 4 grid), gait.json (spot_gait on it).
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_s $<TARGET_FILE:spot_sim_cli>)
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
set(_ok --gait ${_d}/gait.json --terrain ${_d}/terrain.json)

# Files: every generic hostile document as gait and as terrain; every hostile terrain.
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(sim_gait_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/run
    COMMAND ${_s} --gait ${_h}/generic/${_n}.json --terrain ${_d}/terrain.json --out @DIR@/run)
  spot_add_cli_test(sim_terrain_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/run
    COMMAND ${_s} --gait ${_d}/gait.json --terrain ${_h}/generic/${_n}.json --out @DIR@/run)
endforeach()
foreach(_n IN LISTS SPOT_HOSTILE_TERRAINS)
  spot_add_cli_test(sim_terrain_${_n} EXPECT 2 STDERR "${SPOT_HOSTILE_TERRAIN_RE_${_n}}" ABSENT @DIR@/run
    COMMAND ${_s} --gait ${_d}/gait.json --terrain ${_h}/terrain/${_n}.json --out @DIR@/run)
endforeach()
spot_add_cli_test(sim_gait_missing EXPECT 2 STDERR "no_such_gait.json" ABSENT @DIR@/run
  COMMAND ${_s} --gait @DIR@/no_such_gait.json --terrain ${_d}/terrain.json --out @DIR@/run)
spot_add_cli_test(sim_urdf_missing EXPECT 2 STDERR "no_such.urdf" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --urdf @DIR@/no_such.urdf --out @DIR@/run)
spot_add_cli_test(sim_urdf_not_xml EXPECT 2 STDERR "URDF|urdf" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --urdf ${_d}/terrain.json --out @DIR@/run)
# More stones than --max-stones (issue 15: 10^5 stones ran past 60 s).
spot_add_cli_test(sim_max_stones EXPECT 2 STDERR "terrain.json: 8 stones, more than --max-stones 5" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --max-stones 5 --out @DIR@/run)
spot_add_cli_test(sim_max_stones_zero EXPECT 2 STDERR "--max-stones must be in" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --max-stones 0 --out @DIR@/run)

# Options: every number finite and in its documented range, checked before any work
# (issue 15: "--kd inf exits 1, --settle 1e9 never ends, --seed -1 wraps to 4294967295").
set(_opts
  "kd_inf|--kd|inf" "kp_huge|--kp|1e300" "kp_nan|--kp|nan" "rate_inf|--rate|inf" "rate_zero|--rate|0"
  "settle_huge|--settle|1e9" "settle_negative|--settle|-1" "settle_nan|--settle|nan"
  "duration_per_step_huge|--duration-per-step|1e9" "swing_height_huge|--swing-height|2"
  "sim_mu_huge|--sim-mu|1e9" "sim_mu_nan|--sim-mu|nan" "latency_huge|--command-latency|1e9"
  "latency_nan|--command-latency|nan" "iterations_zero|--iterations|0" "iterations_huge|--iterations|1000000000"
  "encoder_noise_huge|--encoder-noise|1e9" "gyro_bias_nan|--gyro-bias|nan" "gyro_bias_huge|--gyro-bias|1e9"
  "accel_bias_inf|--accel-bias|inf" "contact_threshold_huge|--contact-threshold|1e12"
  "payload_huge|--payload-mass|1e9" "payload_negative|--payload-mass|-1"
  "random_push_huge|--random-push|1e12" "random_push_duration_zero|--random-push-duration|0")
foreach(_o IN LISTS _opts)
  string(REPLACE "|" ";" _o "${_o}")
  list(GET _o 0 _name)
  list(GET _o 1 _flag)
  list(GET _o 2 _value)
  spot_add_cli_test(sim_opt_${_name} EXPECT 2 STDERR "\\${_flag}" ABSENT @DIR@/run
    COMMAND ${_s} ${_ok} ${_flag} ${_value} --out @DIR@/run)
endforeach()
spot_add_cli_test(sim_opt_payload_offset_huge EXPECT 2 STDERR "--payload-offset" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --payload-offset 1e9,0,0 --out @DIR@/run)
spot_add_cli_test(sim_opt_push_huge_force EXPECT 2 STDERR "--push" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --push 0,1,1e12,0,0 --out @DIR@/run)
spot_add_cli_test(sim_opt_push_late EXPECT 2 STDERR "--push" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --push 1e9,1e9,1,0,0 --out @DIR@/run)
spot_add_cli_test(sim_opt_sensor_seed_negative EXPECT 2 STDERR "--sensor-seed" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --sensor-seed -1 --out @DIR@/run)
spot_add_cli_test(sim_opt_random_push_seed_negative EXPECT 2 STDERR "--random-push-seed" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --random-push 10 --random-push-seed -1 --out @DIR@/run)
spot_add_cli_test(sim_opt_mode EXPECT 2 STDERR "--servo-mode" ABSENT @DIR@/run
  COMMAND ${_s} ${_ok} --servo-mode magic --out @DIR@/run)

# Outputs: checked before the simulation; never an input clobbered.
spot_add_cli_test(sim_out_is_file EXPECT 2 STDERR "--out" KEEP @DIR@/run
  COMMAND ${_s} ${_ok} --out @DIR@/run)
spot_add_cli_test(sim_out_under_file EXPECT 2 STDERR "--out" KEEP @DIR@/file
  COMMAND ${_s} ${_ok} --out @DIR@/file/run)
spot_add_cli_test(sim_out_unwritable EXPECT 2 STDERR "--out" ABSENT /proc/spot_sim_run
  COMMAND ${_s} ${_ok} --out /proc/spot_sim_run)
# A full disk: the simulation runs (a few s), then neither sim.csv nor summary.json is replaced.
spot_add_cli_test(sim_out_full_disk EXPECT 2 STDERR "No space left on device" TIMEOUT 600
  TMPFS 64k KEEP @DIR@/full/run/summary.json KEEP @DIR@/full/run/sim.csv
  COMMAND ${_s} ${_ok} --quiet --out @DIR@/full/run)
# The gait must stand on the terrain (issue 15: gaits validated against their terrain wherever
# they are read): a foot 0.5 m off every stone, a foot 0.3 m above its stone.
spot_add_cli_test(sim_gait_off_terrain EXPECT 2
  STDERR "gait_off_terrain.json: /stances/5/feet/rear_right .* is on no stone of .*terrain.json" ABSENT @DIR@/run
  COMMAND ${_s} --gait ${_d}/gait_off_terrain.json --terrain ${_d}/terrain.json --out @DIR@/run)
spot_add_cli_test(sim_gait_wrong_height EXPECT 2
  STDERR "gait_wrong_height.json: /stances/2/feet/front_left .* is not at the height of stone" ABSENT @DIR@/run
  COMMAND ${_s} --gait ${_d}/gait_wrong_height.json --terrain ${_d}/terrain.json --out @DIR@/run)
# ... and the same gait on another terrain (the default terrain's stones are elsewhere).
spot_add_cli_test(sim_gait_other_terrain EXPECT 2 STDERR "is on no stone of" ABSENT @DIR@/run
  COMMAND ${_s} --gait ${_d}/gait.json --terrain ${_h}/terrain/base.json --out @DIR@/run)
