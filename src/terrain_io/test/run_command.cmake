# Runs a command and checks it (see octomap_cli_test in CMakeLists.txt).
#   -DCOMMAND=a|b|c       the command line, '|'-separated
#   -DEXPECTED=code       the exact exit code
#   -DOUT=file            optional: a file the command writes; it must exist iff the exit code is
#                         0, and no temporary file "file.tmp-*" may be left behind
#   -DSTDOUT_REGEX=re     optional: stdout must match
#   -DSTDERR_REGEX=re     optional: stderr must match
#   -DCHECK=program       optional: run "program OUT" after a success; it must exit 0
string(REPLACE "|" ";" _cmd "${COMMAND}")
if(OUT)
  get_filename_component(_dir "${OUT}" DIRECTORY)
  if(NOT _dir MATCHES "no_such_dir")
    file(MAKE_DIRECTORY "${_dir}")
  endif()
  file(REMOVE "${OUT}")
endif()
execute_process(COMMAND ${_cmd} RESULT_VARIABLE _rc OUTPUT_VARIABLE _stdout ERROR_VARIABLE _stderr)
message(STATUS "command: ${_cmd}\nexit code: ${_rc}\nstdout: ${_stdout}\nstderr: ${_stderr}")
if(NOT "${_rc}" STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "expected exit code ${EXPECTED}, got ${_rc}")
endif()
if(DEFINED STDOUT_REGEX AND NOT _stdout MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match \"${STDOUT_REGEX}\"")
endif()
if(DEFINED STDERR_REGEX AND NOT _stderr MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match \"${STDERR_REGEX}\"")
endif()
if(OUT)
  file(GLOB _temps "${OUT}.tmp-*")
  if(_temps)
    message(FATAL_ERROR "temporary files left behind: ${_temps}")
  endif()
  if("${_rc}" STREQUAL "0")
    if(NOT EXISTS "${OUT}")
      message(FATAL_ERROR "exit code 0 but ${OUT} was not written")
    endif()
    if(CHECK)
      string(REPLACE "|" ";" _check "${CHECK}")
      execute_process(COMMAND ${_check} "${OUT}" RESULT_VARIABLE _check_rc
        OUTPUT_VARIABLE _check_out ERROR_VARIABLE _check_err)
      message(STATUS "check: ${_check_rc} ${_check_out}${_check_err}")
      if(NOT "${_check_rc}" STREQUAL "0")
        message(FATAL_ERROR "${CHECK} rejects ${OUT}")
      endif()
    endif()
  elseif(EXISTS "${OUT}")
    message(FATAL_ERROR "exit code ${_rc} but ${OUT} exists (partial output)")
  endif()
endif()
