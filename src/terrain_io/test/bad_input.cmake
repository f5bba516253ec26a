# Bad-input suite of terrain_gen, octomap_to_terrain and terrain_to_octomap (issue 15): each case
# asserts the exit code, the message on stderr, that no output was written and that nothing was
# clobbered (spot_add_cli_test in spot_common). Included from CMakeLists.txt with BUILD_TESTING.
spot_write_hostile_inputs(${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_gen $<TARGET_FILE:terrain_gen>)
set(_o2t $<TARGET_FILE:octomap_to_terrain>)
set(_t2o $<TARGET_FILE:terrain_to_octomap>)
set(_valid_bt ${CMAKE_CURRENT_BINARY_DIR}/octomap_files/valid.bt)

# bad_values(prefix "cmd;args" option "v1;v2" regex): one exit-2 case per value, the output
# must neither appear nor be clobbered (an existing output is kept).
function(bad_values prefix cmd option values re)
  set(_i 0)
  foreach(_v IN LISTS values)
    string(MAKE_C_IDENTIFIER "${option}_${_i}" _id)
    spot_add_cli_test(${prefix}_${_id} EXPECT 2 STDERR "${re}"
      KEEP @DIR@/out.json
      COMMAND ${cmd} ${option} ${_v})
    math(EXPR _i "${_i} + 1")
  endforeach()
endfunction()

# Outputs that cannot be written: each exits 2 before any work, writes and clobbers nothing.
#   bad_outputs(prefix "cmd;args without --out" out_option extension [input_file])
function(bad_outputs prefix cmd out ext)
  spot_add_cli_test(${prefix}_out_missing_folder EXPECT 2 STDERR "${out}: cannot write: the folder .* does not exist"
    COMMAND ${cmd} ${out} @DIR@/no_such_dir/x.${ext})
  spot_add_cli_test(${prefix}_out_is_folder EXPECT 2 STDERR "${out}: cannot write: it is a directory|must end in"
    COMMAND ${cmd} ${out} @DIR@)
  spot_add_cli_test(${prefix}_out_under_a_file EXPECT 2 STDERR "is not a folder"
    KEEP @DIR@/file COMMAND ${cmd} ${out} @DIR@/file/x.${ext})
  spot_add_cli_test(${prefix}_out_empty EXPECT 2 STDERR "${out}|no file name"
    COMMAND ${cmd} ${out} "")
  spot_add_cli_test(${prefix}_out_in_proc EXPECT 2 STDERR "${out}"
    COMMAND ${cmd} ${out} /proc/version/x.${ext})
  # A full disk: a filled tmpfs. The old output stays as it was; no temporary is left.
  spot_add_cli_test(${prefix}_out_full_disk EXPECT 2 STDERR "No space left on device"
    TMPFS 256k KEEP @DIR@/full/out.${ext}
    COMMAND ${cmd} ${out} @DIR@/full/out.${ext})
endfunction()

# ---- terrain_gen
set(_g ${_gen} --out @DIR@/out.json)
bad_values(tg "${_g}" --rows "0;-1;1e9;abc;1.5;2000000;''" "rows|--rows")
bad_values(tg "${_g}" --cols "1;0;-3;abc;99999999999" "cols|--cols")
bad_values(tg "${_g}" --stone-size "0;-0.4;nan;inf;-inf;1e309;abc" "stone_size|--stone-size")
bad_values(tg "${_g}" --gap "-0.1;nan;inf;1e309" "gap|--gap")
bad_values(tg "${_g}" --rotation-deg "-1;91;nan;inf" "max_rotation_deg|--rotation-deg")
bad_values(tg "${_g}" --jitter "1;-0.1;nan;inf" "size_jitter|--jitter")
bad_values(tg "${_g}" --missing "1.5;-0.01;nan;inf" "missing_probability|--missing")
bad_values(tg "${_g}" --heights "-0.1;1001;nan;inf" "max_height|--heights")
bad_values(tg "${_g}" --shrink "-0.1;nan;inf;0.3" "shrink|--shrink|start")
bad_values(tg "${_g}" --seed "-1;abc;1.5;-5" "seed|--seed")
bad_values(tg "${_g}" --kind "spiral;''" "kind|--kind")
bad_values(tg_default "${_g};--kind;default" --shrink "-1;nan;inf;0.35" "shrink|start")
# rows x cols beyond the documented 10^6 stones
spot_add_cli_test(tg_too_many_stones EXPECT 2 STDERR "rows \\* cols = 4000000 must be <= 1000000"
  ABSENT @DIR@/out.json COMMAND ${_g} --rows 2000 --cols 2000)
# --family (issue 11's benchmark families)
spot_add_cli_test(tg_family_unknown EXPECT 2 STDERR "--family" ABSENT @DIR@/out.json
  COMMAND ${_g} --family spiral)
spot_add_cli_test(tg_family_and_kind EXPECT 2 STDERR "--family and --kind exclude each other"
  ABSENT @DIR@/out.json COMMAND ${_g} --family field --kind grid)
spot_add_cli_test(tg_family_too_many_stones EXPECT 2 STDERR "rows \\* cols must be <= 100000"
  ABSENT @DIR@/out.json COMMAND ${_g} --family field --rows 1000 --cols 1000)
bad_values(tg_family "${_g};--family;field" --rows "0;-1;1001;abc" "rows")
bad_values(tg_family "${_g};--family;field" --shrink "-1;nan;inf" "shrink")
# --course (issue 16's turning courses)
spot_add_cli_test(tg_course_unknown EXPECT 2 STDERR "--course" ABSENT @DIR@/out.json
  COMMAND ${_g} --course Z)
spot_add_cli_test(tg_course_and_family EXPECT 2 STDERR "--course excludes --kind and --family"
  ABSENT @DIR@/out.json COMMAND ${_g} --course L --family narrow)
spot_add_cli_test(tg_course_rows EXPECT 2 STDERR "--course takes no --rows/--cols"
  ABSENT @DIR@/out.json COMMAND ${_g} --course L --rows 3)
bad_values(tg_course "${_g};--course;L" --shrink "-1;nan;inf;0.5" "shrink|start")
spot_add_cli_test(tg_unknown_option EXPECT 2 STDERR "frobnicate" ABSENT @DIR@/out.json
  COMMAND ${_g} --frobnicate 1)
spot_add_cli_test(tg_no_out EXPECT 2 STDERR "--out" COMMAND ${_gen} --kind grid)
bad_outputs(tg "${_gen}" --out json)

# ---- terrain_to_octomap: every generic hostile document and every bad stone file as --terrain
set(_t ${_t2o} --out @DIR@/out.bt)
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(t2o_terrain_${_n} EXPECT 2 STDERR "${_n}.json: " ABSENT @DIR@/out.bt
    COMMAND ${_t} --terrain ${_h}/generic/${_n}.json)
endforeach()
foreach(_n IN LISTS SPOT_HOSTILE_STONE_FILES)
  spot_add_cli_test(t2o_stones_${_n} EXPECT 2 STDERR "${SPOT_HOSTILE_TERRAIN_RE_${_n}}"
    ABSENT @DIR@/out.bt COMMAND ${_t} --terrain ${_h}/terrain/${_n}.json)
endforeach()
spot_add_cli_test(t2o_terrain_missing EXPECT 2 STDERR "cannot open terrain file: No such file"
  ABSENT @DIR@/out.bt COMMAND ${_t} --terrain @DIR@/none.json)
spot_add_cli_test(t2o_terrain_is_folder EXPECT 2 STDERR "it is a directory"
  ABSENT @DIR@/out.bt COMMAND ${_t} --terrain @DIR@)
spot_add_cli_test(t2o_terrain_dev_zero EXPECT 2 STDERR "/dev/zero: terrain file holds more than the limit of 64 MiB"
  ABSENT @DIR@/out.bt COMMAND ${_t} --terrain /dev/zero)
set(_tb ${_t2o} --terrain ${SPOT_HOSTILE_BASE_TERRAIN} --out @DIR@/out.bt)
bad_values(t2o "${_tb}" --resolution "0;-0.02;nan;inf;0.0005;1.5;abc" "resolution")
bad_values(t2o "${_tb}" --noise "-0.01;nan;inf" "noise_stddev")
bad_values(t2o "${_tb}" --floor-depth "-1;nan;inf" "floor_depth")
bad_values(t2o "${_tb}" --prism-depth "0;-1;nan;inf" "prism_depth")
bad_values(t2o "${_tb}" --border "-1;nan;inf;1e9" "border|columns|key range")
bad_values(t2o "${_tb}" --seed "-1;x" "seed")
# Resolution against extent: 0.001 m (the documented minimum) over the 3.4 m x 1.2 m base
# terrain would need ~30 GB (issue 15 measured 9 GB in 60 s before giving up): refused at once.
spot_add_cli_test(t2o_resolution_memory EXPECT 2
  STDERR "would need about [0-9.e+]+ MiB of memory at resolution 0.001 m, more than the limit of 2048 MiB"
  ABSENT @DIR@/out.bt TIMEOUT 20
  COMMAND ${_tb} --resolution 0.001)
spot_add_cli_test(t2o_bad_extension EXPECT 2 STDERR "must end in .bt or .ot"
  COMMAND ${_t2o} --terrain ${SPOT_HOSTILE_BASE_TERRAIN} --out @DIR@/out.txt ABSENT @DIR@/out.txt)
spot_add_cli_test(t2o_out_is_input EXPECT 2 STDERR "--out is the same file as the input --terrain"
  COPY ${SPOT_HOSTILE_BASE_TERRAIN} @DIR@/t.bt KEEP @DIR@/t.bt
  COMMAND ${_t2o} --terrain @DIR@/t.bt --out @DIR@/t.bt)
bad_outputs(t2o "${_t2o};--terrain;${SPOT_HOSTILE_BASE_TERRAIN}" --out bt)

# ---- octomap_to_terrain: every generic hostile document as --in, bad options, bad outputs
set(_o ${_o2t} --out @DIR@/out.json)
foreach(_n IN LISTS SPOT_HOSTILE_GENERIC)
  spot_add_cli_test(o2t_in_${_n} EXPECT 2 STDERR "${_n}.json: " ABSENT @DIR@/out.json
    COMMAND ${_o} --in ${_h}/generic/${_n}.json)
endforeach()
spot_add_cli_test(o2t_in_dev_zero EXPECT 2 STDERR "/dev/zero: " ABSENT @DIR@/out.json
  COMMAND ${_o} --in /dev/zero)
spot_add_cli_test(o2t_in_folder EXPECT 2 STDERR "it is a directory" ABSENT @DIR@/out.json
  COMMAND ${_o} --in @DIR@)
set(_ob ${_o2t} --in ${_valid_bt} --out @DIR@/out.json)
bad_values(o2t "${_ob}" --margin "-0.01;nan;inf" "margin")
bad_values(o2t "${_ob}" --max-step "0;-1;nan;inf" "max_step")
bad_values(o2t "${_ob}" --max-deviation "0;nan;inf" "max_deviation")
bad_values(o2t "${_ob}" --max-slope "-1;90;95;nan" "max_slope")
bad_values(o2t "${_ob}" --min-area "-1;nan;inf" "min_stone_area")
bad_values(o2t "${_ob}" --min-region-area "-1;nan;inf" "min_region_area")
bad_values(o2t "${_ob}" --concavity-cells "-1;nan;inf" "concavity_cells")
bad_values(o2t "${_ob}" --min-z "nan;abc" "min_z|--min-z")
spot_add_cli_test(o2t_z_limits_reversed EXPECT 2 STDERR "min_z <= max_z" KEEP @DIR@/out.json
  COMMAND ${_ob} --min-z 1 --max-z 0)
set(_start --start-left -0.02,0.05 --start-right -0.02,-0.05)
foreach(_g "nan,0,1,1" "1e400,0,1,1" "0,0,1" "0,0,1,1,2" "a,b,c,d" "1,1,1,2")
  string(MAKE_C_IDENTIFIER "${_g}" _id)
  spot_add_cli_test(o2t_goal_${_id} EXPECT 2 STDERR "--goal" KEEP @DIR@/out.json
    COMMAND ${_ob} ${_start} --goal ${_g})
endforeach()
spot_add_cli_test(o2t_start_without_goal EXPECT 2 STDERR "goal" KEEP @DIR@/out.json
  COMMAND ${_ob} ${_start})
spot_add_cli_test(o2t_out_is_input EXPECT 2 STDERR "--out is the same file as the input --in"
  COPY ${_valid_bt} @DIR@/v.bt KEEP @DIR@/v.bt COMMAND ${_o2t} --in @DIR@/v.bt --out @DIR@/v.bt)
bad_outputs(o2t "${_o2t};--in;${_valid_bt}" --out json)
# The octomap_to_terrain cases read the fixture's valid.bt.
get_property(_tests DIRECTORY PROPERTY TESTS)
foreach(_t IN LISTS _tests)
  if(_t MATCHES "^o2t_")
    set_tests_properties(${_t} PROPERTIES FIXTURES_REQUIRED octomap_files)
  endif()
endforeach()
