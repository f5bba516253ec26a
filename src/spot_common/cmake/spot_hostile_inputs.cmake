# spot_write_hostile_inputs(dir)
#   Writes the workspace's bad-input test documents into dir (at configure time) and sets, in the
#   caller's scope:
#     SPOT_HOSTILE_GENERIC        names of files in dir/generic/ that no JSON reader may accept:
#                                 empty, not JSON, truncated, NaN/Infinity/1e400, 10^5-deep
#                                 nesting, invalid UTF-8, wrong top-level types, trailing
#                                 garbage, a 70 MB sparse file (over the 64 MiB input limit)
#     SPOT_HOSTILE_TERRAINS       names of terrain files in dir/terrain/ that terrain_io's reader
#                                 rejects, with SPOT_HOSTILE_TERRAIN_RE_<name> a regular
#                                 expression of the message
#     SPOT_HOSTILE_STONE_FILES    the subset that the stone-file reader rejects too (the others
#                                 break only the start/goal rules)
#     SPOT_HOSTILE_BASE_TERRAIN   dir/terrain/base.json, a valid terrain (stones start, s1, s2,
#                                 goal; the front feet start at (0.3, +-0.17))
#     SPOT_HOSTILE_PLANS          names of plan files in dir/plan/ that are well-formed JSON but
#                                 wrong for the base terrain or malformed, with
#                                 SPOT_HOSTILE_PLAN_RE_<name>
#   Also dir/plan/base.json, a plan on the base terrain in footstep_plan's format.
include_guard(GLOBAL)

