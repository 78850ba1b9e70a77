# SPDX-License-Identifier: Apache-2.0
# Tests of the truth simulator and the imcbf program (needs IMCBF_BUILD_SIM).
add_executable(test_truth_plant ${CMAKE_CURRENT_LIST_DIR}/test_truth_plant.cpp)
target_link_libraries(test_truth_plant PRIVATE imcbf_truth PkgConfig::CMOCKA)
add_test(NAME truth_plant COMMAND test_truth_plant)
set_tests_properties(truth_plant PROPERTIES LABELS "truth" TIMEOUT 600)

# The braking reference: the analytic lower bound of the stopping distance against closed forms,
# and the NLopt multi-start never below it.
add_executable(test_braking ${CMAKE_CURRENT_LIST_DIR}/test_braking.cpp)
target_link_libraries(test_braking PRIVATE imcbf_truth PkgConfig::CMOCKA)
add_test(NAME braking_bound COMMAND test_braking)
set_tests_properties(braking_bound PROPERTIES LABELS "truth" TIMEOUT 600)

add_executable(test_scenarios ${CMAKE_CURRENT_LIST_DIR}/test_scenarios.cpp ${PROJECT_SOURCE_DIR}/tools/cli/scenario_file.cpp)
target_include_directories(test_scenarios PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(test_scenarios PRIVATE imcbf_truth imcbf_cli_io nlohmann_json::nlohmann_json)
# 252 km/h (70 m/s) at the wall: the filter cannot brake in less than the lower bound
add_test(NAME scenario_horizontal-252 COMMAND test_scenarios ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/horizontal-252.json)
set_tests_properties(scenario_horizontal-252 PROPERTIES LABELS "scenario;slow" TIMEOUT 900)
foreach(sc paper-horizontal paper-freefall horizontal-150 wall-slide)
  add_test(NAME scenario_${sc} COMMAND test_scenarios ${sc})
  # disturbed plant, flown with the robust layer of the default airframe (the default)
  add_test(NAME scenario_${sc}_disturbed COMMAND test_scenarios ${sc} --disturbed)
  # the undisturbed runs include the NLopt braking optimum: minutes under the sanitizers ("slow")
  set_tests_properties(scenario_${sc} PROPERTIES LABELS "scenario;slow" TIMEOUT 900)
  set_tests_properties(scenario_${sc}_disturbed PROPERTIES LABELS "scenario" TIMEOUT 900)
endforeach()

# the robust layer on the truth plant: the tube against measured model error, the monitor
add_executable(test_robust_truth ${CMAKE_CURRENT_LIST_DIR}/test_robust_truth.cpp)
target_link_libraries(test_robust_truth PRIVATE imcbf_truth)
foreach(mode tube monitor terms)
  add_test(NAME robust_truth_${mode} COMMAND test_robust_truth ${mode})
  set_tests_properties(robust_truth_${mode} PROPERTIES LABELS "truth;robust" TIMEOUT 900)
  if(mode STREQUAL "tube" OR mode STREQUAL "terms")
    set_tests_properties(robust_truth_${mode} PROPERTIES LABELS "truth;robust;slow")  # 417 CVODE replays: minutes under ASan
  endif()
endforeach()
# The saturation class's committed reproducer (test/campaign/ceiling-climb-corner.json): it holds
# on the filter it names, and crosses with the exact-model settings (its negative control). A
# reproducer is bound to the real type that wrote it (double), so the float build does not read it.
if(NOT IMCBF_USE_FLOAT)
  add_executable(test_corner_reproducer ${CMAKE_CURRENT_LIST_DIR}/test_corner_reproducer.cpp)
  target_link_libraries(test_corner_reproducer PRIVATE imcbf_campaign)
  imcbf_add_checked_test(corner_reproducer "corner reproducer: default holds, negative control crosses"
                         $<TARGET_FILE:test_corner_reproducer> ${PROJECT_SOURCE_DIR}/test/campaign/ceiling-climb-corner.json)
  set_tests_properties(corner_reproducer PROPERTIES LABELS "truth;robust")
endif()
# The latency sweep: one configuration for 12.5 +- 12.5 ms against true latencies 0..25 ms
# (aggressive and random pilots on the disturbed truth plant): no crossing.
add_executable(test_latency_sweep ${CMAKE_CURRENT_LIST_DIR}/test_latency_sweep.cpp)
target_link_libraries(test_latency_sweep PRIVATE imcbf_truth imcbf_campaign imcbf_closedloop)
# 51 latencies (0-25 ms in 0.5 ms) x 20 pilots of 8 s, in two shards (the even and the odd steps)
foreach(shard 0 1)
  add_test(NAME latency_sweep_${shard} COMMAND test_latency_sweep ${shard} 2)
  set_tests_properties(latency_sweep_${shard} PROPERTIES LABELS "truth;robust" TIMEOUT 1800)
endforeach()
# (the population campaign on the truth plant is campaign_truth_population in test/campaign/campaign_tests.cmake)

# CLI error paths: a clear message and exit code 2 (both checked by cmake/check_run.cmake).
set(IMCBF_BAD ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)
function(imcbf_cli_error name regex)
  add_test(NAME cli_error_${name} COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=${regex}" -P ${IMCBF_CHECK_RUN}
           -- "$<TARGET_FILE:imcbf_cli>" ${ARGN})
  set_tests_properties(cli_error_${name} PROPERTIES LABELS "cli")
endfunction()
imcbf_cli_error(unknown_scenario "unknown scenario 'no-such-scenario'" sim no-such-scenario)
imcbf_cli_error(missing_file "cannot open the file" sim ${IMCBF_BAD}/does-not-exist.json)
imcbf_cli_error(malformed "not valid JSON" sim ${IMCBF_BAD}/malformed.json)
imcbf_cli_error(missing_name "missing required field 'name'" sim ${IMCBF_BAD}/missing-name.json)
imcbf_cli_error(unknown_field "plant: unknown field 'dragg_linear_per_s'" sim ${IMCBF_BAD}/unknown-field.json)
imcbf_cli_error(wrong_type "initial.position_m: must be an array of 3 numbers" sim ${IMCBF_BAD}/wrong-type.json)
imcbf_cli_error(bad_value "bad-filter.json: settings.fine_steps: is outside its documented range \\[0, 7\\], is 9" sim ${IMCBF_BAD}/bad-filter.json)
imcbf_cli_error(bad_step "bad-step.json: settings.step_dt: must be an integer multiple of settings.control_period \\(0.0025 s\\)" sim ${IMCBF_BAD}/bad-step.json)
imcbf_cli_error(small_fence "bad-small-fence.json: fence: has no position as far from every constraint as the stopping margin \\(0.08[0-9]* m\\)" sim ${IMCBF_BAD}/bad-small-fence.json)
imcbf_cli_error(bad_option "--mode: warp not in" sim paper-freefall --mode warp)
imcbf_cli_error(bad_replay "bad-sticks.csv:3: expected 5 numbers" sim ${IMCBF_BAD}/replay-bad.json)
imcbf_cli_error(bad_robust "filter.model_error_accel_mps2: must be >= 0" sim ${IMCBF_BAD}/bad-robust.json)
# the airframe's validation report: field, rule, limits and value
imcbf_cli_error(bad_airframe "bad-airframe.json: airframe.rate_lag_min: must not exceed airframe.rate_lag_max \\(40 1/s\\)" sim ${IMCBF_BAD}/bad-airframe.json)
imcbf_cli_error(bad_airframe_range "bad-airframe-range.json: airframe.thrust_error: is outside its documented range \\[0, 0.5\\], is 0.7"
                sim ${IMCBF_BAD}/bad-airframe-range.json)
imcbf_cli_error(unknown_airframe_field "airframe: unknown field 'latency_ms'" sim ${IMCBF_BAD}/unknown-airframe-field.json)
# every option and field checked: finiteness, whole numbers, seeds, duplicate keys, physical range,
# the start in the domain and inside the fence; every usage error is exit code 2
imcbf_cli_error(usage_unknown_option "--bogus" sim paper-freefall --bogus)
imcbf_cli_error(option_beta_nan "--beta: 'nan' is not finite" sim paper-freefall --beta nan)
imcbf_cli_error(option_duration_nan "--duration: 'nan' is not finite" campaign --duration nan --runs 1 --no-progress)
imcbf_cli_error(option_seed_negative "--seed: '-1' is not a whole number" campaign --seed -1 --runs 1 --no-progress)
imcbf_cli_error(option_states_fraction "--states: '2.5' is not a whole number" accuracy --states 2.5)
imcbf_cli_error(field_seed_float "pilot.seed: must be a whole number" sim ${IMCBF_BAD}/bad-seed-float.json)
imcbf_cli_error(field_steps_fraction "filter.steps: must be a whole number" sim ${IMCBF_BAD}/bad-steps-fraction.json)
imcbf_cli_error(field_duplicate_key "duplicate-key.json: duplicate field 'duration_s'" sim ${IMCBF_BAD}/duplicate-key.json)
imcbf_cli_error(field_speed "initial.velocity_mps: speed 200 m/s is above the model's speed_limit 100 m/s" sim ${IMCBF_BAD}/bad-speed.json)
imcbf_cli_error(field_speed_huge "initial.velocity_mps: speed 1e[+]308 m/s is above" sim ${IMCBF_BAD}/bad-speed-huge.json)
imcbf_cli_error(field_wind "plant.wind_mps: [|]wind[|] must be <= 30" sim ${IMCBF_BAD}/bad-wind.json)
imcbf_cli_error(field_outside_fence "initial.position_m: [[]130, 0, 20[]] is not inside the fence" sim ${IMCBF_BAD}/outside-fence.json)
imcbf_cli_error(replay_duplicate_key "duplicate field 'seed'" sim --replay ${IMCBF_BAD}/duplicate-key-replay.json)
# every output write checked: exit 2 with the path
imcbf_cli_error(output_sim_json "cannot write '/nonexistent/x.json'" sim paper-freefall --no-braking-optimum --json /nonexistent/x.json)
imcbf_cli_error(output_sim_csv "cannot write '/nonexistent/x.csv'" sim paper-freefall --no-braking-optimum --csv /nonexistent/x.csv)
imcbf_cli_error(output_accuracy_json "cannot write '/nonexistent/acc.json'" accuracy --states 1 --config default --json /nonexistent/acc.json)
imcbf_cli_error(output_compare_json "cannot write '/nonexistent/cmp.json'" compare pendulum --json /nonexistent/cmp.json)
imcbf_cli_error(output_paper_dir "cannot create '/proc/imcbf-paper'" paper --out /proc/imcbf-paper)
imcbf_cli_error(output_campaign_json "cannot write '/nonexistent/c.json'" campaign --runs 1 --no-progress --json /nonexistent/c.json)
# --help: the exit-code table, every default, exit 0
add_test(NAME cli_help COMMAND ${CMAKE_COMMAND} -DRC=0 "-DREGEX=--duration FLOAT:FINITE in [[]0.0025, 60[]]=0.5.*Exit codes \\(every subcommand.*130  interrupted"
         -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" campaign --help)
set_tests_properties(cli_help PROPERTIES LABELS "cli")

# A scenario file's "airframe" object configures the filter and the latency compensation through
# imcbf_airframe_config: the JSON reports the derived compensation, latency bound and tube (0.02 and
# 0.005 s exactly in double; in the float build the float nearest to them, printed as a double).
imcbf_add_checked_test(cli_airframe_scenario_file
  "\"latency_compensation_s\": (0.02|0.019999999552965164),.*\"latency_uncertainty_s\": (0.005|0.004999999888241291),.*\"tube_accel_mps2\": [1-9].*\"scenario\": \"airframe-short\".*\"violations\": 0"
  "$<TARGET_FILE:imcbf_cli>" sim ${IMCBF_BAD}/airframe-short.json --no-braking-optimum)
set_tests_properties(cli_airframe_scenario_file PROPERTIES LABELS "cli;robust")

# robust margins from a scenario file (estimation bounds only, latency compensation) on the
# disturbed plant: inside the fence, and the JSON reports the margins used
imcbf_add_checked_test(cli_robust_scenario_file
  "\"latency_compensation_s\": 0.025.*\"position_uncertainty_m\": 0.0[56].*\"scenario\": \"robust-estimation-only.disturbed\".*\"violations\": 0"
  "$<TARGET_FILE:imcbf_cli>" sim ${IMCBF_BAD}/robust-estimation-only.json --disturbed --no-braking-optimum)
set_tests_properties(cli_robust_scenario_file PROPERTIES LABELS "cli;robust")

# --disturbed flies the safe default (the default airframe and latency compensation: inside the
# fence); --exact-model flies the exact-model settings on the same plant (no compensation; the
# 25 ms of latency take the drone through the barrier, so the run exits 1 with its violations).
imcbf_add_checked_test(cli_disturbed_safe_default
  "\"latency_compensation_s\": 0[.]025[0-9]*,.*\"scenario\": \"paper-freefall[+]disturbed[+]margins\".*\"violations\": 0"
  "$<TARGET_FILE:imcbf_cli>" sim paper-freefall --disturbed --no-braking-optimum)
add_test(NAME cli_disturbed_exact_model COMMAND ${CMAKE_COMMAND} -DRC=1
  "-DREGEX=\"latency_compensation_s\": 0[.]0,.*\"scenario\": \"paper-freefall[+]disturbed[+]exact-model\".*\"violations\": [1-9]"
  -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" sim paper-freefall --disturbed --exact-model --no-braking-optimum)
set_tests_properties(cli_disturbed_safe_default cli_disturbed_exact_model PROPERTIES LABELS "cli;robust")
imcbf_cli_error(exact_model_margins "--margins excludes --exact-model" sim paper-freefall --exact-model --margins)

# Replay of stick inputs from CSV runs end to end inside the fence (the parser's error path is
# cli_error_bad_replay above).
imcbf_add_checked_test(cli_replay "\"scenario\": \"replay-short\".*\"violations\": 0"
  "$<TARGET_FILE:imcbf_cli>" sim ${IMCBF_BAD}/replay-short.json --no-braking-optimum)
set_tests_properties(cli_replay PROPERTIES LABELS "cli")

# A good scenario file runs and its JSON has the documented fields.
imcbf_add_checked_test(cli_scenario_file
  "\"braking_efficiency\".*\"final_state\".*\"min_distance_m\".*\"min_lambda\".*\"scenario\": \"good-short\".*\"top_speed_kmh\".*\"violations\": 0"
  "$<TARGET_FILE:imcbf_cli>" sim ${IMCBF_BAD}/good-short.json --no-braking-optimum)
set_tests_properties(cli_scenario_file PROPERTIES LABELS "cli")

# The backup-set CBF QP baseline and the Fig. 4 comparison.
add_executable(test_backup_qp ${CMAKE_CURRENT_SOURCE_DIR}/qp/test_backup_qp.cpp ${PROJECT_SOURCE_DIR}/tools/cli/compare.cpp)
target_include_directories(test_backup_qp PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(test_backup_qp PRIVATE imcbf_qp imcbf_truth imcbf_cli_io nlohmann_json::nlohmann_json PkgConfig::CMOCKA)
add_test(NAME backup_qp COMMAND test_backup_qp)
set_tests_properties(backup_qp PROPERTIES LABELS "qp" TIMEOUT 600)
add_test(NAME backup_qp_quadrotor COMMAND test_backup_qp quadrotor)
set_tests_properties(backup_qp_quadrotor PROPERTIES LABELS "qp;slow" TIMEOUT 900)

# imcbf campaign, falsify and sim --replay.
include(${CMAKE_CURRENT_LIST_DIR}/../campaign/campaign_tests.cmake)

# No shell anywhere: a hostile scenario name and hostile output paths (quotes, ';', '$()',
# backquotes, newlines, spaces) go to the plot scripts and to the folders as data; no command in
# them runs (sim --plot, compare --plot, paper --out).
add_test(NAME cli_no_shell COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_no_shell.py "$<TARGET_FILE:imcbf_cli>"
         ${CMAKE_CURRENT_BINARY_DIR}/no_shell --paper)
set_tests_properties(cli_no_shell PROPERTIES LABELS "cli" TIMEOUT 300)

# The plot: top-down view with the fence, h as the distance to the fence, labelled stick panels,
# stdout of sim --plot parseable JSON (needs /usr/bin/python3 with matplotlib, as the plots do).
add_test(NAME cli_plot_content COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_plot.py "$<TARGET_FILE:imcbf_cli>"
         ${PROJECT_SOURCE_DIR}/tools/plot/plot_sim.py ${CMAKE_CURRENT_BINARY_DIR}/plot_content)
set_tests_properties(cli_plot_content PROPERTIES LABELS "cli" TIMEOUT 300)

# The README's firmware example, compiled as written in README.md, on the truth plant with 25 ms of
# navigation latency against hostile pilots (readme_example_latency), and with the latency estimate
# off by one control period either way (readme_example_timing): no crossing.
set(IMCBF_README_EXAMPLE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.c)
add_custom_command(OUTPUT ${IMCBF_README_EXAMPLE}
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DOUT=${IMCBF_README_EXAMPLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/extract_readme_example.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/cmake/extract_readme_example.cmake
  COMMENT "README.md: the firmware example")
add_executable(test_readme_example ${CMAKE_CURRENT_LIST_DIR}/test_readme_example.cpp ${IMCBF_README_EXAMPLE}
               ${CMAKE_CURRENT_LIST_DIR}/readme_example_access.c)
set_source_files_properties(${IMCBF_README_EXAMPLE} PROPERTIES HEADER_FILE_ONLY TRUE)  # compiled through the accessor
target_include_directories(test_readme_example PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(test_readme_example PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wdouble-promotion>)
target_link_libraries(test_readme_example PRIVATE imcbf_truth)
foreach(mode latency timing)
  add_test(NAME readme_example_${mode} COMMAND test_readme_example ${mode})
  set_tests_properties(readme_example_${mode} PROPERTIES LABELS "truth;robust" TIMEOUT 1800)
endforeach()
# The program against its own rules (test/truth/check_cli_contract.py): one exit-code rule, the
# options the documents give exist, nothing left beside a plot.
imcbf_cli_error(unknown_command "unknown command 'frobnicate' \\(commands: sim, accuracy" frobnicate)
add_test(NAME cli_error_accuracy_unknown_config COMMAND ${CMAKE_COMMAND} -DRC=2
         "-DREGEX=--config: unknown configuration 'nosuch' \\(known: .*default" "-DFORBID=max_abs_err_m"
         -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" accuracy --config nosuch)
# a plot name that is not .png: a clean error before flying (no traceback, no JSON of a run)
add_test(NAME cli_error_plot_not_png COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--plot: 'x.txt' is not a .png file name"
         "-DFORBID=Traceback|top_speed_kmh" -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" sim paper-freefall --plot x.txt)
# every output path is checked before the work: sim prints no run, a campaign or falsification that
# could not be written would run for hours (a billion runs: the test's timeout fails a late check)
add_test(NAME cli_output_first_sim COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--json: cannot write '/nonexistent/x.json'"
         "-DFORBID=top_speed_kmh" -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" sim paper-horizontal --json /nonexistent/x.json)
add_test(NAME cli_output_first_csv COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--csv: cannot write '${CMAKE_CURRENT_BINARY_DIR}': it is a folder"
         "-DFORBID=top_speed_kmh" -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" sim paper-horizontal --csv ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli_output_first_campaign COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--json: cannot write '/nonexistent/x.json'"
         -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" campaign --runs 1000000000 --no-progress --json /nonexistent/x.json)
add_test(NAME cli_output_first_falsify COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--worst: cannot write '/nonexistent/w.json'"
         -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" falsify --evaluations 100000000 --no-progress --worst /nonexistent/w.json)
add_test(NAME cli_output_first_reproducers COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--reproducers: cannot create '${CMAKE_CURRENT_BINARY_DIR}/CTestTestfile.cmake/x': .* is not a folder"
         -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" campaign --runs 1000000000 --no-progress
         --reproducers ${CMAKE_CURRENT_BINARY_DIR}/CTestTestfile.cmake/x)
set_tests_properties(cli_error_accuracy_unknown_config cli_error_plot_not_png cli_output_first_sim cli_output_first_csv
                     cli_output_first_campaign cli_output_first_falsify cli_output_first_reproducers
                     PROPERTIES LABELS "cli" TIMEOUT 20)
# --help states the rule, with the code of a missed target apart from a safety failure
add_test(NAME cli_help_exit_rule COMMAND ${CMAKE_COMMAND} -DRC=0
         "-DREGEX=1    safety failure.*2    bad usage.*3    a quality target missed with no safety failure"
         "-DFORBID=--no-progress[{]" -P ${IMCBF_CHECK_RUN} -- "$<TARGET_FILE:imcbf_cli>" falsify --help)
set_tests_properties(cli_help_exit_rule PROPERTIES LABELS "cli")
# sim --margins flies the latency it compensates: the monitor sees no latency mismatch
imcbf_add_checked_test(cli_margins_plant_latency
  "\"plant\": [{][^}]*\"latency_s\": 0.025[0-9]*,.*\"latency_compensation_s\": 0.025[0-9]*,.*\"monitor_latency_flags\": 0,"
  "$<TARGET_FILE:imcbf_cli>" sim paper-freefall --margins --no-braking-optimum)
set_tests_properties(cli_margins_plant_latency PROPERTIES LABELS "cli;robust")
# paper and paper --margins: the exit code follows the table (1 crossing, 3 MISSED, else 0), and
# the --margins plant has the compensated latency (about 20 s each)
foreach(variant plain margins)
  set(_flag "")
  if(variant STREQUAL "margins")
    set(_flag --margins)
  endif()
  add_test(NAME cli_paper_exit_rule_${variant} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_cli_contract.py paper
           "$<TARGET_FILE:imcbf_cli>" ${CMAKE_CURRENT_BINARY_DIR}/paper_${variant} ${_flag})
  set_tests_properties(cli_paper_exit_rule_${variant} PROPERTIES LABELS "cli" TIMEOUT 600)
endforeach()
# every `imcbf <command> ... --option` of the README, the user guide and the firmware README exists
add_test(NAME cli_docs_options COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_cli_contract.py docs-options
         "$<TARGET_FILE:imcbf_cli>" ${PROJECT_SOURCE_DIR}/docs/user-guide.md ${PROJECT_SOURCE_DIR}/README.md
         ${PROJECT_SOURCE_DIR}/firmware/README.md)
# sim --plot and compare pendulum --plot write the PNG and nothing beside it
add_test(NAME cli_plot_no_leftovers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_cli_contract.py no-leftovers
         "$<TARGET_FILE:imcbf_cli>" ${CMAKE_CURRENT_BINARY_DIR}/plot_leftovers)
set_tests_properties(cli_docs_options cli_plot_no_leftovers PROPERTIES LABELS "cli" TIMEOUT 300)
