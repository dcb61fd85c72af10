# Command-line behaviour, end to end through the real executable.
function(shallowbox_cli_test name rc)
  cmake_parse_arguments(T "NO_STDOUT" "STDOUT;STDERR;OUT_FILE" "ARGS" ${ARGN})
  list(JOIN T_ARGS "|" args)  # ";" would be split by add_test
  set(defs -DEXE=$<TARGET_FILE:shallowbox> "-DARGS=${args}" -DRC=${rc})
  foreach(v STDOUT STDERR OUT_FILE)
    if(DEFINED T_${v})
      list(APPEND defs "-D${v}=${T_${v}}")
    endif()
  endforeach()
  if(T_NO_STDOUT)
    list(APPEND defs -DNO_STDOUT=1)
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS fast)
endfunction()

set(m ${PROJECT_SOURCE_DIR}/models)
set(resolved ${CMAKE_CURRENT_BINARY_DIR}/S2_resolved.toml)
shallowbox_cli_test(check_prints_resolved_scene 0 ARGS check ${m}/S2_A0.062.toml
  STDOUT "\\[box\\].*bowl_drop = 0.01.*\\[drive\\].*amplitude = 0.062.*\\[\\[species\\]\\].*name = \"heavy\""
  OUT_FILE ${resolved})
# The printed scene is itself a valid scene that resolves to the same text.
shallowbox_cli_test(resolved_scene_checks_again 0 ARGS check ${resolved} STDOUT "amplitude = 0.062")
set_tests_properties(cli.resolved_scene_checks_again PROPERTIES DEPENDS cli.check_prints_resolved_scene)
shallowbox_cli_test(check_bad_override_exits_2 2 NO_STDOUT
  ARGS check ${m}/S1.toml --set drive.amplitude=-1
  STDERR "S1.toml: --set drive.amplitude=-1: drive.amplitude = -1: expected drive.amplitude > 0")
shallowbox_cli_test(check_override_applies 0 ARGS check ${m}/S1.toml --set drive.amplitude=0.2 --set species.heavy.count=400
  STDOUT "amplitude = 0.2 .*count = 400")
shallowbox_cli_test(set_may_come_before_the_scene_and_later_wins 0
  ARGS check --set drive.amplitude=0.1 --set drive.amplitude=0.3 ${m}/S1.toml STDOUT "amplitude = 0.3 ")
shallowbox_cli_test(check_missing_file_exits_2 2 NO_STDOUT ARGS check no/such.toml STDERR "no/such.toml: cannot open scene file")
shallowbox_cli_test(help_explains_units 0 ARGS --help STDOUT "sigma.*m_L.*1/omega")
shallowbox_cli_test(check_help_says_what_and_where 0 ARGS check --help STDOUT "resolved scene.*Writes no file.*--set")
shallowbox_cli_test(unknown_command_exits_2 2 ARGS frobnicate STDERR "unknown command .frobnicate.; commands: check")
shallowbox_cli_test(no_command_exits_2 2 STDERR "subcommand")
