# Command-line behaviour, end to end through the real executable.
function(shallowbox_cli_test name rc)
  # PARSE_ARGV keeps a ";" inside an argument (a regex "...; ..."), which ${ARGN} would split
  # there and so silently cut the regex short; it travels to run_cli.cmake as <semicolon>.
  cmake_parse_arguments(PARSE_ARGV 2 T "NO_STDOUT" "STDOUT;STDERR;OUT_FILE" "ARGS")
  list(JOIN T_ARGS "|" args)  # ";" would be split by add_test
  set(defs -DEXE=$<TARGET_FILE:shallowbox> "-DARGS=${args}" -DRC=${rc})
  foreach(v STDOUT STDERR OUT_FILE)
    if(DEFINED T_${v})
      string(REPLACE ";" "<semicolon>" value "${T_${v}}")
      list(APPEND defs "-D${v}=${value}")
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
  STDOUT "\\[box\\].*bowl_drop = 0.04.*\\[drive\\].*amplitude = 0.062.*\\[\\[species\\]\\].*name = \"heavy\""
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

# Maps commands.
shallowbox_cli_test(fixed_point_json_has_the_documented_fields 0
  ARGS fixed-point ${m}/S2_A0.062.toml --species heavy --no-gravity --json
  STDOUT "\"fixed_points\".*\"bottom_impact_phase\".*\"bottom_impact_velocity\".*\"classification\": \"stable_focus\".*\"multipliers\".*\"sequence\": \"bt\".*\"stable\": true.*\"transverse_multipliers\".*\"vertical_energy\": 0.32")
shallowbox_cli_test(fixed_point_unknown_species_exits_2 2 NO_STDOUT
  ARGS fixed-point ${m}/S2_A0.062.toml --species steel STDERR "--species steel: expected a species of the scene \\(light, heavy\\)")
shallowbox_cli_test(fixed_point_bad_sequence_exits_2 2 NO_STDOUT
  ARGS fixed-point ${m}/S2_A0.062.toml --species heavy --sequence tb STDERR "--sequence tb: expected letters b")
shallowbox_cli_test(fixed_point_bad_override_exits_2 2 NO_STDOUT
  ARGS fixed-point ${m}/S2_A0.062.toml --species heavy --set species.heavy.restitution=1.2
  STDERR "species.heavy.restitution = 1.2: expected 0 < species.heavy.restitution <= 1")
shallowbox_cli_test(continue_json_reports_the_fold 0
  ARGS continue ${m}/S2_A0.062.toml --species heavy --no-gravity --set drive.waveform=sine --param drive.amplitude
       --from 0.062 --to 0.004 --sequence bt --json --out ${CMAKE_CURRENT_BINARY_DIR}/branch.csv
  STDOUT "\"special_points\".*\"param\": 0.0076773278.*\"type\": \"fold\"")
shallowbox_cli_test(continue_unknown_param_exits_2 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param box.nonsense --from 1 --to 2
  STDERR "box.nonsense")
shallowbox_cli_test(continue_bad_from_is_validated_like_the_file 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param box.height --from 2.5 --to 1.5
  STDERR "box.height = 2.5: expected 1 < box.height < 2")
set(scan_out ${CMAKE_CURRENT_BINARY_DIR}/scan)
shallowbox_cli_test(scan_one_thread 0 ARGS scan ${m}/S2_A0.062.toml --species heavy
  --param drive.amplitude=0.02:0.12:8 --param species.heavy.restitution=0.8:0.98:5 --transient 100 --threads 1 --out ${scan_out}1.csv
  STDOUT "40 cells")
shallowbox_cli_test(scan_two_threads 0 ARGS scan ${m}/S2_A0.062.toml --species heavy
  --param drive.amplitude=0.02:0.12:8 --param species.heavy.restitution=0.8:0.98:5 --transient 100 --threads 2 --out ${scan_out}2.csv
  STDOUT "40 cells")
add_test(NAME cli.scan_is_identical_for_any_thread_count
         COMMAND ${CMAKE_COMMAND} -E compare_files ${scan_out}1.csv ${scan_out}2.csv)
set_tests_properties(cli.scan_is_identical_for_any_thread_count PROPERTIES LABELS fast
                     DEPENDS "cli.scan_one_thread;cli.scan_two_threads")
add_test(NAME cli.scan_writes_the_resolved_scene_beside_its_output
         COMMAND ${CMAKE_COMMAND} -E cat ${scan_out}1.scene.toml)
set_tests_properties(cli.scan_writes_the_resolved_scene_beside_its_output PROPERTIES LABELS fast
                     DEPENDS cli.scan_one_thread PASS_REGULAR_EXPRESSION "\\[maps\\]")
shallowbox_cli_test(scan_bad_axis_exits_2 2 NO_STDOUT ARGS scan ${m}/S2_A0.062.toml --species heavy
  --param drive.amplitude=0.1:0.2 --out ${scan_out}_bad.csv STDERR "expected KEY=FROM:TO:COUNT")
# A count past int (4294967297 was read by %d as 1: a silent one-cell scan) is refused, for the
# axes and for --basins' two counts.
shallowbox_cli_test(scan_overflowing_count_exits_2 2 NO_STDOUT ARGS scan ${m}/S2_A0.062.toml --species heavy
  --param drive.amplitude=0.05:0.06:4294967297 --out ${scan_out}_overflow.csv
  STDERR "--param drive.amplitude=0.05:0.06:4294967297: expected KEY=FROM:TO:COUNT")
shallowbox_cli_test(scan_overflowing_basins_exit_2 2 NO_STDOUT ARGS scan ${m}/S2_A0.062.toml --species heavy
  --basins 3:0.1:1:4294967297 --out ${scan_out}_overflow_basins.csv
  STDERR "--basins 3:0.1:1:4294967297: expected NPHASE:VLO:VHI:NVEL with 0 < VLO <= VHI and 1 <= NPHASE, NVEL <= 100000")
shallowbox_cli_test(fixed_point_from_a_guess 0
  ARGS fixed-point ${m}/S2_A0.062.toml --species heavy --guess -1.4:0.3 --sequence bt
  STDOUT "bt +-1.3965480")
shallowbox_cli_test(fixed_point_bad_guess_exits_2 2 NO_STDOUT
  ARGS fixed-point ${m}/S2_A0.062.toml --species heavy --guess 1.4 STDERR "--guess 1.4: expected PHASE:VELOCITY")

# Simulator front end: a short S2 run, a run interrupted and resumed (bitwise equal).
set(sim ${CMAKE_CURRENT_BINARY_DIR}/sim)
add_test(NAME cli.simulate_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${sim})
# ... and made again, empty: tests that write a file straight into it need it to exist.
add_test(NAME cli.simulate_clean_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${sim})
set_tests_properties(cli.simulate_clean PROPERTIES FIXTURES_SETUP sim_clean LABELS fast)
set_tests_properties(cli.simulate_clean_dir PROPERTIES FIXTURES_SETUP sim_clean LABELS fast DEPENDS cli.simulate_clean)
shallowbox_cli_test(simulate_s2 0 ARGS simulate ${m}/S2_A0.062.toml --periods 40 --set simulation.checkpoint_every=20
  --set simulation.snapshot_every=20 --out ${sim}/straight STDOUT "40 periods, [0-9]+ events, .* 0 overlaps")
shallowbox_cli_test(simulate_s2_first_half 0 ARGS simulate ${m}/S2_A0.062.toml --periods 20 --set simulation.checkpoint_every=20
  --set simulation.snapshot_every=20 --out ${sim}/resumed STDOUT "20 periods")
shallowbox_cli_test(simulate_s2_resume 0 ARGS simulate --resume ${sim}/resumed --periods 40 STDOUT "40 periods")
shallowbox_cli_test(simulate_refuses_a_used_directory 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --periods 5 --out ${sim}/straight STDERR "exists and is not empty")
shallowbox_cli_test(simulate_bad_override_exits_2 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set simulation.periods=0 --out ${sim}/bad STDERR "simulation.periods = 0: expected an integer")
# Numeric flags out of range or overflowing are refused by the parser, naming what is expected.
shallowbox_cli_test(simulate_refuses_an_overflowing_period_count 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --periods 99999999999999999999 --out ${sim}/overflow
  STDERR "99999999999999999999: expected a number of periods, an integer from 1 to 1000000000000")
shallowbox_cli_test(analyze_refuses_an_infinite_threshold 2 NO_STDOUT
  ARGS analyze ${sim}/none --threshold inf STDERR "inf: expected a finite number > 0")
shallowbox_cli_test(scene_refuses_a_count_past_32_bits 2 NO_STDOUT
  ARGS check ${m}/S2_A0.062.toml --set species.light.count=3000000000
  STDERR "species.light.count = 3000000000: expected an integer 0 <= species.light.count <= 2147483647")
set_tests_properties(cli.simulate_s2 cli.simulate_s2_first_half cli.simulate_bad_override_exits_2 PROPERTIES FIXTURES_REQUIRED sim_clean)
set_tests_properties(cli.simulate_s2_resume PROPERTIES DEPENDS cli.simulate_s2_first_half FIXTURES_REQUIRED sim_clean)
set_tests_properties(cli.simulate_refuses_a_used_directory PROPERTIES DEPENDS cli.simulate_s2 FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.simulate_resume_is_bitwise_the_uninterrupted_run
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/straight/checkpoint.bin ${sim}/resumed/checkpoint.bin)
set_tests_properties(cli.simulate_resume_is_bitwise_the_uninterrupted_run PROPERTIES LABELS fast
                     DEPENDS "cli.simulate_s2;cli.simulate_s2_resume")
add_test(NAME cli.simulate_summary_has_the_documented_fields COMMAND ${CMAKE_COMMAND} -E cat ${sim}/straight/summary.json)
set_tests_properties(cli.simulate_summary_has_the_documented_fields PROPERTIES LABELS fast DEPENDS cli.simulate_s2
  PASS_REGULAR_EXPRESSION "\"events\".*\"events_per_second\".*\"overlaps\": 0.*\"periods\": 40.*\"wall_seconds\"")

# Snapshots: HDF5 + extended XYZ every snapshot_every periods, the same after a resume; the
# top-view picture has one disc per grain.
function(shallowbox_file_test name file depends)
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DFILE=${file} ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/file_check.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS fast DEPENDS "${depends}")
endfunction()
# A resumed run's summary counts the wall time of both invocations.
shallowbox_file_test(simulate_resumed_summary_counts_every_invocation ${sim}/resumed/summary.json cli.simulate_s2_resume
  "-DREGEX=\"invocations\": 2,.*\"wall_seconds_total\": [0-9.e-]+,\n  \"wall_seconds_total_is_lower_bound\": false")
shallowbox_file_test(simulate_writes_extended_xyz_snapshots ${sim}/straight/snapshots/snapshot_00000040.xyz cli.simulate_s2
  "-DREGEX=^461\nLattice=\"33 0 0 0 33 0 0 0 1.78\" Properties=species:S:1:pos:R:3:velo:R:3:spin:R:3:mass:R:1:radius:R:1 Time=251.327"
  -DCOUNT_OF=heavy -DCOUNT=170)
