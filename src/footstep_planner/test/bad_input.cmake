# Bad-input suite of footstep_plan (issue 15): exit code, message on stderr, no output written,
# nothing clobbered (spot_add_cli_test in spot_common). Included from CMakeLists.txt.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_fp $<TARGET_FILE:footstep_plan>)
set(_base ${SPOT_HOSTILE_BASE_TERRAIN})

# Every hostile terrain: exit 2 naming the file and the problem; plan.json and plan.svg neither
# written nor (when they exist) clobbered.
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(fp_terrain_${_n} EXPECT 2 STDERR "${_n}.json: " KEEP @DIR@/plan.json
    ABSENT @DIR@/plan.svg
    COMMAND ${_fp} --terrain ${_h}/generic/${_n}.json --out @DIR@/plan.json --svg @DIR@/plan.svg)
endforeach()
foreach(_n IN LISTS SPOT_HOSTILE_TERRAINS)
  spot_add_cli_test(fp_terrain_${_n} EXPECT 2 STDERR "${_n}.json: ${SPOT_HOSTILE_TERRAIN_RE_${_n}}"
    KEEP @DIR@/plan.json ABSENT @DIR@/plan.svg
    COMMAND ${_fp} --terrain ${_h}/terrain/${_n}.json --out @DIR@/plan.json --svg @DIR@/plan.svg)
endforeach()
spot_add_cli_test(fp_terrain_missing EXPECT 2 STDERR "none.json: cannot open terrain file"
  ABSENT @DIR@/plan.json COMMAND ${_fp} --terrain @DIR@/none.json --out @DIR@/plan.json)
spot_add_cli_test(fp_terrain_folder EXPECT 2 STDERR "it is a directory"
  ABSENT @DIR@/plan.json COMMAND ${_fp} --terrain @DIR@ --out @DIR@/plan.json)
spot_add_cli_test(fp_terrain_dev_zero EXPECT 2 STDERR "/dev/zero: terrain file holds more than the limit"
  ABSENT @DIR@/plan.json COMMAND ${_fp} --terrain /dev/zero --out @DIR@/plan.json)

# Every numeric option out of its documented range (exit 2 naming it, before any work).
set(_c ${_fp} --terrain ${_base} --out @DIR@/plan.json)
function(bad_option option values re)
  set(_i 0)
  foreach(_v IN LISTS values)
    string(MAKE_C_IDENTIFIER "fp_opt_${option}_${_i}" _id)
    spot_add_cli_test(${_id} EXPECT 2 STDERR "${re}" KEEP @DIR@/plan.json
      COMMAND ${_c} ${option} ${_v})
    math(EXPR _i "${_i} + 1")
  endforeach()
endfunction()
set(_len "0;-1;nan;inf;-inf;1e308;10.5;abc")
bad_option(--step "${_len}" "--step|step")
bad_option(--sprawl-x "${_len}" "--sprawl-x|sprawl_x")
bad_option(--sprawl-y "${_len}" "--sprawl-y|sprawl_y")
bad_option(--lr-margin "nan;inf;-inf;10.5;-10.5;abc" "--lr-margin|lr_margin")
bad_option(--sq-weight "-1;nan;inf;1e7" "--sq-weight|sq_weight")
bad_option(--max-visits "0;-1;17;1.5;abc;99999999999" "--max-visits|max_visits")
bad_option(--min-separation "-1;nan;inf;10.5" "--min-separation|min_separation")
bad_option(--foot-margin "-1;nan;inf;10.5" "--foot-margin|foot_margin")
bad_option(--max-step-up "-1;nan;inf;10.5" "--max-step-up|max_step_up")
bad_option(--max-search-checks "-1;20000000;abc" "--max-search-checks|max_search_checks")
bad_option(--max-rounded-paths "0;-1;200000" "--max-rounded-paths|max_rounded_paths")
bad_option(--max-rounding-trials "0;-1;2000000" "--max-rounding-trials|max_rounding_trials")
bad_option(--seed "-1;1.5;abc;-5" "--seed")
bad_option(--time-limit "0;-1;nan;inf;1e7;abc" "--time-limit|time_limit")
bad_option(--max-stones "0;-1;2000000;abc" "--max-stones")
bad_option(--heading "up;+z;''" "--heading")
bad_option(--cost "time;''" "--cost")
bad_option(--mode "fast;''" "--mode")
spot_add_cli_test(fp_cbc_only_without_exact EXPECT 2 STDERR "--cbc-only needs --mode exact"
  ABSENT @DIR@/plan.json COMMAND ${_c} --cbc-only)
spot_add_cli_test(fp_unknown_option EXPECT 2 STDERR "--frobnicate" ABSENT @DIR@/plan.json
  COMMAND ${_c} --frobnicate)
spot_add_cli_test(fp_no_out EXPECT 2 STDERR "--out" COMMAND ${_fp} --terrain ${_base})