function(spot_write_hostile_inputs dir)
  set(g ${dir}/generic)
  file(MAKE_DIRECTORY ${g} ${dir}/terrain ${dir}/plan)
  set(names "")
  macro(generic name text)
    file(WRITE ${g}/${name}.json "${text}")
    list(APPEND names ${name})
  endmacro()
  generic(empty "")
  generic(whitespace "  \n\t\n")
  generic(not_json "hello world")
  generic(truncated [=[{"stones": [{"name": "a", "polygon": [[0, 0], [1]=])
  generic(nan [=[{"stones": NaN}]=])
  generic(infinity [=[{"stones": [Infinity]}]=])
  generic(overflow [=[{"stones": [1e400]}]=])
  generic(top_array "[]")
  generic(top_number "42")
  generic(top_null "null")
  generic(top_string [=["stones"]=])
  generic(top_empty_object "{}")
  generic(trailing_garbage "{} x")
  generic(two_documents "{}{}")
  generic(single_quotes "{'stones': []}")
  generic(comment [=[{"stones": [] /* c */}]=])
  generic(unclosed_string [=[{"stones": "abc]=])
  string(ASCII 255 ff)
  generic(bad_utf8 "{\"stones\": \"${ff}\"}")
  string(REPEAT "[" 100000 open)
  string(REPEAT "]" 100000 close)
  generic(deep_nesting "${open}${close}")
  generic(deep_unclosed "${open}")
  string(REPEAT "n" 10000000 ten_mb)
  generic(long_string "{\"stones\": \"${ten_mb}\"}")
  # Over the 64 MiB input limit, without writing 70 MB: a sparse file.
  file(WRITE ${g}/too_large.json "")
  execute_process(COMMAND truncate -s 70M ${g}/too_large.json)
  list(APPEND names too_large)
  set(SPOT_HOSTILE_GENERIC ${names} PARENT_SCOPE)

  # Terrains: the base and one change each.
  set(t ${dir}/terrain)
  set(start_stone [=[{"name": "start", "polygon": [[-1.2, -0.6], [0.5, -0.6], [0.5, 0.6], [-1.2, 0.6]], "z": 0.0}]=])
  set(s1 [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]], "z": 0.0}]=])
  set(s2 [=[{"name": "s2", "polygon": [[0.6, -0.5], [1.0, -0.5], [1.0, -0.02], [0.6, -0.02]], "z": 0.0}]=])
  set(goal_stone [=[{"name": "goal", "polygon": [[1.1, -0.6], [2.2, -0.6], [2.2, 0.6], [1.1, 0.6]], "z": 0.0}]=])
  set(start [=["start": {"left": [0.3, 0.17], "right": [0.3, -0.17]}]=])
  set(goal [=["goal": {"polygon": [[1.6, -0.6], [2.2, -0.6], [2.2, 0.6], [1.6, 0.6]]}]=])
  file(WRITE ${t}/base.json "{\"stones\": [${start_stone}, ${s1}, ${s2}, ${goal_stone}],\n ${start},\n ${goal}}\n")
  set(SPOT_HOSTILE_BASE_TERRAIN ${t}/base.json PARENT_SCOPE)
  set(tnames "")
  set(snames "")
  # terrain(name stones-rule? regex second-stone-json [start] [goal])
  function(terrain name stone_rule re stone)
    set(_start "${start}")
    set(_goal "${goal}")
    if(ARGC GREATER 4)
      set(_start "${ARGV4}")
    endif()
    if(ARGC GREATER 5)
      set(_goal "${ARGV5}")
    endif()
    set(_sep ", ")
    if("${_start}" STREQUAL "")
      set(_sep "")
    endif()
    set(_sep2 ", ")
    if("${_goal}" STREQUAL "")
      set(_sep2 "")
    endif()
    file(WRITE ${t}/${name}.json
      "{\"stones\": [${start_stone}, ${stone}, ${s2}, ${goal_stone}]${_sep}${_start}${_sep2}${_goal}}\n")
    set(tnames ${tnames} ${name} PARENT_SCOPE)
    if(stone_rule)
      set(snames ${snames} ${name} PARENT_SCOPE)
    endif()
    set(SPOT_HOSTILE_TERRAIN_RE_${name} "${re}" PARENT_SCOPE)
  endfunction()
  terrain(bowtie ON "/stones/1/polygon: .*(convex|intersect|degenerate)"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.5], [1.0, 0.0], [0.6, 0.5]]}]=])
  terrain(duplicate_name ON "/stones/1/name: duplicate stone name 'start'"
    [=[{"name": "start", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(huge_coordinates ON "/stones/1/polygon/1/0: coordinate 1e\\+?308 is outside"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1e308, 0.0], [1e308, 1e308], [0.6, 0.5]]}]=])
  terrain(huge_z ON "/stones/1/z: coordinate 1e\\+?308 is outside"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]], "z": 1e308}]=])
  terrain(overflow_z ON "/stones/1/z: invalid JSON"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]], "z": 1e400}]=])
  terrain(name_10mb ON "/stones/1/name: stone name is 10000000 bytes long, more than the limit of 256"
    "{\"name\": \"${ten_mb}\", \"polygon\": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}")
  terrain(name_control ON "/stones/1/name: stone name 'a.x1Bb' contains a control character"
    [=[{"name": "a\u001bb", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(name_empty ON "/stones/1/name: stone name is empty"
    [=[{"name": "", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(name_number ON "/stones/1/name"
    [=[{"name": 5, "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(name_missing ON "/stones/1/name"
    [=[{"polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(collinear ON "/stones/1/polygon"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [0.8, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(repeated_vertex ON "/stones/1/polygon"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(two_vertices ON "/stones/1/polygon.*at least 3"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0]]}]=])
  terrain(zero_area ON "/stones/1/polygon"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [0.6, 0.0], [0.6, 0.0]]}]=])
  terrain(point_three_numbers ON "/stones/1/polygon/0"
    [=[{"name": "s1", "polygon": [[0.6, 0.0, 1.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(point_string ON "/stones/1/polygon/0/0"
    [=[{"name": "s1", "polygon": [["0.6", 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(point_null ON "/stones/1/polygon/0/1"
    [=[{"name": "s1", "polygon": [[0.6, null], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]]}]=])
  terrain(polygon_object ON "/stones/1/polygon"
    [=[{"name": "s1", "polygon": {"a": 1}}]=])
  terrain(polygon_missing ON "/stones/1/polygon"
    [=[{"name": "s1"}]=])
  terrain(z_string ON "/stones/1/z"
    [=[{"name": "s1", "polygon": [[0.6, 0.0], [1.0, 0.0], [1.0, 0.5], [0.6, 0.5]], "z": "high"}]=])
  terrain(stone_number ON "/stones/1" [=[7]=])
  terrain(start_off_stones OFF "/start/left.*not on any stone" "${s1}"
    [=["start": {"left": [0.55, 0.9], "right": [0.3, -0.17]}]=])
  terrain(start_missing OFF "/start" "${s1}" "")
  terrain(start_right_missing OFF "/start/right" "${s1}" [=["start": {"left": [0.3, 0.17]}]=])
  terrain(start_not_finite OFF "/start/left/0: invalid JSON" "${s1}" [=["start": {"left": [1e999, 0.17], "right": [0.3, -0.17]}]=])
  terrain(goal_missing OFF "/goal" "${s1}" "${start}" "")
  terrain(goal_bowtie OFF "/goal/polygon" "${s1}" "${start}"
    [=["goal": {"polygon": [[1.6, -0.6], [2.2, 0.6], [2.2, -0.6], [1.6, 0.6]]}]=])
  terrain(goal_two_vertices OFF "/goal/polygon" "${s1}" "${start}"
    [=["goal": {"polygon": [[1.6, -0.6], [2.2, 0.6]]}]=])
  # The optional centreline (a course that turns, terrain_io's Terrain::centerline).
  terrain(centerline_one_point OFF "/centerline: a centreline needs at least 2 points, got 1" "${s1}"
    "${start}" "${goal}, \"centerline\": [[0.5, 0.0]]")
  terrain(centerline_repeated OFF "/centerline/1: centreline point \\(0.5, 0\\) repeats the point before it"
    "${s1}" "${start}" "${goal}, \"centerline\": [[0.5, 0.0], [0.5, 0.0], [1.5, 0.0]]")
  terrain(centerline_object OFF "/centerline: expected an array of points" "${s1}" "${start}"
    "${goal}, \"centerline\": {\"x\": 1}")
  terrain(centerline_empty OFF "/centerline: the centreline is empty" "${s1}" "${start}"
    "${goal}, \"centerline\": []")
  terrain(centerline_point_string OFF "/centerline/1/0: expected a number" "${s1}" "${start}"
    "${goal}, \"centerline\": [[0.5, 0.0], [\"1.5\", 0.0]]")
  terrain(centerline_huge OFF "/centerline/1/1: coordinate 1e\\+?308 is outside" "${s1}" "${start}"
    "${goal}, \"centerline\": [[0.5, 0.0], [1.5, 1e308]]")
  file(WRITE ${t}/stones_empty.json "{\"stones\": [], ${start}, ${goal}}")
  file(WRITE ${t}/stones_object.json "{\"stones\": {}, ${start}, ${goal}}")
  file(WRITE ${t}/stones_missing.json "{${start}, ${goal}}")
  foreach(_n stones_empty stones_object stones_missing)
    list(APPEND tnames ${_n})
    list(APPEND snames ${_n})
    set(SPOT_HOSTILE_TERRAIN_RE_${_n} "/stones" PARENT_SCOPE)
  endforeach()
  foreach(_n IN LISTS tnames)
    if(DEFINED SPOT_HOSTILE_TERRAIN_RE_${_n})
      set(SPOT_HOSTILE_TERRAIN_RE_${_n} "${SPOT_HOSTILE_TERRAIN_RE_${_n}}" PARENT_SCOPE)
    endif()
  endforeach()
  set(SPOT_HOSTILE_TERRAINS ${tnames} PARENT_SCOPE)
  set(SPOT_HOSTILE_STONE_FILES ${snames} PARENT_SCOPE)

  # Plans on the base terrain (footstep_plan's format, two steps).
  set(p ${dir}/plan)
  set(step0 [=[{"left": [0.3, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": null, "left_z": 0, "right_z": 0}]=])
  set(step1 [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left", "left_z": 0, "right_z": 0}]=])
  set(head [=["status": "optimal", "cost": 1, "lower_bound": 1, "gap": 0]=])
  file(WRITE ${p}/base.json "{${head}, \"steps\": [${step0}, ${step1}]}\n")
  set(pnames "")
  function(plan name re step)
    file(WRITE ${p}/${name}.json "{${head}, \"steps\": [${step0}, ${step}]}\n")
    set(pnames ${pnames} ${name} PARENT_SCOPE)
    set(SPOT_HOSTILE_PLAN_RE_${name} "${re}" PARENT_SCOPE)
  endfunction()
  plan(unknown_stone "steps.1..left_stone: unknown stone \"nope\""
    [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": "nope", "right_stone": "start", "moved": "left"}]=])
  plan(off_its_stone "steps.1..left: foothold .0.45, 0.9. is not on its stone 'start'"
    [=[{"left": [0.45, 0.9], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left"}]=])
  plan(off_every_stone "steps.1..left: foothold .0.55, 0.9. is not on any stone"
    [=[{"left": [0.55, 0.9], "right": [0.3, -0.17], "moved": "left"}]=])
  plan(on_another_stone "steps.1..left: foothold .0.8, 0.2. is not on its stone 'start'"
    [=[{"left": [0.8, 0.2], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left"}]=])
  plan(huge_foothold "steps.1..left: foothold .1e\\+308, 0.17. is not on"
    [=[{"left": [1e308, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left"}]=])
  plan(z_differs "steps.1..left_z: height 0.3 differs from the stone's z 0"
    [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left", "left_z": 0.3}]=])
  plan(both_feet_move "steps.1.: both front feet move"
    [=[{"left": [0.45, 0.17], "right": [0.4, -0.17], "left_stone": "start", "right_stone": "start", "moved": "left"}]=])
  plan(moved_wrong_foot "moved.* disagrees"
    [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "right"}]=])
  plan(moved_unknown "steps.1..moved: expected null"
    [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": "start", "right_stone": "start", "moved": "up"}]=])
  plan(left_three_numbers "steps.1..left: expected .x, y."
    [=[{"left": [0.45, 0.17, 0], "right": [0.3, -0.17], "moved": "left"}]=])
  plan(left_string "steps.1..left: expected a number"
    [=[{"left": ["0.45", 0.17], "right": [0.3, -0.17], "moved": "left"}]=])
  plan(left_missing "steps.1.: missing field \"left\""
    [=[{"right": [0.3, -0.17], "moved": "left"}]=])
  plan(stone_name_number "steps.1..left_stone: expected a string"
    [=[{"left": [0.45, 0.17], "right": [0.3, -0.17], "left_stone": 3, "moved": "left"}]=])
  plan(stone_name_10mb "unknown stone \"nnnn[n]*\\.\\.\\. \\(10000000 bytes\\)\""
    "{\"left\": [0.45, 0.17], \"right\": [0.3, -0.17], \"left_stone\": \"${ten_mb}\", \"moved\": \"left\"}")
  plan(step_not_object "steps.1.: missing field" "17")
  file(WRITE ${p}/status_infeasible.json "{\"status\": \"infeasible\", \"steps\": [${step0}]}")
  file(WRITE ${p}/steps_empty.json "{${head}, \"steps\": []}")
  file(WRITE ${p}/steps_object.json "{${head}, \"steps\": {}}")
  file(WRITE ${p}/steps_missing.json "{${head}}")
  file(WRITE ${p}/status_missing.json "{\"steps\": [${step0}]}")
  list(APPEND pnames status_infeasible steps_empty steps_object steps_missing status_missing)
  set(SPOT_HOSTILE_PLAN_RE_status_infeasible "plan.status: expected" PARENT_SCOPE)
  set(SPOT_HOSTILE_PLAN_RE_steps_empty "plan.steps: expected a non-empty array" PARENT_SCOPE)
  set(SPOT_HOSTILE_PLAN_RE_steps_object "plan.steps: expected a non-empty array" PARENT_SCOPE)
  set(SPOT_HOSTILE_PLAN_RE_steps_missing "missing field \"steps\"" PARENT_SCOPE)
  set(SPOT_HOSTILE_PLAN_RE_status_missing "missing field \"status\"" PARENT_SCOPE)
  foreach(_n IN LISTS pnames)
    if(DEFINED SPOT_HOSTILE_PLAN_RE_${_n})
      set(SPOT_HOSTILE_PLAN_RE_${_n} "${SPOT_HOSTILE_PLAN_RE_${_n}}" PARENT_SCOPE)
    endif()
  endforeach()
  set(SPOT_HOSTILE_PLANS ${pnames} PARENT_SCOPE)
endfunction()