# Every snapshot's frame in one multi-frame extended XYZ (OVITO plays it as an animation), the
# same after a resume.
shallowbox_file_test(simulate_writes_one_trajectory_of_every_snapshot ${sim}/straight/trajectory.xyz cli.simulate_s2
  "-DREGEX=^461\nLattice=.* Time=0 period=0 .*\n461\nLattice=.* period=20 .*\n461\nLattice=.* period=40 " -DCOUNT_OF=Lattice= -DCOUNT=3)
add_test(NAME cli.simulate_resumed_trajectory_equals_the_uninterrupted_one
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/straight/trajectory.xyz ${sim}/resumed/trajectory.xyz)
set_tests_properties(cli.simulate_resumed_trajectory_equals_the_uninterrupted_one PROPERTIES LABELS fast
                     DEPENDS "cli.simulate_s2;cli.simulate_s2_resume")
add_test(NAME cli.simulate_resumed_snapshots_equal_the_uninterrupted_ones
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/straight/snapshots/snapshot_00000040.xyz ${sim}/resumed/snapshots/snapshot_00000040.xyz)
set_tests_properties(cli.simulate_resumed_snapshots_equal_the_uninterrupted_ones PROPERTIES LABELS fast
                     DEPENDS "cli.simulate_s2;cli.simulate_s2_resume")
# Branching (simulate --initial): a run started from another run's snapshot keeps a copy of it
# and names it in its summary; one of another box, with --resume or --seeds is refused, and a
# refused run leaves no directory behind.
set(snap20 ${sim}/straight/snapshots/snapshot_00000020.h5)
shallowbox_cli_test(simulate_from_a_snapshot 0 ARGS simulate ${m}/S2_A0.062.toml --initial ${snap20} --periods 10
  --set simulation.snapshot_every=10 --set simulation.checkpoint_every=10 --out ${sim}/branched
  STDOUT "10 periods, [0-9]+ events, .* 0 overlaps")
set_tests_properties(cli.simulate_from_a_snapshot PROPERTIES DEPENDS cli.simulate_s2 FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.simulate_from_a_snapshot_keeps_a_copy COMMAND ${CMAKE_COMMAND} -E compare_files ${snap20} ${sim}/branched/initial_state.h5)
set_tests_properties(cli.simulate_from_a_snapshot_keeps_a_copy PROPERTIES LABELS fast DEPENDS cli.simulate_from_a_snapshot)
shallowbox_file_test(simulate_from_a_snapshot_names_it ${sim}/branched/summary.json cli.simulate_from_a_snapshot
  "-DREGEX=\"initial_state\": \"[^\"]*snapshot_00000020.h5\"")
shallowbox_file_test(simulate_from_a_snapshot_says_how_to_replay_it ${sim}/branched/scene.toml cli.simulate_from_a_snapshot
  "-DREGEX=^# This run started from initial_state.h5 \\(simulate --initial\\).*\n# shallowbox simulate [^ ]*branched/scene.toml --initial [^ ]*branched/initial_state.h5 --out NEW\n# shallowbox resolved scene")
shallowbox_cli_test(simulate_refuses_a_snapshot_of_another_box 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set box.height=1.7 --initial ${snap20} --periods 5 --out ${sim}/branched_other
  STDERR "snapshot_00000020.h5: taken in a box with box.height = 1.78, the scene has 1.7")
shallowbox_cli_test(simulate_refuses_a_snapshot_with_other_counts 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set species.light.count=290 --initial ${snap20} --periods 5 --out ${sim}/branched_counts
  STDERR "snapshot_00000020.h5: 291 grains of species \"light\", the scene has species.light.count = 290")
shallowbox_cli_test(simulate_initial_not_with_resume 2 NO_STDOUT ARGS simulate --resume ${sim}/straight --initial ${snap20}
  --periods 50 STDERR "--initial starts one fresh run: not with --resume")
shallowbox_cli_test(simulate_initial_not_with_seeds 2 NO_STDOUT ARGS simulate ${m}/S2_A0.062.toml --initial ${snap20}
  --seeds 1:2 --periods 5 --out ${sim}/branched_seeds STDERR "or --seeds")
set_tests_properties(cli.simulate_refuses_a_snapshot_of_another_box cli.simulate_refuses_a_snapshot_with_other_counts
  cli.simulate_initial_not_with_resume cli.simulate_initial_not_with_seeds PROPERTIES DEPENDS cli.simulate_s2 FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.refused_branches_wrote_nothing
         COMMAND bash -c "! test -e '${sim}/branched_other' && ! test -e '${sim}/branched_counts' && ! test -e '${sim}/branched_seeds'")
set_tests_properties(cli.refused_branches_wrote_nothing PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean
  DEPENDS "cli.simulate_refuses_a_snapshot_of_another_box;cli.simulate_refuses_a_snapshot_with_other_counts;cli.simulate_initial_not_with_seeds")
shallowbox_cli_test(picture_of_a_snapshot 0 ARGS picture ${sim}/straight/snapshots/snapshot_00000020.h5 --out ${sim}/top.svg
  STDOUT "top.svg: period 20, 461 grains")
set_tests_properties(cli.picture_of_a_snapshot PROPERTIES DEPENDS cli.simulate_s2)
# Outputs never replace a run's data: picture onto observables.h5, scan onto checkpoint.bin.
shallowbox_cli_test(picture_refuses_to_replace_a_runs_data 2 NO_STDOUT
  ARGS picture ${sim}/straight/snapshots/snapshot_00000020.h5 --out ${sim}/straight/observables.h5
  STDERR "this command writes a .svg file")
shallowbox_cli_test(scan_refuses_to_replace_a_checkpoint 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.05:0.07:2 --out ${sim}/straight/checkpoint.bin
  STDERR "this command writes a .csv file")
set_tests_properties(cli.picture_refuses_to_replace_a_runs_data cli.scan_refuses_to_replace_a_checkpoint
  PROPERTIES DEPENDS cli.simulate_s2 FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.refused_outputs_left_the_run_intact
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/straight/checkpoint.bin ${sim}/resumed/checkpoint.bin)
set_tests_properties(cli.refused_outputs_left_the_run_intact PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean
  DEPENDS "cli.picture_refuses_to_replace_a_runs_data;cli.scan_refuses_to_replace_a_checkpoint;cli.simulate_s2_resume")
shallowbox_file_test(picture_draws_every_grain_heavy_blue_light_red ${sim}/top.svg cli.picture_of_a_snapshot
  "-DREGEX=x \\[σ\\].*y \\[σ\\].*>170 heavy</text>.*>291 light</text>.*period 20 \\(t = 125.664 1/ω\\), top view from above the lid"
  "-DCOUNT_OF=<circle class=\"grain" -DCOUNT=461)
shallowbox_file_test(picture_colours_heavy_blue ${sim}/top.svg cli.picture_of_a_snapshot "-DCOUNT_OF=<circle class=\"grain heavy\" fill=\"#1f4fd8\"" -DCOUNT=170)
shallowbox_cli_test(picture_of_a_missing_file_exits_2 2 NO_STDOUT ARGS picture ${sim}/none.h5 STDERR "none.h5: no such snapshot file")
shallowbox_cli_test(picture_of_a_non_snapshot_exits_2 2 NO_STDOUT ARGS picture ${m}/S1.toml --out ${sim}/x.svg
  STDERR "S1.toml: cannot open as an HDF5 file")

