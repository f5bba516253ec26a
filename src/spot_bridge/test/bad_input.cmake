# Bad-input suite of spot_bridge's command-line tools (issue 15): the six nodes, spot_launch and
# spot_mcap_replay. Each case: the exact exit code (2: bad input, before any work), a message on
# stderr naming the option or file, and nothing written (spot_add_cli_test in spot_common). No
# case gets as far as a DDS participant. Included from CMakeLists.txt.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_launch $<TARGET_FILE:spot_launch>)
set(_replay $<TARGET_FILE:spot_mcap_replay>)

# Every node: the common DDS options. CLI11's own Range let NaN through (--wait-timeout nan
# waited "nan s" and exited 4); a participant id beyond the domain's ports (domain 232 has 62)
# reached Fast DDS and exited 1; an unwritable --report was found only when the node ended.
foreach(_n terrain planner trajectory controller robot recorder)
  set(_x $<TARGET_FILE:spot_${_n}_node>)
  if(_n STREQUAL "recorder")  # its --out is required
    set(_x ${_x} --out @DIR@/run.mcap)
  endif()
  spot_add_cli_test(bridge_${_n}_domain_range EXPECT 2 STDERR "--domain" COMMAND ${_x} --domain 233)
  spot_add_cli_test(bridge_${_n}_participant_id_range EXPECT 2 STDERR "--participant-id"
    COMMAND ${_x} --participant-id 120)
  spot_add_cli_test(bridge_${_n}_participant_id_domain EXPECT 2
    STDERR "--participant-id.*expected -1..62 on domain 232"
    COMMAND ${_x} --domain 232 --participant-id 70)
  spot_add_cli_test(bridge_${_n}_wait_timeout_nan EXPECT 2 STDERR "--wait-timeout.*finite"
    COMMAND ${_x} --wait-timeout nan)
  spot_add_cli_test(bridge_${_n}_wait_timeout_zero EXPECT 2 STDERR "--wait-timeout"
    COMMAND ${_x} --wait-timeout 0)
  spot_add_cli_test(bridge_${_n}_transport EXPECT 2 STDERR "--transport" COMMAND ${_x} --transport tcp)
  spot_add_cli_test(bridge_${_n}_report_unwritable EXPECT 2 STDERR "--report"
    ABSENT /proc/spot_bridge_report.json COMMAND ${_x} --report /proc/spot_bridge_report.json)
  spot_add_cli_test(bridge_${_n}_report_missing_folder EXPECT 2 STDERR "--report"
    ABSENT @DIR@/no_such/r.json COMMAND ${_x} --report @DIR@/no_such/r.json)
  spot_add_cli_test(bridge_${_n}_unknown_option EXPECT 2 STDERR "--no-such-option"
    COMMAND ${_x} --no-such-option)
endforeach()

# Each node's own numbers: NaN, infinity and out-of-range values.
set(_opts
  "planner|--plan-shrink|nan" "planner|--plan-shrink|0.5"
  "terrain|--republish-after|nan" "terrain|--republish-after|-1"
  "trajectory|--plan-shrink|nan" "trajectory|--plan-shrink|inf"
  "controller|--lead|nan" "controller|--lead|1e9" "controller|--start-time|nan"
  "robot|--time-step|nan" "robot|--time-step|0" "robot|--watchdog|inf" "robot|--watchdog-kp|nan"
  "robot|--watchdog-kd|-1" "robot|--odom-rate|nan" "robot|--odom-rate|1e6"
  "robot|--lockstep-timeout|nan" "robot|--controller-wait|nan" "robot|--control-rate|nan"
  "recorder|--decimate|0")
foreach(_o IN LISTS _opts)
  string(REPLACE "|" ";" _o "${_o}")
  list(GET _o 0 _n)
  list(GET _o 1 _flag)
  list(GET _o 2 _value)
  string(REPLACE "--" "" _name "${_flag}")
  string(REPLACE "." "p" _v "${_value}")
  set(_x $<TARGET_FILE:spot_${_n}_node>)
  if(_n STREQUAL "recorder")
    set(_x ${_x} --out @DIR@/run.mcap)
  endif()
  spot_add_cli_test(bridge_${_n}_opt_${_name}_${_v} EXPECT 2 STDERR "${_flag}" ABSENT @DIR@/run.mcap
    COMMAND ${_x} ${_flag} ${_value})
endforeach()

# The terrain node: every hostile document and terrain, named in the message, no terrain.json.
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(bridge_terrain_file_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/out/terrain.json
    COMMAND $<TARGET_FILE:spot_terrain_node> --terrain ${_h}/generic/${_n}.json --out @DIR@/out)
endforeach()
foreach(_n IN LISTS SPOT_HOSTILE_TERRAINS)
  spot_add_cli_test(bridge_terrain_file_${_n} EXPECT 2 STDERR "${SPOT_HOSTILE_TERRAIN_RE_${_n}}"
    ABSENT @DIR@/out/terrain.json
    COMMAND $<TARGET_FILE:spot_terrain_node> --terrain ${_h}/terrain/${_n}.json --out @DIR@/out)
endforeach()

