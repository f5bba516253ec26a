# Bad-input suite of spot_pipeline (issue 15): exit code, message on stderr, the output folder
# not created or left as it was (spot_add_cli_test in spot_common). Included from CMakeLists.txt.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_p $<TARGET_FILE:spot_pipeline_cli>)
set(_d ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
set(_fast --terrain ${_d}/unreachable_terrain.json --quiet)

# Terrains: every generic hostile document and every hostile terrain.
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(pipeline_terrain_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/run
    COMMAND ${_p} --terrain ${_h}/generic/${_n}.json --out @DIR@/run)
endforeach()
foreach(_n IN LISTS SPOT_HOSTILE_TERRAINS)
  spot_add_cli_test(pipeline_terrain_${_n} EXPECT 2 STDERR "${SPOT_HOSTILE_TERRAIN_RE_${_n}}" ABSENT @DIR@/run
    COMMAND ${_p} --terrain ${_h}/terrain/${_n}.json --out @DIR@/run)
endforeach()
spot_add_cli_test(pipeline_terrain_missing EXPECT 2 STDERR "no_such_terrain.json" ABSENT @DIR@/run
  COMMAND ${_p} --terrain @DIR@/no_such_terrain.json --out @DIR@/run)
spot_add_cli_test(pipeline_terrain_bad_polygon EXPECT 2 STDERR "bad_terrain.json.*/stones/1/polygon" ABSENT @DIR@/run
  COMMAND ${_p} --terrain ${_d}/bad_terrain.json --out @DIR@/run)
spot_add_cli_test(pipeline_max_stones EXPECT 2 STDERR "more than --max-stones 1" ABSENT @DIR@/run
  COMMAND ${_p} ${_fast} --max-stones 1 --out @DIR@/run)
spot_add_cli_test(pipeline_urdf_missing EXPECT 2 STDERR "no_such.urdf" ABSENT @DIR@/run
  COMMAND ${_p} ${_fast} --urdf @DIR@/no_such.urdf --out @DIR@/run)
spot_add_cli_test(pipeline_urdf_not_xml EXPECT 2 STDERR "URDF|urdf" ABSENT @DIR@/run
  COMMAND ${_p} ${_fast} --urdf ${_d}/unreachable_terrain.json --out @DIR@/run)

# Options: every number finite and in its documented range, before any work.
set(_opts
  "step_zero|--step|0" "step_nan|--step|nan" "sprawl_huge|--sprawl-y|1e9" "lr_margin_nan|--lr-margin|nan"
  "time_limit_negative|--time-limit|-1" "knots_huge|--knots|1000000000" "knots_small|--knots|3"
  "duration_huge|--duration|1e9" "duration_nan|--duration|nan" "mu_huge|--mu|1e9"
  "plan_shrink_huge|--plan-shrink|1e9" "plan_shrink_nan|--plan-shrink|nan"
  "torque_limit_nan|--torque-limit|nan" "torque_limit_huge|--torque-limit|1e9"
  "kp_huge|--kp|1e300" "kd_inf|--kd|inf" "rate_huge|--rate|1e9" "rate_tiny|--rate|0.001"
  "sim_mu_huge|--sim-mu|1e9" "latency_huge|--command-latency|1e9" "iterations_huge|--iterations|1000000000"
  "encoder_noise_huge|--encoder-noise|1e9" "gyro_bias_huge|--gyro-bias|1e9"
  "contact_threshold_huge|--contact-threshold|1e12" "payload_huge|--payload-mass|1e9"
  "random_push_huge|--random-push|1e12" "random_push_duration_huge|--random-push-duration|1e9"
  "terrain_error_huge|--terrain-error|1e9" "terrain_error_nan|--terrain-error|nan"
  "terrain_error_seed_negative|--terrain-error-seed|-1" "sensor_seed_negative|--sensor-seed|-1"
  "heading|--heading|+z" "tracker|--tracker|wcb" "preferred_com_margins_huge|--preferred-com-margins|0.07,5"
  "preferred_com_margins_nan|--preferred-com-margins|nan")
foreach(_o IN LISTS _opts)
  string(REPLACE "|" ";" _o "${_o}")
  list(GET _o 0 _name)
  list(GET _o 1 _flag)
  list(GET _o 2 _value)
  string(REPLACE "--" "" _field "${_flag}")
  string(REPLACE "-" "[-_ ]" _field "${_field}")
  spot_add_cli_test(pipeline_opt_${_name} EXPECT 2 STDERR "${_field}" ABSENT @DIR@/run
    COMMAND ${_p} ${_fast} ${_flag} ${_value} --out @DIR@/run)
endforeach()
spot_add_cli_test(pipeline_opt_payload_offset_huge EXPECT 2 STDERR "--payload-offset" ABSENT @DIR@/run
  COMMAND ${_p} ${_fast} --payload-offset 1e9,0,0 --out @DIR@/run)
spot_add_cli_test(pipeline_opt_push_huge EXPECT 2 STDERR "--push" ABSENT @DIR@/run
  COMMAND ${_p} ${_fast} --push 0,1,1e12,0,0 --out @DIR@/run)

# The output folder: refused when it is a file, a folder that is not a run, or unwritable; the
# refusal leaves it as it was.
spot_add_cli_test(pipeline_out_is_file EXPECT 2 STDERR "--out: .*not a folder" KEEP @DIR@/run
  COMMAND ${_p} ${_fast} --out @DIR@/run)
spot_add_cli_test(pipeline_out_not_a_run EXPECT 2 STDERR "not a previous run" KEEP @DIR@/run/notes.txt
  COMMAND ${_p} ${_fast} --out @DIR@/run)
spot_add_cli_test(pipeline_out_under_file EXPECT 2 STDERR "--out" KEEP @DIR@/file
  COMMAND ${_p} ${_fast} --out @DIR@/file/run)
spot_add_cli_test(pipeline_out_unwritable EXPECT 2 STDERR "--out" ABSENT /proc/spot_pipeline_run
  COMMAND ${_p} ${_fast} --out /proc/spot_pipeline_run)
spot_add_cli_test(pipeline_out_dot EXPECT 2 STDERR "--out" COMMAND ${_p} ${_fast} --out @DIR@/.)
# --course (a built-in course that turns)
spot_add_cli_test(pipeline_course_unknown EXPECT 2 STDERR "--course" ABSENT @DIR@/run
  COMMAND ${_p} --course Z --out @DIR@/run)
spot_add_cli_test(pipeline_course_and_terrain EXPECT 2 STDERR "--course excludes --terrain|--terrain excludes --course"
  ABSENT @DIR@/run COMMAND ${_p} ${_fast} --course L --out @DIR@/run)
spot_add_cli_test(pipeline_course_seed_alone EXPECT 2 STDERR "--course-seed requires --course"
  ABSENT @DIR@/run COMMAND ${_p} --course-seed 3 --out @DIR@/run)
spot_add_cli_test(pipeline_course_seed_negative EXPECT 2 STDERR "--course-seed"
  ABSENT @DIR@/run COMMAND ${_p} --course L --course-seed -1 --out @DIR@/run)
# The built-in L course: Spot arrives (exit 0; about 100 s of walk, ~10 s of simulation).
spot_add_cli_test(pipeline_course_L_arrives EXPECT 0 STDOUT "Spot ARRIVED"
  TIMEOUT 300 COMMAND ${_p} --course L --quiet --out @DIR@/run)
# A failed stage is a result, not an error: exit 3, and the folder says why.
spot_add_cli_test(pipeline_no_plan EXPECT 3 STDOUT "stage 'plan' failed"
  COMMAND ${_p} ${_fast} --out @DIR@/run)
# A full disk while the run writes (issue 15: "on a full disk no summary.json is written"): exit
# 2, the previous run in the folder left whole (its summary.json kept, no plan.json beside it).
spot_add_cli_test(pipeline_out_full_disk EXPECT 2 STDERR "No space left on device"
  TMPFS 64k KEEP @DIR@/full/run/summary.json ABSENT @DIR@/full/run/plan.json
  COMMAND ${_p} --quiet --out @DIR@/full/run)
