# The spot_view CLI's contract (spot_add_cli_test: exit code, message, nothing written on
# failure). The run folder is the committed real fallen run (test/data/fell_run), copied.
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/test/data/fell_run)
set(_copy COPY ${_run}/sim.csv @DIR@/run/sim.csv ${_run}/summary.json @DIR@/run/summary.json
               ${_run}/terrain.json @DIR@/run/terrain.json ${_run}/plan.json @DIR@/run/plan.json)
spot_add_cli_test(spot_view_cli_ok EXPECT 0
  ${_copy} COMMAND $<TARGET_FILE:spot_view_cli> @DIR@/run
  STDOUT "replay.html .*samples")
spot_add_cli_test(spot_view_cli_no_folder EXPECT 2
  COMMAND $<TARGET_FILE:spot_view_cli> @DIR@/absent
  STDERR "absent: not a folder")
spot_add_cli_test(spot_view_cli_no_args EXPECT 2
  COMMAND $<TARGET_FILE:spot_view_cli>
  STDERR "dir is required")
spot_add_cli_test(spot_view_cli_missing_log EXPECT 2
  COPY ${_run}/summary.json @DIR@/run/summary.json ${_run}/terrain.json @DIR@/run/terrain.json
  COMMAND $<TARGET_FILE:spot_view_cli> @DIR@/run
  STDERR "run/sim.csv: missing" ABSENT @DIR@/run/replay.html)
spot_add_cli_test(spot_view_cli_missing_terrain EXPECT 2
  COPY ${_run}/sim.csv @DIR@/run/sim.csv ${_run}/summary.json @DIR@/run/summary.json
  COMMAND $<TARGET_FILE:spot_view_cli> @DIR@/run
  STDERR "run/terrain.json: missing" ABSENT @DIR@/run/replay.html)
# Malformed files (test/data/bad/*): each names its file and field.
foreach(_case
    "bad_column|sim.csv|sim.csv: header: missing column \"tau_front_left_knee\""
    "bad_number|sim.csv|sim.csv: line 3, column \"z\": not a number"
    "bad_status|summary.json|summary.json: /status: expected"
    "no_pit|summary.json|summary.json: /options/world/pit_floor_z: missing"
    "bad_stone|terrain.json|terrain.json: /stones/1/polygon")
  string(REPLACE "|" ";" _parts "${_case}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _file)
  list(GET _parts 2 _msg)
  set(_files sim.csv summary.json terrain.json)
  list(REMOVE_ITEM _files ${_file})
  set(_c COPY ${CMAKE_CURRENT_SOURCE_DIR}/test/data/bad/${_name}.${_file} @DIR@/run/${_file})
  foreach(_f IN LISTS _files)
    list(APPEND _c ${_run}/${_f} @DIR@/run/${_f})
  endforeach()
  spot_add_cli_test(spot_view_cli_${_name} EXPECT 2 ${_c}
    COMMAND $<TARGET_FILE:spot_view_cli> @DIR@/run
    STDERR "${_msg}" ABSENT @DIR@/run/replay.html)
endforeach()