# Huge stone counts: refused before the graph is built (10^5 stones never finished, issue 15).
add_test(NAME fp_make_big_terrains COMMAND sh -c
  "$<TARGET_FILE:terrain_io::terrain_gen> --out ${CMAKE_CURRENT_BINARY_DIR}/big_2100.json --rows 21 --cols 100 && $<TARGET_FILE:terrain_io::terrain_gen> --out ${CMAKE_CURRENT_BINARY_DIR}/big_100000.json --rows 250 --cols 400")
set_tests_properties(fp_make_big_terrains PROPERTIES FIXTURES_SETUP fp_big_terrains)
spot_add_cli_test(fp_stones_2100 EXPECT 2 STDERR "big_2100.json: 2100 stones, more than --max-stones 2000"
  ABSENT @DIR@/plan.json TIMEOUT 30
  COMMAND ${_fp} --terrain ${CMAKE_CURRENT_BINARY_DIR}/big_2100.json --out @DIR@/plan.json)
spot_add_cli_test(fp_stones_100000 EXPECT 2 STDERR "100000 stones, more than --max-stones 2000"
  ABSENT @DIR@/plan.json TIMEOUT 60
  COMMAND ${_fp} --terrain ${CMAKE_CURRENT_BINARY_DIR}/big_100000.json --out @DIR@/plan.json
    --time-limit 5)
set_tests_properties(fp_stones_2100 fp_stones_100000 PROPERTIES FIXTURES_REQUIRED fp_big_terrains)

# Outputs that cannot be written: exit 2 before the work; plan.json is never written when
# plan.svg cannot be (issue 15: it was, with exit 2 after).
set(_p ${_fp} --terrain ${_base} --max-visits 4)  # the base terrain needs steps within a stone
spot_add_cli_test(fp_out_missing_folder EXPECT 2 STDERR "--out: cannot write: the folder .* does not exist"
  COMMAND ${_p} --out @DIR@/no/plan.json)
spot_add_cli_test(fp_out_is_folder EXPECT 2 STDERR "--out: cannot write: it is a directory"
  COMMAND ${_p} --out @DIR@)
spot_add_cli_test(fp_out_in_proc EXPECT 2 STDERR "--out" COMMAND ${_p} --out /proc/version/plan.json)
spot_add_cli_test(fp_svg_missing_folder EXPECT 2 STDERR "--svg: cannot write: the folder"
  ABSENT @DIR@/plan.json COMMAND ${_p} --out @DIR@/plan.json --svg @DIR@/no/plan.svg)
spot_add_cli_test(fp_svg_is_folder EXPECT 2 STDERR "--svg: cannot write: it is a directory"
  KEEP @DIR@/plan.json COMMAND ${_p} --out @DIR@/plan.json --svg @DIR@)
spot_add_cli_test(fp_svg_same_as_out EXPECT 2 STDERR "--svg is the same file as --out"
  KEEP @DIR@/plan.json COMMAND ${_p} --out @DIR@/plan.json --svg @DIR@/./plan.json)
spot_add_cli_test(fp_svg_empty EXPECT 2 STDERR "--svg" ABSENT @DIR@/plan.json
  COMMAND ${_p} --out @DIR@/plan.json --svg "")
spot_add_cli_test(fp_out_is_terrain EXPECT 2 STDERR "--out is the same file as the input --terrain"
  COPY ${_base} @DIR@/t.json KEEP @DIR@/t.json
  COMMAND ${_fp} --terrain @DIR@/t.json --out @DIR@/t.json)
spot_add_cli_test(fp_svg_is_terrain EXPECT 2 STDERR "--svg is the same file as the input --terrain"
  COPY ${_base} @DIR@/t.json KEEP @DIR@/t.json ABSENT @DIR@/plan.json
  COMMAND ${_fp} --terrain @DIR@/t.json --out @DIR@/plan.json --svg @DIR@/t.json)
spot_add_cli_test(fp_out_full_disk EXPECT 2 STDERR "No space left on device"
  TMPFS 256k KEEP @DIR@/full/plan.json ABSENT @DIR@/full/plan.svg
  COMMAND ${_p} --out @DIR@/full/plan.json --svg @DIR@/full/plan.svg)
spot_add_cli_test(fp_svg_full_disk EXPECT 2 STDERR "plan.svg: cannot write .*No space left on device"
  TMPFS 256k ABSENT @DIR@/plan.json KEEP @DIR@/full/plan.svg
  COMMAND ${_p} --out @DIR@/plan.json --svg @DIR@/full/plan.svg)
# The base terrain plans (exit 0, both files): the positive control of the cases above.
spot_add_cli_test(fp_base_ok EXPECT 0 STDOUT "wrote .*plan.json and .*plan.svg"
  COMMAND ${_p} --out @DIR@/plan.json --svg @DIR@/plan.svg)