# spot_launch: the description, its options and the run folder, all checked before the folder
# is made (it used to create --out/nodes before reading the description).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/slash.json
  "{\"nodes\": [{\"name\": \"a\", \"executable\": \"/bin/true\"}]}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/twice.json
  "{\"nodes\": [{\"name\": \"a\", \"executable\": \"spot_terrain_node\"}, {\"name\": \"a\", \"executable\": \"spot_planner_node\"}]}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/no_exe.json
  "{\"nodes\": [{\"name\": \"a\", \"executable\": \"spot_no_such_node\"}]}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/bad_type.json
  "{\"nodes\": [{\"name\": \"a\", \"executable\": \"spot_terrain_node\", \"required\": \"yes\"}]}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/restarts.json
  "{\"nodes\": [{\"name\": \"a\", \"executable\": \"spot_terrain_node\", \"restart\": true, \"max_restarts\": 1000}]}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/launch_cases/empty_nodes.json "{\"nodes\": []}")
set(_lc ${CMAKE_CURRENT_BINARY_DIR}/launch_cases)
set(_ld --launch-dir ${CMAKE_CURRENT_SOURCE_DIR}/launch --bin-dir $<TARGET_FILE_DIR:spot_launch>)
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(bridge_launch_description_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/run
    COMMAND ${_launch} ${_h}/generic/${_n}.json ${_ld} --out @DIR@/run)
endforeach()
foreach(_c "slash|executable: a bare program name" "twice|name: 'a' twice" "no_exe|no executable"
           "bad_type|/nodes/0/required: expected true or false" "restarts|/nodes/0/max_restarts: expected an integer" "empty_nodes|/nodes must be a non-empty array")
  string(REPLACE "|" ";" _c "${_c}")
  list(GET _c 0 _n)
  list(GET _c 1 _re)
  spot_add_cli_test(bridge_launch_description_${_n} EXPECT 2 STDERR "${_re}" ABSENT @DIR@/run
    COMMAND ${_launch} ${_lc}/${_n}.json ${_ld} --out @DIR@/run)
endforeach()
spot_add_cli_test(bridge_launch_description_missing EXPECT 2 STDERR "no_such_launch.json" ABSENT @DIR@/run
  COMMAND ${_launch} no_such_launch ${_ld} --out @DIR@/run)
spot_add_cli_test(bridge_launch_terrain_missing EXPECT 2 STDERR "--terrain: no such file" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --terrain @DIR@/no_such_terrain.json --out @DIR@/run)
spot_add_cli_test(bridge_launch_terrain_not_a_file EXPECT 2 STDERR "--terrain: not a regular file '/dev/null'"
  ABSENT @DIR@/run COMMAND ${_launch} pipeline ${_ld} --terrain /dev/null --out @DIR@/run)
spot_add_cli_test(bridge_launch_terrain_folder EXPECT 2 STDERR "--terrain: not a regular file" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --terrain @DIR@ --out @DIR@/run)
spot_add_cli_test(bridge_launch_kill_malformed EXPECT 2 STDERR "--kill" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --kill planner --out @DIR@/run)
spot_add_cli_test(bridge_launch_kill_nan EXPECT 2 STDERR "--kill" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --kill planner:nan --out @DIR@/run)
spot_add_cli_test(bridge_launch_kill_unknown_node EXPECT 2 STDERR "--kill: no node named 'nobody'"
  ABSENT @DIR@/run COMMAND ${_launch} pipeline ${_ld} --kill nobody:1 --out @DIR@/run)
spot_add_cli_test(bridge_launch_shutdown_timeout_nan EXPECT 2 STDERR "--shutdown-timeout" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --shutdown-timeout nan --out @DIR@/run)
spot_add_cli_test(bridge_launch_domain EXPECT 2 STDERR "--domain" ABSENT @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --domain 233 --out @DIR@/run)
spot_add_cli_test(bridge_launch_out_missing EXPECT 2 STDERR "--out" COMMAND ${_launch} pipeline ${_ld})
spot_add_cli_test(bridge_launch_out_is_file EXPECT 2 STDERR "--out: .*not a folder" KEEP @DIR@/run
  COMMAND ${_launch} pipeline ${_ld} --out @DIR@/run)
spot_add_cli_test(bridge_launch_out_not_a_run EXPECT 2 STDERR "--out: .*not a previous run"
  KEEP @DIR@/run/notes.txt COMMAND ${_launch} pipeline ${_ld} --out @DIR@/run)
spot_add_cli_test(bridge_launch_out_unwritable EXPECT 2 STDERR "--out" ABSENT /proc/spot_launch_run
  COMMAND ${_launch} pipeline ${_ld} --out /proc/spot_launch_run)

# spot_mcap_replay: not an MCAP, truncated, missing; no output folder left.
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(bridge_mcap_replay_${_n} EXPECT 2 STDERR "${_n}.json" ABSENT @DIR@/out
    COMMAND ${_replay} ${_h}/generic/${_n}.json --out @DIR@/out)
endforeach()
spot_add_cli_test(bridge_mcap_replay_missing EXPECT 2 STDERR "no_such.mcap" ABSENT @DIR@/out
  COMMAND ${_replay} @DIR@/no_such.mcap --out @DIR@/out)
spot_add_cli_test(bridge_mcap_replay_directory EXPECT 2 STDERR "mcap" ABSENT @DIR@/out
  COMMAND ${_replay} ${_h} --out @DIR@/out)