# The validation gas as a scene: mean free time in summary.json; resume bitwise.
shallowbox_cli_test(simulate_gas 0 ARGS simulate ${m}/validation/hard_sphere_gas.toml --periods 20
  --set simulation.checkpoint_every=10 --out ${sim}/gas
  STDOUT "20 periods, [0-9]+ events, .* 0 overlaps.*
mean free time 0\\.[0-9]+ sigma sqrt\\(m_L/kT0\\), Enskog 0\\.[0-9]+: [+-][0-9.]+ %")
shallowbox_cli_test(simulate_gas_first_half 0 ARGS simulate ${m}/validation/hard_sphere_gas.toml --periods 10
  --set simulation.checkpoint_every=10 --out ${sim}/gas_resumed STDOUT "10 periods")
shallowbox_cli_test(simulate_gas_resume 0 ARGS simulate --resume ${sim}/gas_resumed --periods 20 STDOUT "20 periods")
set_tests_properties(cli.simulate_gas cli.simulate_gas_first_half PROPERTIES FIXTURES_REQUIRED sim_clean)
set_tests_properties(cli.simulate_gas_resume PROPERTIES DEPENDS cli.simulate_gas_first_half FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.simulate_gas_resume_is_bitwise_the_uninterrupted_run
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/gas/checkpoint.bin ${sim}/gas_resumed/checkpoint.bin)
set_tests_properties(cli.simulate_gas_resume_is_bitwise_the_uninterrupted_run PROPERTIES LABELS fast
                     DEPENDS "cli.simulate_gas;cli.simulate_gas_resume")
shallowbox_file_test(simulate_gas_summary_has_the_mean_free_time ${sim}/gas/summary.json cli.simulate_gas
  "-DREGEX=\"mean_free_time\": 0\\.2[0-9]+,.*\"mean_free_time_enskog\": 0\\.2100[0-9]+,.*\"overlaps\": 0")
shallowbox_cli_test(maps_refuse_the_gas_scene 2 NO_STDOUT ARGS fixed-point ${m}/validation/hard_sphere_gas.toml --species gas
  STDERR "periodic_3d.: the maps tier needs the plates")
shallowbox_cli_test(resume_without_a_checkpoint_exits_2 2 NO_STDOUT ARGS simulate --resume ${m} --periods 5
  STDERR "no checkpoint.bin there")

# An engine that cannot go on (here an inelastic collapse without a collapse rule) stops
# with a clear message, exit 1, and saves the state it stopped in for inspection.
shallowbox_cli_test(simulate_collapse_saves_the_state_and_exits_1 1 ARGS simulate ${m}/S2_A0.062.toml
  --set collapse.model=none --set species.heavy.restitution=0.05 --set species.light.restitution=0.05 --periods 50
  --out ${sim}/collapse STDERR "stalled: .* \\(inelastic collapse; a collapse rule is needed\\) in period [0-9]+; the state it stopped in is saved as .*failure_state.h5")
set_tests_properties(cli.simulate_collapse_saves_the_state_and_exits_1 PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_file_test(simulate_failure_state_is_a_readable_snapshot ${sim}/collapse/failure_state.xyz
  cli.simulate_collapse_saves_the_state_and_exits_1 "-DREGEX=^461\nLattice=" -DCOUNT_OF=light -DCOUNT=291)

# analyze: the documented JSON fields from a simulate run; plots drawn with Debian's python.
# (Its default --skip: a tenth of a run shorter than 10000 periods, here 4 of 40.)
# (40 periods hold no period of 100 T or more, the shortest a peak is sought at: no peak.)
shallowbox_cli_test(analyze_json_has_the_documented_fields 0 ARGS analyze ${sim}/straight --json --surrogates 20
  STDOUT "\"E_Hv_between_bursts\":.*\"attempt_growth\": (null|[-0-9.e]+),\n *\"attempt_level\": (null|[-0-9.e]+),\n *\"attempt_note\": \"chain-reaction attempts: .*\"attempt_rate\": (null|[-0-9.e]+),\n *\"attempts\": (null|[0-9]+),.*\"attempts_by_area_fraction\": \\[.*\"attempts_by_light_inside\": \\[.*\"bursts\": [0-9]+,.*\"cluster_after_burst\": \\[.*\"cv\":.*\"fixed_point_energy\": 0\\.322[0-9]+,.*\"mean_period\":.*\"psd_min_period\": 100\.0,.*\"psd_peak_period\": null,.*\"psd_peak_q\":.*\"segregation\": \\[.*\"index\":.*\"skipped_periods\": 4,.*\"trigger_hazard\": \\[\n *\\{\n *\"area_fraction\": \\[\n *0\\.0,\n *0\\.45\n *\\],\n *\"bursts\": [0-9]+,\n *\"hazard\": .*\"periods\": [0-9]+.*\"xcorr_lag\": -?[0-9]+")
set_tests_properties(cli.analyze_json_has_the_documented_fields PROPERTIES DEPENDS cli.simulate_s2)
shallowbox_file_test(analyze_writes_the_spectrum ${sim}/straight/spectrum.csv cli.analyze_json_has_the_documented_fields
  "-DREGEX=^frequency\\[1/T\\],power\\[\\(m_L\\*\\(sigma\\*omega\\)\\^2\\)\\^2\\*T\\],power_delta\\[sigma\\^2\\*T\\]\n0,")
shallowbox_cli_test(analyze_refuses_a_gas_run 2 NO_STDOUT ARGS analyze ${sim}/gas STDERR "periodic_3d gas run has no bursts")
set_tests_properties(cli.analyze_refuses_a_gas_run PROPERTIES DEPENDS cli.simulate_gas)
shallowbox_cli_test(analyze_a_directory_without_a_run_exits_2 2 NO_STDOUT ARGS analyze ${m} STDERR "no observables.h5")

# The lattice model: a run analysed like a simulator run; a regularity scan (thread-independent).
shallowbox_cli_test(lattice_run 0 ARGS lattice ${m}/S2_A0.062.toml --periods 20000 --out ${sim}/lattice
  STDOUT "20000 periods, [0-9]+ bursts, mean period [0-9.]+ T, CV 0\\.[0-9]+")
set_tests_properties(cli.lattice_run PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_cli_test(analyze_a_lattice_run 0 ARGS analyze ${sim}/lattice --json --no-plots --surrogates 10
  STDOUT "\"bursts\": [1-9][0-9]*,.*\"cv\": 0\\.[0-9]+,.*\"mean_period\": [0-9.]+,")
set_tests_properties(cli.analyze_a_lattice_run PROPERTIES DEPENDS cli.lattice_run)
# The console says what analysis.json says: with 10 surrogates no peak can reach p < 0.05, so
# none is announced; numbers rounded to 4 digits; every file written is named.
# continue takes the sweeping commands' --param KEY=FROM:TO too, and refuses a range given twice
# or not at all.
shallowbox_cli_test(continue_takes_the_sweeps_param_syntax 0
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.062:0.004
  STDOUT "fold1 +fold +drive.amplitude = 0.0060")
shallowbox_cli_test(continue_refuses_a_range_given_twice 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.062:0.004 --to 0.1
  STDERR "give the range once, as KEY=FROM:TO or with --from and --to")
shallowbox_cli_test(continue_refuses_a_missing_range 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude
  STDERR "give the range as --param KEY=FROM:TO, or --from and --to")
# continue: each branch's stable and unstable stretches and its labelled special points, in the
# console and in --json (with every branch point and its stability).
shallowbox_cli_test(continue_labels_special_points_and_stable_stretches 0
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude --from 0.062 --to 0.004
  STDOUT "branch 1 \\(bt, period 1\\): [0-9]+ points.*\n  stable   drive.amplitude from 0.062 to 0.0060[0-9]+\n  unstable drive.amplitude from .*fold1 +fold +drive.amplitude = 0.0060")
shallowbox_cli_test(continue_json_has_every_branch_point_with_its_stability 0
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude --from 0.062 --to 0.004 --json
  STDOUT "\"branch_points\": \\[.*\"stable\": true.*\"stable_segments\": \\[.*\"special_points\": \\[.*\"label\": \"flip1\".*\"label\": \"fold1\"")
# Restart from a labelled point of an earlier CSV (continue_json_reports_the_fold's sine fold):
# both halves by default, or one with --direction; the scene must be the one it was computed in,
# the label one of the file's, the window must hold the point.
set(fold_csv ${CMAKE_CURRENT_BINARY_DIR}/branch.csv)
set(fold_scene ${CMAKE_CURRENT_BINARY_DIR}/branch.scene.toml)
shallowbox_cli_test(continue_restarts_from_a_labelled_fold_both_ways 0
  ARGS continue ${fold_scene} --species heavy --no-gravity --from-point ${fold_csv}:fold1 --param drive.amplitude --to 0.03
  STDOUT "restart from .*branch.csv:fold1 \\(bt, drive.amplitude = 0.00767732783[0-9]*\\), both ways\nbranch 0 \\(bt, period 1\\): [0-9]+ points; reached the end of the range\n  unstable drive.amplitude from 0.00767732783[0-9]* to 0.03\nbranch 1 \\(bt, period 1\\): [0-9]+ points; reached the end of the range\n.*  stable   drive.amplitude from 0.0076773[0-9]* to 0.03\n$")
shallowbox_cli_test(continue_restart_direction_picks_one_half 0
  ARGS continue ${fold_scene} --species heavy --no-gravity --from-point ${fold_csv}:fold1 --param drive.amplitude --to 0.03
       --direction down --json
  STDOUT "\"branches\": \\[\n    {\n.*\"stop_reason\": \"reached the end of the range\"\n    }\n  \\],.*\"direction\": \"down\",.*\"restart\": {\n.*\"label\": \"fold1\"")
shallowbox_cli_test(continue_restart_in_another_parameter 0
  ARGS continue ${fold_scene} --species heavy --no-gravity --from-point ${fold_csv}:fold1
       --param species.heavy.restitution=0.9:0.99
  STDOUT "restart from .*fold1.*\nbranch 0 \\(bt, period 1\\).*species.heavy.restitution from 0.94 to 0.99")
shallowbox_cli_test(continue_restart_unknown_label_exits_2 2 NO_STDOUT
  ARGS continue ${fold_scene} --species heavy --no-gravity --from-point ${fold_csv}:fold7 --param drive.amplitude --to 0.03
  STDERR "--from-point .*branch.csv:fold7: no point labelled fold7 in .*branch.csv; its labels: fold1")
shallowbox_cli_test(continue_restart_in_another_scene_exits_2 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --from-point ${fold_csv}:fold1 --param drive.amplitude --to 0.03
  STDERR "is not an orbit of .*S2_A0.062.toml for species heavy; give the scene it was computed in, .*branch.scene.toml")
shallowbox_cli_test(continue_restart_window_must_hold_the_point 2 NO_STDOUT
  ARGS continue ${fold_scene} --species heavy --no-gravity --from-point ${fold_csv}:fold1 --param drive.amplitude=0.02:0.03
  STDERR "the window \\[0.02, 0.03\\] does not hold the point fold1, at drive.amplitude = 0.00767")
shallowbox_cli_test(continue_restart_needs_file_and_label 2 NO_STDOUT
  ARGS continue ${fold_scene} --species heavy --from-point ${fold_csv} --param drive.amplitude --to 0.03
  STDERR "expected FILE:LABEL, e.g. branch.csv:fold1")
shallowbox_cli_test(continue_restart_from_a_file_that_is_not_continues 2 NO_STDOUT
  ARGS continue ${fold_scene} --species heavy --from-point ${m}/S1.toml:fold1 --param drive.amplitude --to 0.03
  STDERR "S1.toml is not a CSV of shallowbox continue")
shallowbox_cli_test(continue_bad_direction_exits_2 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.062:0.004 --direction sideways
  STDERR "--direction: sideways not in")
set_tests_properties(cli.continue_restarts_from_a_labelled_fold_both_ways cli.continue_restart_direction_picks_one_half
  cli.continue_restart_in_another_parameter cli.continue_restart_unknown_label_exits_2
  cli.continue_restart_in_another_scene_exits_2 cli.continue_restart_window_must_hold_the_point
  cli.continue_restart_needs_file_and_label cli.continue_restart_from_a_file_that_is_not_continues
  PROPERTIES DEPENDS cli.continue_json_reports_the_fold)
# --switch-branches at every flip: the biparabolic S2's period-doubling between L_z 1.398 and
# 1.344 is one period-2 branch, stable next to the first flip, found once.
shallowbox_cli_test(continue_switches_at_every_flip 0
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param box.height=1.5:1.3 --sequence bt --switch-branches
  STDOUT "flip1 +flip +box.height = 1.398.*flip2 +flip +box.height = 1.3438.*branch [0-9] \\(btbt, period 2\\): [0-9]+ points.*\n  stable   box.height from 1.398[0-9]* to 1.397")
shallowbox_cli_test(analyze_console_names_no_peak_that_is_not_significant 0 ARGS analyze ${sim}/lattice --no-plots --surrogates 10
  STDOUT "19000 periods analysed after the first 1000 \\(the start-up transient\\), [1-9][0-9]* bursts
  mean period [0-9.]+ T, CV 0\\.[0-9][0-9]?[0-9]?[0-9]?, .*no significant PSD peak of E_Hh \\(the highest, at [0-9.]+ T, has p 0\\.[0-9]+ against 10 AR\\(1\\) surrogates\\).*written: .*analysis.json, .*spectrum.csv")
set_tests_properties(cli.analyze_console_names_no_peak_that_is_not_significant PROPERTIES DEPENDS "cli.lattice_run;cli.analyze_a_lattice_run")
# A lattice-scan cell without recurring bursts has no intervals and no spectral peak (empty cells).
shallowbox_cli_test(lattice_scan_leaves_the_peak_of_a_cell_without_bursts_empty 0
  ARGS lattice-scan ${m}/lattice/cluster_only.toml --set lattice.impurity_trigger=0 --param lattice.edge_trigger=0:0.001:2
       --periods 5000 --out ${sim}/no_bursts.csv
  STDOUT "2 cells; written: .*no_bursts.csv, .*no_bursts.scene.toml")
set_tests_properties(cli.lattice_scan_leaves_the_peak_of_a_cell_without_bursts_empty PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_file_test(lattice_scan_cell_without_bursts_is_empty ${sim}/no_bursts.csv
  cli.lattice_scan_leaves_the_peak_of_a_cell_without_bursts_empty "-DREGEX=\n0,0,,,,,\n0\\.001,[1-9][0-9]*,[0-9.]+,")
# An axis evenly spaced in log (a rate over decades), and its refusal of a non-positive end.
shallowbox_cli_test(lattice_scan_takes_a_log_axis 0
  ARGS lattice-scan ${m}/lattice/cluster_only.toml --param lattice.edge_trigger=1e-5:1e-3:3:log --periods 2000
       --out ${sim}/log_axis.csv STDOUT "3 cells")
set_tests_properties(cli.lattice_scan_takes_a_log_axis PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_file_test(lattice_scan_log_axis_values ${sim}/log_axis.csv cli.lattice_scan_takes_a_log_axis
  "-DREGEX=\n1e-05,[^\n]*\n0\\.0001,[^\n]*\n0\\.001,")
shallowbox_cli_test(scan_log_axis_needs_positive_ends 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0:0.1:3:log --out ${sim}/never.csv
  STDERR "a :log axis needs FROM > 0 and TO > 0")
shallowbox_cli_test(lattice_only_scene_runs 0 ARGS lattice ${m}/lattice/cluster_only.toml --periods 5000 --out ${sim}/cluster
  STDOUT "5000 periods")
set_tests_properties(cli.lattice_only_scene_runs PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_cli_test(lattice_scan_one_thread 0 ARGS lattice-scan ${m}/S2_A0.062.toml --param lattice.impurity_fraction=0:0.4:3
  --param lattice.recompression_rate=0.002:0.01:2 --periods 20000 --threads 1 --out ${sim}/lscan1.csv STDOUT "6 cells")
shallowbox_cli_test(lattice_scan_two_threads 0 ARGS lattice-scan ${m}/S2_A0.062.toml --param lattice.impurity_fraction=0:0.4:3
  --param lattice.recompression_rate=0.002:0.01:2 --periods 20000 --threads 2 --out ${sim}/lscan2.csv STDOUT "6 cells")
set_tests_properties(cli.lattice_scan_one_thread cli.lattice_scan_two_threads PROPERTIES FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.lattice_scan_is_identical_for_any_thread_count COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/lscan1.csv ${sim}/lscan2.csv)
set_tests_properties(cli.lattice_scan_is_identical_for_any_thread_count PROPERTIES LABELS fast
                     DEPENDS "cli.lattice_scan_one_thread;cli.lattice_scan_two_threads")
shallowbox_file_test(lattice_scan_writes_one_row_per_cell ${sim}/lscan1.csv cli.lattice_scan_one_thread
  "-DREGEX=lattice.impurity_fraction,lattice.recompression_rate,bursts,mean_period\\[T\\],cv,lv,psd_peak_period\\[T\\],psd_peak_q\n0,0.002,[0-9]+,.*\n0.4,0.01,[0-9]+,")
shallowbox_cli_test(lattice_scan_bad_value_exits_2 2 NO_STDOUT ARGS lattice-scan ${m}/S2_A0.062.toml
  --param lattice.impurity_fraction=0:1.5:3 --out ${sim}/bad.csv STDERR "lattice.impurity_fraction = 1.5: expected 0 <= lattice.impurity_fraction <= 1")
shallowbox_cli_test(lattice_bad_set_exits_2 2 NO_STDOUT ARGS lattice ${m}/S2_A0.062.toml --set lattice.propagation=2
  --out ${sim}/bad_lattice STDERR "lattice.propagation = 2: expected 0 <= lattice.propagation <= 1")

# The ladder: every tier on the fixed-point question, the lattice on regularity; CSV with units.
shallowbox_cli_test(ladder_prints_every_tier 0 ARGS ladder ${m}/S2_A0.062.toml --out ${sim}/ladder.csv
  STDOUT "closed form, no gravity.*impact map, no gravity.*impact map, gravity \\(reference\\).*soft contact, Odeint, K = 10000.*soft contact, CVODE, K = 1000000.*event-driven simulator, one grain +0\\.322 .*lattice model, 1000000 T")
set_tests_properties(cli.ladder_prints_every_tier PROPERTIES FIXTURES_REQUIRED sim_clean DEPENDS cli.simulate_s2)
shallowbox_file_test(ladder_writes_its_table ${sim}/ladder.csv cli.ladder_prints_every_tier
  "-DREGEX=^question,tier,quantity,answer,wall_seconds\\[s\\],relative_error,note\n")
shallowbox_cli_test(ladder_against_a_directory_without_a_run_exits_2 2 NO_STDOUT ARGS ladder ${m}/S2_A0.062.toml --against ${m}
  STDERR "no observables.h5 and scene.toml")

# Calibration end to end: the lattice's own run as the "measured" target (its parameters are
# known: the scene's), a one-parameter fit, the calibrated scene loading again and predicting.
shallowbox_cli_test(lattice_run_for_calibration 0 ARGS lattice ${m}/S2_A0.062.toml --periods 100000 --out ${sim}/lattice_long
  STDOUT "100000 periods")
# (label mpi too: the MPI calibration tests use its run, and 'ctest -L mpi' should run alone)
set_tests_properties(cli.lattice_run_for_calibration PROPERTIES FIXTURES_REQUIRED sim_clean LABELS "fast;mpi")
# The run's gathering is the scene's derived bowl drift (gathering_share 1); the fit starts at
# twice that and must find it again.
shallowbox_cli_test(calibrate_against_a_lattice_run 0 ARGS calibrate ${m}/S2_A0.062.toml --set lattice.gathering_share=2
  --against ${sim}/lattice_long --skip 0 --free gathering_share=0.2:5:log --statistics mean_period cv --replicates 2
  --method direct --evaluations 25 --out ${sim}/calibrated
  STDOUT "chi2 [0-9.e+-]+ -> [0-9.e+-]+ in [0-9]+ evaluations \\(direct\\).*lattice.gathering_share +(0\\.9[0-9]*|1\\.0[0-9]*) +[0-9.e-]+ +\\[0.2, 5\\].*mean_period +run .*model .*written: .*calibrated/scene.toml")
set_tests_properties(cli.calibrate_against_a_lattice_run PROPERTIES FIXTURES_REQUIRED sim_clean DEPENDS cli.lattice_run_for_calibration)
shallowbox_file_test(calibrate_writes_its_report ${sim}/calibrated/calibration.json cli.calibrate_against_a_lattice_run
  "-DREGEX=\"chi2\": [0-9.e+-]+,.*\"degrees_of_freedom\": 1,.*\"key\": \"lattice.gathering_share\",.*\"standard_error\": [0-9.e-]+,.*\"targets\": \\[.*\"bursts\": [0-9]+,.*\"mean_period\": {.*\"model\": [0-9.]+,.*\"run\": [0-9.]+")
shallowbox_file_test(calibrate_writes_a_calibrated_scene ${sim}/calibrated/scene.toml cli.calibrate_against_a_lattice_run
  "-DREGEX=gathering_share = (0\\.9|1\\.0).*quiescent_share = .*calibration = \"shallowbox calibrate \\(direct, chi2 .*\\[analysis\\].*burst_reference = \"fixed_point\".*burst_min_gap = 50 ")
shallowbox_cli_test(predict_from_a_calibrated_scene 0 ARGS predict ${sim}/calibrated/scene.toml --replicates 2 --periods 50000
  STDOUT "Bursts \\(lattice chain reaction, calibrated \\(\\[lattice\\] calibration\\)\\):\n  yes: mean period [0-9.]+ T")
set_tests_properties(cli.predict_from_a_calibrated_scene PROPERTIES DEPENDS cli.calibrate_against_a_lattice_run)
shallowbox_cli_test(calibrate_refuses_a_run_without_bursts 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml --against ${sim}/straight
  --skip 0 --threshold 1e6 --hysteresis 10 --out ${sim}/cal_bad STDERR "0 bursts after 0 periods .*calibration needs at least 3 in every run")
set_tests_properties(cli.calibrate_refuses_a_run_without_bursts PROPERTIES DEPENDS cli.simulate_s2)
shallowbox_cli_test(calibrate_names_a_bad_free_parameter 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml --against ${sim}/lattice_long
  --skip 0 --free speed=0:1 --out ${sim}/cal_bad2 STDERR "lattice.speed: not a fittable lattice parameter; fittable: edge_trigger")
set_tests_properties(cli.calibrate_names_a_bad_free_parameter PROPERTIES DEPENDS cli.lattice_run_for_calibration)
shallowbox_cli_test(calibrate_names_bounds_outside_the_range 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml --against ${sim}/lattice_long
  --skip 0 --free propagation=0.5:2 --out ${sim}/cal_bad3 STDERR "lattice.propagation bounds 0.5:2: outside the key's range: lattice.propagation = 2.0: expected 0 <= lattice.propagation <= 1 \\(front passing probability")
set_tests_properties(cli.calibrate_names_bounds_outside_the_range PROPERTIES DEPENDS cli.lattice_run_for_calibration)
shallowbox_cli_test(calibrate_against_a_directory_without_a_run_exits_2 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml
  --against ${m} --out ${sim}/cal_bad4 STDERR "models: no observables.h5 and scene.toml")
# Per-run [lattice] values (--run-keys): set on each run's scene, not fitted, named in the
# provenance; a key that is also --free, a run without a row and --write-scene with them are refused.
set(run_keys ${CMAKE_CURRENT_BINARY_DIR}/run_keys.csv)
file(WRITE ${run_keys} "run,light_trigger\nlattice_long,5e-4\n")
set(other_keys ${CMAKE_CURRENT_BINARY_DIR}/other_run_keys.csv)
file(WRITE ${other_keys} "run,light_trigger\nsome_other_run,5e-4\n")
shallowbox_cli_test(calibrate_with_per_run_values 0 ARGS calibrate ${m}/S2_A0.062.toml --against ${sim}/lattice_long --skip 0
  --run-keys ${run_keys} --free gathering_share=0.2:5:log --statistics mean_period --replicates 1 --periods 20000
  --evaluations 6 --out ${sim}/cal_run_keys STDOUT "lattice.gathering_share")
set_tests_properties(cli.calibrate_with_per_run_values PROPERTIES FIXTURES_REQUIRED sim_clean DEPENDS cli.lattice_run_for_calibration)
shallowbox_file_test(calibrate_names_the_per_run_values_in_the_provenance ${sim}/cal_run_keys/scene.toml
  cli.calibrate_with_per_run_values "-DREGEX=calibration = \"shallowbox calibrate .*lattice_long with the per-run values of [^\"]*run_keys.csv, ")
shallowbox_file_test(calibrate_reports_the_per_run_values ${sim}/cal_run_keys/calibration.json
  cli.calibrate_with_per_run_values "-DREGEX=\"run_keys\": {\n *\"file\": \"[^\"]*run_keys.csv\",\n *\"values\": {\n *\"[^\"]*lattice_long\": {\n *\"lattice.light_trigger\": 0.0005")
shallowbox_cli_test(calibrate_refuses_a_per_run_value_that_is_also_free 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml
  --against ${sim}/lattice_long --skip 0 --run-keys ${run_keys} --free light_trigger=1e-5:1e-2:log --out ${sim}/cal_bad5
  STDERR "--run-keys [^ ]*run_keys.csv: lattice.light_trigger is also --free; a per-run value is not fitted")
shallowbox_cli_test(calibrate_refuses_a_run_without_per_run_values 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml
  --against ${sim}/lattice_long --skip 0 --run-keys ${other_keys} --free gathering_share=0.2:5:log --out ${sim}/cal_bad6
  STDERR "--run-keys [^ ]*other_run_keys.csv: no row for run [^ ]*lattice_long")
shallowbox_cli_test(validate_with_per_run_values_records_them 0 ARGS validate ${m}/S2_A0.062.toml --against ${sim}/lattice_long
  --skip 0 --replicates 1 --periods 20000 --run-keys ${run_keys} --json
  STDOUT "\"run_keys\": \"[^\"]*run_keys.csv\".*\"run\": \"[^\"]*lattice_long\",\n *\"run_keys\": {\n *\"lattice.light_trigger\": 0.0005")
set_tests_properties(cli.validate_with_per_run_values_records_them PROPERTIES DEPENDS cli.lattice_run_for_calibration)
shallowbox_cli_test(validate_refuses_per_run_values_with_write_scene 2 NO_STDOUT ARGS validate ${m}/S2_A0.062.toml
  --against ${sim}/lattice_long --run-keys ${run_keys} --write-scene ${sim}/never.toml
  STDERR "--write-scene with --run-keys [^ ]*: the errors would be measured with per-run values that a scene given to predict does not have")
shallowbox_cli_test(validate_refuses_a_run_without_per_run_values 2 NO_STDOUT ARGS validate ${m}/S2_A0.062.toml
  --against ${sim}/lattice_long --run-keys ${other_keys} STDERR "no row for run [^ ]*lattice_long")
set_tests_properties(cli.calibrate_refuses_a_per_run_value_that_is_also_free cli.calibrate_refuses_a_run_without_per_run_values
  cli.validate_refuses_per_run_values_with_write_scene cli.validate_refuses_a_run_without_per_run_values
  PROPERTIES DEPENDS cli.lattice_run_for_calibration)

# The cluster probe: the simulator on a prepared cluster, its answer and its refusals.
shallowbox_cli_test(probe_prints_share_onset_and_hazard 0 ARGS probe ${m}/S2_A0.062.toml --trapped 20 --trials 3 --periods 200
  STDOUT "cluster probe: 170 heavy \\+ 20 trapped light grains, spacing 1.05 sigma.*3 trials of 200 T, burst at E_Hh > 0.01 x 0.322.*burst within the window: [0-3]/3 = .*median onset: .*hazard: .* bursts per 10\\^3 T at risk")
shallowbox_cli_test(probe_follows_a_burst_to_its_expansion 0 ARGS probe ${m}/S2_A0.062.toml --trapped 25 --trials 6
  --follow 100 STDOUT "burst within the window: [1-6]/6.*burst expansion ln\\(delta_max\\^2/delta_0\\^2\\) over 100 T: [0-9.]+ \\+- [0-9.]+ \\(burst to burst: sd [0-9.]+\\).*the cluster's area fraction 100 T after the burst: 0\\.[0-9]+")
shallowbox_cli_test(probe_help_says_what_it_prepares 0 ARGS probe --help
  STDOUT "prepared cluster.*--trapped.*vertical fixed point.*no light gas.*bursts per 10\\^3 T at risk.*--seed")
shallowbox_cli_test(probe_bad_spacing_exits_2 2 NO_STDOUT ARGS probe ${m}/S2_A0.062.toml --spacing 0.9
  STDERR "cluster probe: spacing = 0.9: expected 1 < spacing <= 2")
shallowbox_cli_test(probe_without_a_light_species_exits_2 2 NO_STDOUT ARGS probe ${m}/S2_A0.062.toml --set species.light.role=none --set species.heavy.role=heavy
  STDERR "trapped light grains = 15, but the scene has no light species")
shallowbox_cli_test(probe_negative_burst_level_exits_2 2 NO_STDOUT ARGS probe ${m}/S2_A0.062.toml --burst-level -0.5
  STDERR "cluster probe: burst level = -0.5: expected 0 < level <= 1")
shallowbox_cli_test(probe_negative_seed_exits_2 2 NO_STDOUT ARGS probe ${m}/S2_A0.062.toml --seed -3 STDERR "--seed: -3: expected a number from 0 to 1e\\+15")
shallowbox_cli_test(calibrate_negative_seed_exits_2 2 NO_STDOUT ARGS calibrate ${m}/S2_A0.062.toml --against ${m} --seed -3
  --out ${CMAKE_CURRENT_BINARY_DIR}/cal_negative_seed STDERR "--seed: -3: expected a number from 0 to 1e\\+15")
shallowbox_cli_test(probe_refuses_a_run_file_as_out 2 NO_STDOUT ARGS probe ${m}/S2_A0.062.toml --out observables.csv.h5
  STDERR "--out")

# Predictions: fixed points of both species (maps tier) and bursts (lattice tier), with tiers named.
shallowbox_cli_test(predict_answers_in_seconds 0 ARGS predict ${m}/S2_A0.062.toml
  STDOUT "Fixed points \\(impact map with gravity\\):\n  light +E_v = 0.041.*stable.*\n  heavy +E_v = 0.322018 m_L \\(sigma omega\\)\\^2, bottom impact at phase -1.39.*stable, stable_focus.*Bursts \\(lattice chain reaction, .*\\):\n  yes: mean period [0-9]+ T, CV 0\\.[0-9]+, almost periodic\n  expected error \\(held-out scenes, docs/VALIDATION.md\\): period \\+- 14%, CV \\+- 40% where the\n  simulator's bursts are regular \\(11 scenes\\); \\+- 50%, \\+- 66% over all, frozen spells included.*Answered in [0-9.]+ s")
# Outside the validated domain it says so first, by how much, and prints no held-out error bars.
shallowbox_cli_test(predict_outside_the_validated_domain_says_so_first 0 ARGS predict ${m}/S2_A0.062.toml --set box.height=1.5
  --set species.light.restitution=0.9 --replicates 2 --periods 20000
  STDOUT "^[^\n]*S2_A0.062.toml\nOUTSIDE THE VALIDATED DOMAIN: the burst answer below is the model's, without error bars:\n  box.height = 1.5: 11.8% below the validated 1.7 to 1.78\n  species.light.restitution = 0.9: 7.2% below the validated 0.97 \\(never varied\\)\nNEAR WHERE THE MODEL FAILS: box.height = 1.5; [^\n]*\nFixed points.*yes: mean period [0-9]+ T.*expected model error: unknown: the scene lies outside the validated domain")
shallowbox_cli_test(predict_json_lists_the_domain_departures 0 ARGS predict ${m}/S2_A0.062.toml --set box.height=1.5 --json
  --replicates 2 --periods 20000
  STDOUT "\"domain\": {\n *\"inside\": false,\n *\"outside\": \\[\n *{\n *\"key\": \"box.height\",\n *\"validated\": \\[\n *1.7,\n *1.78\n *\\],\n *\"value\": 1.5")
# Near validation runs where the model missed, it says so first, and lists what the validation
# measured nearest the scene (from the scene's [[lattice.validation]] records).
shallowbox_cli_test(predict_near_where_the_model_fails_says_so_first 0 ARGS predict ${m}/S2_A0.062.toml --set box.height=1.73
  --replicates 2 --periods 20000
  STDOUT "^[^\n]*S2_A0.062.toml\nNEAR WHERE THE MODEL FAILS: box.height = 1.73; the validation runs nearest it, at 1.74 \\(period -78%\\), 1.72 \\(period -93%\\).*What the validation measured nearest this scene.*\n  box.height = 1.73 \\(calibrated scene: 1.78\\): at 1.74: period -78%, CV -93%; at 1.72: period -93%, CV -95%\n")
shallowbox_cli_test(predict_lists_the_training_run_nearest_a_scene 0 ARGS predict ${m}/S2_A0.062.toml --set species.heavy.mass=6.5
  --replicates 2 --periods 20000
  STDOUT "species.heavy.mass = 6.5 \\(calibrated scene: 7.8\\): at 7.8: period -7.8%, CV -13% \\(training\\); at 6: period -2.9%")
shallowbox_cli_test(predict_names_a_setting_never_validated 0 ARGS predict ${m}/S2_A0.062.toml --set drive.waveform=sine
  --replicates 2 --periods 20000
  STDOUT "OUTSIDE THE VALIDATED DOMAIN[^\n]*\n  drive.waveform = \"sine\": never validated\n")
# A flat bottom: the derived model has nothing to recompact the cluster, and says so.
shallowbox_cli_test(predict_flat_bottom_says_bursts_do_not_recur 0 ARGS predict ${m}/S2_A0.062.toml --set box.bottom=flat
  --replicates 2 --periods 20000
  STDOUT "no: fewer than 3 bursts per run of 20000 periods .*: bursts do not recur; nothing recompacts the cluster after a burst \\(no bowl")
shallowbox_cli_test(check_refuses_a_trigger_given_twice 2 NO_STDOUT ARGS check ${m}/S2_A0.062.toml --set lattice.edge_trigger=1e-3
  STDERR "lattice.light_trigger and lattice.edge_trigger both set: edge_trigger is derived from light_trigger")
shallowbox_cli_test(predict_json_has_every_answer 0 ARGS predict ${m}/S2_A0.062.toml --json --replicates 2 --periods 10000
  STDOUT "\"bursts\": {.*\"cv\": 0\\.[0-9]+,.*\"expected_model_error\": {\n *\"cv\": 0.655,\n *\"mean_period\": 0.498,.*\"occur\": true,.*\"psd_peak_period\": .*\"statistical_error\": {.*\"tier\": \"lattice chain reaction, .*\"fixed_points\": \\[.*\"species\": \"light\",.*\"stable\": true,.*\"vertical_energy\": 0.0413.*\"species\": \"heavy\",.*\"vertical_energy\": 0.32201")
shallowbox_cli_test(predict_without_a_stable_heavy_fixed_point_says_no_bursts 0 ARGS predict ${m}/S2_A0.062.toml
  --set drive.amplitude=0.8 STDOUT "heavy .* unstable, saddle.*Bursts \\(impact map\\):\n  no: the heavy grains have no stable vertical fixed point")
shallowbox_cli_test(predict_refuses_the_gas 2 NO_STDOUT ARGS predict ${m}/validation/hard_sphere_gas.toml STDERR "periodic_3d gas has no plates")

# MPI: scans, an ensemble and a calibration on 2 ranks give the single-process bytes (label mpi:
# the default run has it, the sanitizer run does not start MPI).
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)
if(MPIEXEC_PROGRAM)
  set(mpienv "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  set(scanargs scan ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.03:0.1:24 --param species.heavy.restitution=0.5:0.99:10)
  add_test(NAME cli.mpi_scan_serial COMMAND shallowbox ${scanargs} --out ${sim}/mpi_serial.csv)
  add_test(NAME cli.mpi_scan_two_ranks COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:shallowbox> ${scanargs}
           --out ${sim}/mpi_ranks.csv)
  add_test(NAME cli.mpi_scan_two_ranks_equals_serial COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/mpi_serial.csv ${sim}/mpi_ranks.csv)
  set(lscanargs lattice-scan ${m}/S2_A0.062.toml --param lattice.recompression_rate=0.001:0.02:5 --periods 5000)
  add_test(NAME cli.mpi_lattice_scan_serial COMMAND shallowbox ${lscanargs} --out ${sim}/mpi_lserial.csv)
  add_test(NAME cli.mpi_lattice_scan_two_ranks COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:shallowbox> ${lscanargs}
           --out ${sim}/mpi_lranks.csv)
  add_test(NAME cli.mpi_lattice_scan_two_ranks_equals_serial COMMAND ${CMAKE_COMMAND} -E compare_files ${sim}/mpi_lserial.csv
           ${sim}/mpi_lranks.csv)
  set_tests_properties(cli.mpi_scan_serial cli.mpi_scan_two_ranks cli.mpi_lattice_scan_serial cli.mpi_lattice_scan_two_ranks
                       PROPERTIES LABELS mpi FIXTURES_REQUIRED sim_clean ENVIRONMENT "${mpienv}")
  set_tests_properties(cli.mpi_scan_two_ranks_equals_serial PROPERTIES LABELS mpi DEPENDS "cli.mpi_scan_serial;cli.mpi_scan_two_ranks")
  set_tests_properties(cli.mpi_lattice_scan_two_ranks_equals_serial PROPERTIES LABELS mpi
                       DEPENDS "cli.mpi_lattice_scan_serial;cli.mpi_lattice_scan_two_ranks")
  # A simulator ensemble: seed 3 runs on rank 1 and must equal its single-process run.
  set(ensargs simulate ${m}/S2_A0.062.toml --periods 20 --seeds 1:3)
  add_test(NAME cli.mpi_ensemble_serial COMMAND shallowbox ${ensargs} --out ${sim}/ens_serial)
  add_test(NAME cli.mpi_ensemble_two_ranks COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:shallowbox> ${ensargs}
           --out ${sim}/ens_ranks)
  add_test(NAME cli.mpi_ensemble_two_ranks_equals_serial COMMAND ${CMAKE_COMMAND} -E compare_files
           ${sim}/ens_serial/seed_3/checkpoint.bin ${sim}/ens_ranks/seed_3/checkpoint.bin)
  # Calibration replicates split across ranks: the same fit, the same calibrated scene.
  set(calargs calibrate ${m}/S2_A0.062.toml --set lattice.recompression_rate=3e-3 --against ${sim}/lattice_long --skip 0
      --free recompression_rate=1e-4:0.05:log --statistics mean_period cv --replicates 3 --periods 30000 --evaluations 10)
  add_test(NAME cli.mpi_calibrate_serial COMMAND shallowbox ${calargs} --out ${sim}/cal_serial)
  add_test(NAME cli.mpi_calibrate_two_ranks COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:shallowbox> ${calargs}
           --out ${sim}/cal_ranks)
  add_test(NAME cli.mpi_calibrate_two_ranks_equals_serial COMMAND ${CMAKE_COMMAND} -E compare_files
           ${sim}/cal_serial/scene.toml ${sim}/cal_ranks/scene.toml)
  set_tests_properties(cli.mpi_ensemble_serial cli.mpi_ensemble_two_ranks PROPERTIES LABELS mpi FIXTURES_REQUIRED sim_clean
                       ENVIRONMENT "${mpienv}")
  set_tests_properties(cli.mpi_calibrate_serial cli.mpi_calibrate_two_ranks PROPERTIES LABELS mpi FIXTURES_REQUIRED sim_clean
                       ENVIRONMENT "${mpienv}" DEPENDS cli.lattice_run_for_calibration)
  set_tests_properties(cli.mpi_ensemble_two_ranks_equals_serial PROPERTIES LABELS mpi
                       DEPENDS "cli.mpi_ensemble_serial;cli.mpi_ensemble_two_ranks")
  set_tests_properties(cli.mpi_calibrate_two_ranks_equals_serial PROPERTIES LABELS mpi
                       DEPENDS "cli.mpi_calibrate_serial;cli.mpi_calibrate_two_ranks")
  add_test(NAME cli.mpi_other_commands_refuse_to_run_on_ranks
           COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:shallowbox> check ${m}/S1.toml)
  set_tests_properties(cli.mpi_other_commands_refuse_to_run_on_ranks PROPERTIES LABELS mpi ENVIRONMENT "${mpienv}"
                       PASS_REGULAR_EXPRESSION "under mpirun only scan, lattice-scan, simulate --seeds, sweep and calibrate split their work")
else()
  message(WARNING "no mpirun: the MPI scan tests are left out (install openmpi-bin)")
endif()

# Validation: a calibrated scene carried to a run's scene; here the run is the lattice's own at
# the same parameters (other seeds), so the prediction must agree within its noise.
shallowbox_cli_test(validate_against_a_run 0 ARGS validate ${m}/S2_A0.062.toml --against ${sim}/lattice_long --skip 0
  --replicates 2 --periods 50000 --out ${sim}/validation.csv --write-scene ${sim}/validated.toml
  STDOUT "lattice_long +held-out +[0-9]+ +[0-9]+ .*held-out runs compared: 1; RMS relative error: mean period 0\\.[0-2][0-9]*, CV 0\\.[0-3].*agrees in 1 of 1")
set_tests_properties(cli.validate_against_a_run PROPERTIES DEPENDS cli.lattice_run_for_calibration)
shallowbox_file_test(validate_writes_its_table ${sim}/validation.csv cli.validate_against_a_run
  "-DREGEX=^run,role,sim_periods\\[T\\],sim_bursts,sim_mean_period\\[T\\],sim_mean_period_se\\[T\\],sim_cv,sim_cv_se,model_periods\\[T\\],model_bursts,model_mean_period\\[T\\],model_mean_period_se\\[T\\],model_cv,model_cv_se,period_error,cv_error,sim_wall_seconds\\[s\\],model_wall_seconds\\[s\\],speedup,sim_attempt_rate\\[1/T\\],sim_attempt_growth,model_attempt_rate\\[1/T\\],model_attempt_growth\n.*lattice_long,held-out,100000,[^\n]*,0\\.00[0-9]+,0\\.[0-9]+,0\\.00[0-9]+,0\\.[0-9]+\n")
shallowbox_file_test(validate_writes_its_metadata_beside_the_table ${sim}/validation.json cli.validate_against_a_run
  "-DREGEX=\"calibrated_scene\": .*\"relative_errors\": \"\\(model - simulator\\) / simulator\"")
# ... and the calibrated scene with the held-out errors and the domain of the runs' scenes.
shallowbox_file_test(validate_writes_the_validated_scene ${sim}/validated.toml cli.validate_against_a_run
  "-DREGEX=expected_period_error = 0\\.[0-9].*\\[lattice.domain\\]\n\"box.bowl_drop\" = \\[0.04, 0.04\\]\n\"box.height\" = \\[1.78, 1.78\\]")
shallowbox_cli_test(validate_needs_a_calibrated_scene 2 NO_STDOUT ARGS validate ${m}/S1.toml --against ${m} STDERR "no \\[lattice\\] section")

# Ensembles: one run per seed, ensemble.json merging their summaries; rerunning resumes.
shallowbox_cli_test(simulate_an_ensemble 0 ARGS simulate ${m}/S2_A0.062.toml --periods 10 --seeds 4:5 --out ${sim}/ensemble
  STDOUT "10 periods, .*seed_4\n10 periods, .*seed_5\nensemble of 2 runs \\(seeds 4-5, 1 ranks\\)")
set_tests_properties(cli.simulate_an_ensemble PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_cli_test(simulate_an_ensemble_again_extends_it 0 ARGS simulate ${m}/S2_A0.062.toml --periods 20 --seeds 4:5
  --out ${sim}/ensemble STDOUT "20 periods, .*seed_4\n20 periods, .*seed_5\nensemble of 2 runs")
set_tests_properties(cli.simulate_an_ensemble_again_extends_it PROPERTIES DEPENDS cli.simulate_an_ensemble)
shallowbox_file_test(simulate_ensemble_merges_the_summaries ${sim}/ensemble/ensemble.json cli.simulate_an_ensemble_again_extends_it
  "-DREGEX=\"overlaps\": 0,\n  \"periods\": 20,.*\"seed\": 4,.*\"seed\": 5,.*\"seeds\": \\[\n    4,\n    5\n  \\]")
# Rerunning into the ensemble with another scene would mix two scenes: refused, nothing run.
shallowbox_cli_test(simulate_an_ensemble_of_another_scene_is_refused 2 NO_STDOUT ARGS simulate ${m}/S2_A0.062.toml --periods 20
  --seeds 4:5 --set box.height=1.75 --out ${sim}/ensemble STDERR "seed_4/scene.toml is another scene than this command's")
set_tests_properties(cli.simulate_an_ensemble_of_another_scene_is_refused PROPERTIES DEPENDS cli.simulate_an_ensemble_again_extends_it)
set_tests_properties(cli.simulate_ensemble_merges_the_summaries PROPERTIES DEPENDS cli.simulate_an_ensemble_of_another_scene_is_refused)
shallowbox_cli_test(simulate_bad_seeds_exit_2 2 NO_STDOUT ARGS simulate ${m}/S2_A0.062.toml --seeds 5:4 --out ${sim}/ens_bad
  STDERR "--seeds 5:4: expected FIRST:LAST, integers with 0 <= FIRST <= LAST <= 10\\^15 and at most 100000 seeds")
# A LAST past the integers (it was read as the largest long: an ensemble of ~10^19 runs that
# hung), or an ensemble larger than 100000 seeds, is refused before anything is written.
shallowbox_cli_test(simulate_overflowing_seeds_exit_2 2 NO_STDOUT ARGS simulate ${m}/S2_A0.062.toml --seeds 1:99999999999999999999
  --periods 2 --out ${sim}/ens_overflow STDERR "--seeds 1:99999999999999999999: expected FIRST:LAST, integers")
shallowbox_cli_test(sweep_too_many_seeds_exit_2 2 NO_STDOUT ARGS sweep ${m}/S2_A0.062.toml --param drive.amplitude=0.05:0.06:2
  --seeds 1:100001 --periods 20 --out ${sim}/sweep_overflow STDERR "--seeds 1:100001: .*at most 100000 seeds, e.g. 1:4")

# sweep: a 2 x 2 grid x 2 seeds of short runs; every run a resumable simulate run; the CSV has a
# row per run and per cell; a rerun keeps what is done; a directory of another sweep, a bad
# cell and a bad axis are refused (exit 2) before anything runs.
set(sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep)
add_test(NAME cli.sweep_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${sweep})
set_tests_properties(cli.sweep_clean PROPERTIES FIXTURES_SETUP sweep_clean LABELS fast)
set(sweep_args sweep ${m}/S2_A0.062.toml --param species.heavy.tangential_restitution=0.3,0.5
  --param species.light.tangential_restitution+species.heavy.restitution=0.9:0.94:2 --seeds 1:2 --periods 60 --skip 10
  --checkpoint-every 25 --threads 2 --no-plot --out ${sweep}/grid)
shallowbox_cli_test(sweep_runs_a_grid_of_seeds 0 ARGS ${sweep_args}
  STDOUT "4 cells x 2 seeds = 8 runs of 60 T.*8/8 cell_000[0-3] seed [12] .*simulated.*8 runs analysed; written .*sweep.csv")
set_tests_properties(cli.sweep_runs_a_grid_of_seeds PROPERTIES FIXTURES_REQUIRED sweep_clean)
shallowbox_cli_test(sweep_rerun_keeps_finished_runs 0 ARGS ${sweep_args} STDOUT "8/8 .*already done")
set_tests_properties(cli.sweep_rerun_keeps_finished_runs PROPERTIES DEPENDS cli.sweep_runs_a_grid_of_seeds)
# A refit of the base scene's [lattice] does not change the runs: still the same sweep.
shallowbox_cli_test(sweep_rerun_after_a_refit_keeps_finished_runs 0 ARGS ${sweep_args} --set lattice.light_trigger=0.5
  STDOUT "8/8 .*already done")
set_tests_properties(cli.sweep_rerun_after_a_refit_keeps_finished_runs PROPERTIES DEPENDS cli.sweep_rerun_keeps_finished_runs)
shallowbox_cli_test(ladder_refuses_to_replace_a_sweeps_table 2 NO_STDOUT
  ARGS ladder ${m}/S2_A0.062.toml --out ${sweep}/grid/sweep.csv STDERR "would replace sweep.csv of the run directory")
set_tests_properties(cli.ladder_refuses_to_replace_a_sweeps_table PROPERTIES DEPENDS cli.sweep_rerun_keeps_finished_runs)
shallowbox_file_test(sweep_csv_has_a_row_per_run_and_per_cell ${sweep}/grid/sweep.csv cli.sweep_runs_a_grid_of_seeds
  "-DREGEX=^kind,cell,species.heavy.tangential_restitution,species.light.tangential_restitution\\+species.heavy.restitution,seed,periods_analysed\\[T\\],bursts,burst_rate\\[1/T\\],mean_period\\[T\\],cv,.*\nrun,0,0.3,0.9,1,50,.*\ncell,3,0.5,0.94,,50,"
  -DCOUNT_OF=run, -DCOUNT=8)
shallowbox_file_test(sweep_cell_scenes_carry_both_keys_of_a_linked_axis ${sweep}/grid/cell_0003/seed_2/scene.toml
  cli.sweep_runs_a_grid_of_seeds "-DREGEX=name = \"light\".*tangential_restitution = 0.94 .*name = \"heavy\".*\nrestitution = 0.94 .*seed = 2")
add_test(NAME cli.sweep_runs_equal_a_simulate_run_of_the_same_scene
         COMMAND ${CMAKE_COMMAND} -E compare_files ${sweep}/grid/cell_0000/seed_1/checkpoint.bin ${sweep}/one/checkpoint.bin)
shallowbox_cli_test(sweep_cell_as_a_simulate_run 0 ARGS simulate ${sweep}/grid/cell_0000/seed_1/scene.toml --out ${sweep}/one
  STDOUT "60 periods")
set_tests_properties(cli.sweep_cell_as_a_simulate_run PROPERTIES DEPENDS cli.sweep_runs_a_grid_of_seeds)
set_tests_properties(cli.sweep_runs_equal_a_simulate_run_of_the_same_scene PROPERTIES LABELS fast
                     DEPENDS cli.sweep_cell_as_a_simulate_run)
shallowbox_cli_test(sweep_refuses_a_directory_of_another_sweep 2 NO_STDOUT
  ARGS sweep ${m}/S2_A0.062.toml --param species.heavy.tangential_restitution=0.3,0.6 --seeds 1:2 --periods 60 --skip 10
  --out ${sweep}/grid STDERR "holds another sweep")
set_tests_properties(cli.sweep_refuses_a_directory_of_another_sweep PROPERTIES DEPENDS cli.sweep_runs_a_grid_of_seeds)
# Every sweep into the grid takes its directory lock: one at a time, or a second one meets
# "another sweep is writing into this directory" instead of what it checks.
set_tests_properties(cli.sweep_runs_a_grid_of_seeds cli.sweep_rerun_keeps_finished_runs
                     cli.sweep_rerun_after_a_refit_keeps_finished_runs cli.sweep_refuses_a_directory_of_another_sweep
                     PROPERTIES RESOURCE_LOCK sweep_grid)
shallowbox_cli_test(sweep_bad_cell_exits_2_before_running 2 NO_STDOUT
  ARGS sweep ${m}/S2_A0.062.toml --param species.heavy.dynamic_friction=0.02:0.5:2 --seeds 1:1 --periods 60 --skip 10
  --out ${sweep}/bad STDERR "sweep cell_0001 \\(species.heavy.dynamic_friction = 0.5\\):.*expected species.heavy.dynamic_friction <= static_friction")
shallowbox_cli_test(sweep_bad_axis_exits_2 2 NO_STDOUT
  ARGS sweep ${m}/S2_A0.062.toml --param box.height=1.5,x --seeds 1:1 --periods 60 --out ${sweep}/bad2 STDERR "'x' is not a number")
shallowbox_cli_test(sweep_same_key_twice_exits_2 2 NO_STDOUT
  ARGS sweep ${m}/S2_A0.062.toml --param box.height=1.5,1.6 --param box.height=1.7 --seeds 1:1 --periods 60 --skip 1
  --out ${sweep}/bad3 STDERR "the same key on both axes")

# Species by role: the S2 scene with its species called steel and polyamide runs every
# command as before (roles by mass), with the heavy observables filled.
file(READ ${m}/S2_A0.062.toml s2_text)
string(REPLACE "name = \"heavy\"" "name = \"steel\"" s2_text "${s2_text}")
string(REPLACE "name = \"light\"" "name = \"polyamide\"" s2_text "${s2_text}")
set(steel ${CMAKE_CURRENT_BINARY_DIR}/S2_steel_polyamide.toml)
file(WRITE ${steel} "${s2_text}")
shallowbox_cli_test(roles_fixed_point_of_the_heavy_role 0 ARGS fixed-point ${steel} --species heavy --no-gravity
  STDOUT "bt .* 0\\.32[0-9]+ ")
shallowbox_cli_test(roles_simulate_renamed_species 0 ARGS simulate ${steel} --periods 30 --out ${sim}/steel
  STDOUT "30 periods")
set_tests_properties(cli.roles_simulate_renamed_species PROPERTIES FIXTURES_REQUIRED sim_clean)
# (levels above the short run's mixing transient, so that it has periods between bursts)
shallowbox_cli_test(roles_analyze_sees_the_heavy_grains 0 ARGS analyze ${sim}/steel --json --no-plots --threshold 0.5 --hysteresis 0.2
  STDOUT "\"E_Hv_between_bursts\": 0\\.[1-9].*\"fixed_point_energy\": 0\\.32")
set_tests_properties(cli.roles_analyze_sees_the_heavy_grains PROPERTIES DEPENDS cli.roles_simulate_renamed_species)
shallowbox_cli_test(roles_picture_colours_by_role 0 ARGS picture ${sim}/steel/snapshots/snapshot_00000000.h5 --out ${sim}/steel.svg
  STDOUT "461 grains")
set_tests_properties(cli.roles_picture_colours_by_role PROPERTIES DEPENDS cli.roles_simulate_renamed_species)
shallowbox_file_test(roles_picture_has_170_blue_grains ${sim}/steel.svg cli.roles_picture_colours_by_role
  "-DCOUNT_OF=<circle class=\"grain heavy\" fill=\"#1f4fd8\"" -DCOUNT=170)

# Scans and continuation reject exactly what the loader rejects, with its message (mu_d <= mu_s).
shallowbox_cli_test(scan_refuses_what_check_refuses 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param species.heavy.dynamic_friction=0.02:0.5:2 --out ${scan_out}_mu.csv
  STDERR "--set species.heavy.dynamic_friction=0.5: species.heavy.dynamic_friction = 0.5: expected species.heavy.dynamic_friction <= static_friction \\(= 0.1\\)")
shallowbox_cli_test(scan_refuses_a_corner_of_the_grid_check_refuses 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param species.heavy.static_friction=0.05:0.2:3
  --param species.heavy.dynamic_friction=0.0:0.1:3 --out ${scan_out}_mu2.csv STDERR "expected species.heavy.dynamic_friction <= static_friction")
shallowbox_cli_test(continue_refuses_an_end_check_refuses 2 NO_STDOUT
  ARGS continue ${m}/S2_A0.062.toml --species heavy --param species.heavy.static_friction --from 0.1 --to 0
  --out ${CMAKE_CURRENT_BINARY_DIR}/mu_branch.csv STDERR "--to:.*expected species.heavy.dynamic_friction <= static_friction \\(= 0\\)")

# A run directory is one run: a second simulate started into a directory another one is
# writing is refused (exit 2), the first finishes untouched.  (1000 periods: long enough to be
# running when the second starts, 0.3 s later, also in the release build.)
add_test(NAME cli.simulate_second_process_into_the_same_directory_is_refused
  COMMAND bash -c "rm -rf '${sim}/race'; '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.062.toml' --periods 1000 --out '${sim}/race' > /dev/null & first=$!; sleep 0.3; '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.055.toml' --periods 3000 --out '${sim}/race' 2> '${sim}/race.err'; second=$?; wait $first; f=$?; grep -Eq 'another simulate is writing into this directory|exists and is not empty' '${sim}/race.err' && [ $second = 2 ] && [ $f = 0 ] && grep -q 'amplitude = 0.062' '${sim}/race/scene.toml'")
set_tests_properties(cli.simulate_second_process_into_the_same_directory_is_refused PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)

# A write that fails mid-run (a file-size limit standing in for a full disk) ends cleanly and
# the run resumes bitwise.
add_test(NAME cli.simulate_write_failure_ends_cleanly_and_resumes_bitwise
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/write_failure_test.sh $<TARGET_FILE:shallowbox> ${m}/S2_A0.062.toml ${sim}/write_failure)
set_tests_properties(cli.simulate_write_failure_ends_cleanly_and_resumes_bitwise PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)

# Ctrl-C stops a run cleanly (exit 130, a checkpoint at that period) and --resume continues it
# bitwise.
add_test(NAME cli.simulate_ctrl_c_stops_cleanly_and_resumes_bitwise
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:shallowbox> ${m}/S2_A0.062.toml ${sim}/interrupt)
set_tests_properties(cli.simulate_ctrl_c_stops_cleanly_and_resumes_bitwise PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)

# --json on every command that computes: one JSON object on standard output, nothing else.
# (An output convention, not a memory-safety check: not in the sanitizer run, where its ladder
# and calibration would take a minute.)
if(NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  add_test(NAME cli.every_computing_command_prints_json
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/json_everywhere_test.py $<TARGET_FILE:shallowbox> ${m} ${sim}/json_everywhere)
  set_tests_properties(cli.every_computing_command_prints_json PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
  # analyze on an ensemble: each run as analysed alone, the pooled statistics of all intervals.
  add_test(NAME cli.analyze_an_ensemble_pools_its_runs
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_analysis_test.py $<TARGET_FILE:shallowbox> ${m} ${sim}/ensemble_analysis)
  set_tests_properties(cli.analyze_an_ensemble_pools_its_runs PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
  # shallowbox plot draws every kind of output (real PNG/SVG with labelled axes) and refuses bad
  # input; matplotlib's drawing is not what the sanitizers check.
  add_test(NAME cli.plot_draws_every_kind_and_refuses_bad_input
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py $<TARGET_FILE:shallowbox> ${m} ${sim}/plot)
  set_tests_properties(cli.plot_draws_every_kind_and_refuses_bad_input PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
  # tools/plots/density_table.py reads an analysed lattice run's cluster bins as analysis.json has them.
  add_test(NAME cli.density_table_reads_the_lattice_runs_cluster_bins
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/density_table_test.py $<TARGET_FILE:shallowbox> ${m}
                   ${PROJECT_SOURCE_DIR}/tools/plots/density_table.py ${sim}/density_table)
  set_tests_properties(cli.density_table_reads_the_lattice_runs_cluster_bins PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
  # tools/plots/wait_table.py reads two analysed runs' quiet stretches as analysis.json has them.
  add_test(NAME cli.wait_table_reads_the_runs_quiet_stretches
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/wait_table_test.py $<TARGET_FILE:shallowbox> ${m}
                   ${PROJECT_SOURCE_DIR}/tools/plots/wait_table.py ${sim}/wait_table)
  set_tests_properties(cli.wait_table_reads_the_runs_quiet_stretches PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
  # tools/plots/branch_bursts.py's edits and branching, tools/plots/regathering.py on a built cluster.
  add_test(NAME cli.branch_tools_edit_branch_and_measure_the_regathering
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/branch_tools_test.py $<TARGET_FILE:shallowbox> ${m}
                   ${PROJECT_SOURCE_DIR}/tools/plots/branch_bursts.py ${PROJECT_SOURCE_DIR}/tools/plots/regathering.py ${sim}/branch_tools)
  set_tests_properties(cli.branch_tools_edit_branch_and_measure_the_regathering PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
endif()

# The documentation stands alone: every relative link and every repository path it names exists.
add_test(NAME cli.docs_links_and_named_paths_exist
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_check.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.docs_links_and_named_paths_exist PROPERTIES LABELS fast)

# Readers validate what they read: damaged observables and snapshots are refused (exit 2),
# naming file and dataset (Debian's python3-h5py writes the damaged files).
add_test(NAME cli.damaged_hdf5_files_are_refused
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_hdf5_test.py $<TARGET_FILE:shallowbox> ${m}/S2_A0.062.toml ${sim}/bad_hdf5)
set_tests_properties(cli.damaged_hdf5_files_are_refused PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)

# Runs that would not finish are refused before anything is written (exit 2), unless --force.
shallowbox_cli_test(simulate_refuses_a_drive_that_cannot_lift_a_grain 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set drive.amplitude=1e-3 --periods 2 --out ${sim}/gamma_below_1
  STDERR "peak acceleration is 0.098[0-9]* g < 1 g, so they cannot lift a grain")
shallowbox_cli_test(simulate_refuses_a_gap_below_the_minimum 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set box.bottom=flat --set box.height=1.001 --periods 2 --out ${sim}/tiny_gap
  STDERR "gap L_z - sigma = 0.001 sigma is below 0.01 sigma")
shallowbox_cli_test(sweep_refuses_a_cell_that_cannot_lift_a_grain 2 NO_STDOUT
  ARGS sweep ${m}/S2_A0.062.toml --param drive.amplitude=0.001,0.062 --seeds 1:1 --periods 20 --skip 0 --out ${sim}/sweep_gamma
  STDERR "sweep cell_0000 \\(drive.amplitude = 0.001\\): drive.amplitude = 0.001.* g < 1 g")
shallowbox_cli_test(simulate_runs_a_refused_scene_with_force 0
  ARGS simulate ${m}/S2_A0.062.toml --set drive.amplitude=0.004 --periods 2 --force --out ${sim}/gamma_forced STDOUT "2 periods")
set_tests_properties(cli.simulate_refuses_a_drive_that_cannot_lift_a_grain cli.simulate_refuses_a_gap_below_the_minimum
  cli.sweep_refuses_a_cell_that_cannot_lift_a_grain cli.simulate_runs_a_refused_scene_with_force PROPERTIES FIXTURES_REQUIRED sim_clean)
add_test(NAME cli.refused_runs_wrote_nothing
         COMMAND bash -c "! test -e '${sim}/gamma_below_1' && ! test -e '${sim}/tiny_gap' && ! test -e '${sim}/sweep_gamma/sweep_plan.json'")
set_tests_properties(cli.refused_runs_wrote_nothing PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean
  DEPENDS "cli.simulate_refuses_a_drive_that_cannot_lift_a_grain;cli.simulate_refuses_a_gap_below_the_minimum;cli.sweep_refuses_a_cell_that_cannot_lift_a_grain")

# check refuses the gas scenes simulate could not start; a gas in which no two spheres met has
# no mean free time (null, not 0); a directory is not a scene.
shallowbox_cli_test(check_refuses_a_gas_its_start_cannot_hold 2 NO_STDOUT
  ARGS check ${m}/validation/hard_sphere_gas.toml --set species.gas.count=27 --set box.length_x=3
  STDERR "species counts total = 27: expected at most 8 spheres")
shallowbox_cli_test(simulate_two_spheres_without_a_collision 0
  ARGS simulate ${m}/validation/hard_sphere_gas.toml --set species.gas.count=2 --periods 2 --out ${sim}/two_spheres STDOUT "2 periods")
set_tests_properties(cli.simulate_two_spheres_without_a_collision PROPERTIES FIXTURES_REQUIRED sim_clean)
shallowbox_file_test(two_spheres_have_no_mean_free_time ${sim}/two_spheres/summary.json cli.simulate_two_spheres_without_a_collision
  "-DREGEX=\"mean_free_time\": null")
shallowbox_cli_test(check_refuses_a_directory_as_scene 2 NO_STDOUT ARGS check ${m} STDERR "is a directory, expected a scene file")
shallowbox_cli_test(scan_refuses_the_same_key_on_both_axes 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.05:0.07:2 --param drive.amplitude=0.05:0.07:2 --out ${sim}/twice.csv
  STDERR "drive.amplitude twice")
shallowbox_cli_test(picture_refuses_a_nan_scale 2 NO_STDOUT ARGS picture ${m}/none.h5 --scale nan STDERR "--scale: nan: expected a number from 1 to 200")

# Resuming to the length a run already has changes nothing (summary.json byte for byte) and
# clears the temporaries a killed write left behind.
add_test(NAME cli.simulate_resume_to_the_reached_length_changes_nothing
         COMMAND bash -c "set -e; d='${sim}/reached'; rm -rf \"$d\"; '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.062.toml' --periods 10 --out \"$d\" > /dev/null; cp \"$d/summary.json\" \"$d.before\"; touch \"$d/observables.h5.tmp12345\" \"$d/snapshots/snapshot_00000010.h5.tmp9\"; '$<TARGET_FILE:shallowbox>' simulate --resume \"$d\" --periods 10 | grep -q 'already has them'; cmp \"$d/summary.json\" \"$d.before\"; test -z \"$(find \"$d\" -name '*.tmp*')\"")
set_tests_properties(cli.simulate_resume_to_the_reached_length_changes_nothing PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)

# Exit policy (docs/cli.md): a path the user gave that cannot be created is bad input (2).
shallowbox_cli_test(simulate_out_that_cannot_be_created_exits_2 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --periods 2 --out /proc/no_such_dir/run STDERR "/proc/no_such_dir/run: No such file or directory")
shallowbox_cli_test(scan_out_that_cannot_be_created_exits_2 2 NO_STDOUT
  ARGS scan ${m}/S2_A0.062.toml --species heavy --param drive.amplitude=0.05:0.07:2 --out /proc/no_such_dir/scan.csv
  STDERR "cannot create file \\(No such file or directory\\)")
shallowbox_cli_test(check_refuses_an_astronomical_mass 2 NO_STDOUT ARGS check ${m}/S2_A0.062.toml --set species.heavy.mass=1e300
  STDERR "species.heavy.mass = 1e\\+300: expected 1e-09 <= species.heavy.mass <= 1e\\+09")

# The same run gives the same bytes whenever it runs (no modification times in the HDF5 files).
add_test(NAME cli.simulate_output_bytes_do_not_depend_on_the_time
         COMMAND bash -c "set -e; d='${sim}/bytes'; rm -rf \"$d\"_a \"$d\"_b; '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.062.toml' --periods 5 --out \"$d\"_a > /dev/null; sleep 1.1; '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.062.toml' --periods 5 --out \"$d\"_b > /dev/null; cmp \"$d\"_a/observables.h5 \"$d\"_b/observables.h5; cmp \"$d\"_a/snapshots/snapshot_00000000.h5 \"$d\"_b/snapshots/snapshot_00000000.h5")
set_tests_properties(cli.simulate_output_bytes_do_not_depend_on_the_time PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
# A period that does not end is said so, with what the scene makes of it (here a drive of
# 10^5 g; the watch's interval shortened to 1 s).
add_test(NAME cli.simulate_says_when_a_period_does_not_end
         COMMAND bash -c "out=$(SHALLOWBOX_SLOW_PERIOD_SECONDS=1 timeout 3 '$<TARGET_FILE:shallowbox>' simulate '${m}/S2_A0.062.toml' --set drive.amplitude=1e3 --periods 1 --force --out '${sim}/violent' 2>&1); echo \"$out\"; echo \"$out\" | grep -q 'simulate: warning: the plates. peak acceleration is 98079 g' && echo \"$out\" | grep -q 'simulate: period 1 has run for [12]s and has not ended'")
set_tests_properties(cli.simulate_says_when_a_period_does_not_end PROPERTIES LABELS fast FIXTURES_REQUIRED sim_clean)
shallowbox_cli_test(simulate_refuses_a_drive_whose_periods_would_take_hours 2 NO_STDOUT
  ARGS simulate ${m}/S2_A0.062.toml --set drive.amplitude=1e3 --periods 3 --out ${sim}/too_violent
  STDERR "drive.amplitude = 1000, drive.frequency = 11: the plates' peak acceleration is 98079 g > 10000 g: .*add --force")

# docs/scenes.md's key reference is generated from the loader (shallowbox keys --markdown): the
# two cannot drift apart.
add_test(NAME cli.docs_scenes_key_reference_is_the_loaders
         COMMAND ${CMAKE_COMMAND} -DSB=$<TARGET_FILE:shallowbox> -DDOC=${PROJECT_SOURCE_DIR}/docs/scenes.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_keys_check.cmake)
set_tests_properties(cli.docs_scenes_key_reference_is_the_loaders PROPERTIES LABELS fast)
shallowbox_cli_test(keys_lists_every_key 0 ARGS keys
  STDOUT "box.height  \\(real, default required\\): 1 < box.height < 2.*species.NAME.mass  \\(real, default required\\).*lattice.expansion  \\(real, default 0.5\\): 0 <= lattice.expansion <= 1")
# A calibrated scene written before the regular-scene errors existed (no expected_*_regular keys)
# still gets its held-out error bars inside the validated domain, without the regular line.
add_test(NAME cli.predict_without_regular_errors_prints_the_overall_ones
         COMMAND bash -c "set -e; f='${sim}/overall_errors_only.toml'; grep -v -e '_error_regular' -e '^regular_scenes' '${m}/S2_A0.062.toml' > \"$f\"; out=$('$<TARGET_FILE:shallowbox>' predict \"$f\" --replicates 2 --periods 20000); echo \"$out\" | grep -q 'expected error (held-out scenes, docs/VALIDATION.md): period +- 50%, CV +- 66%$'; ! echo \"$out\" | grep -q 'bursts are regular'")
set_tests_properties(cli.predict_without_regular_errors_prints_the_overall_ones PROPERTIES LABELS fast)
