# SPDX-License-Identifier: Apache-2.0
# imcbf campaign / falsify / sim --replay (needs IMCBF_BUILD_SIM). The error paths run in every
# build; the campaigns only in the double-precision, uninstrumented build (the default preset),
# so the float, asan and coverage builds do not rerun them. The 10^5-run one is labelled slow.
set(IMCBF_CAMPAIGN_DIR ${CMAKE_CURRENT_BINARY_DIR}/campaign)
file(MAKE_DIRECTORY ${IMCBF_CAMPAIGN_DIR})
set(IMCBF_CHECK ${CMAKE_COMMAND} -DRUNS=2000 -DSEED=7 -DPLANT=model)
set(IMCBF_CHECK_SCRIPT -P ${CMAKE_CURRENT_LIST_DIR}/check_campaign.cmake)
set(IMCBF_CLI "$<TARGET_FILE:imcbf_cli>")

# Error paths: a clear message and exit code 2.
set(IMCBF_BADREPRO ${CMAKE_CURRENT_LIST_DIR})
imcbf_cli_error(replay_missing "replay: cannot open" sim --replay ${IMCBF_BADREPRO}/does-not-exist.json)
imcbf_cli_error(replay_not_json "not valid JSON" sim --replay ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/malformed.json)
imcbf_cli_error(replay_not_reproducer "not an imcbf reproducer file" sim --replay ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/good-short.json)
imcbf_cli_error(replay_bad_state "'velocity_mps' must be an array of 3 numbers" sim --replay ${IMCBF_BADREPRO}/bad-reproducer.json)
imcbf_cli_error(replay_bad_pilot "unknown pilot kind 'joystick'" sim --replay ${IMCBF_BADREPRO}/bad-pilot.json)
imcbf_cli_error(replay_disturbed "sim --replay: only --json, --csv and --plot apply" sim --replay ${IMCBF_BADREPRO}/bad-pilot.json --disturbed)
imcbf_cli_error(sim_nothing "give a scenario or --replay" sim)
imcbf_cli_error(campaign_bad_plant "--plant: reality not in" campaign --plant reality)
imcbf_cli_error(falsify_bad_segments "--segments: 0 is not in [[]1, 64[]]" falsify --segments 0)
# the truth population is validated; an airframe (the filter's configuration of a truth run) has no
# meaning on the model plant, whose runs fly the library defaults
imcbf_cli_error(campaign_population_bad "population: rate lag range must satisfy 0 < min <= max"
                campaign --plant truth --rate-lag-min 60 --rate-lag-max 40 --runs 1 --no-progress)
imcbf_cli_error(falsify_population_bad "population: latency \\+- \\(offset \\+ jitter\\) must stay in"
                falsify --plant truth --latency 0.001 --latency-offset 0.01 --evaluations 1 --no-progress)
imcbf_cli_error(replay_airframe_model "'airframe' only with plant 'truth'" sim --replay ${IMCBF_BADREPRO}/bad-airframe-model.json)

# Long jobs: ETA in the progress line (100 % printed once), the warning above an hour of estimated
# run time, SIGINT (campaign) and SIGTERM (falsify) give a partial summary, JSON marked partial, exit 130.
add_test(NAME campaign_interrupt COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_interrupt.py ${IMCBF_CLI}
         ${IMCBF_CAMPAIGN_DIR}/interrupt)
set_tests_properties(campaign_interrupt PROPERTIES LABELS "campaign;cli" TIMEOUT 600)

if(NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  # A fixed-seed campaign on one rank; its worst run is rerun bit for bit by sim --replay.
  add_test(NAME campaign_model_small COMMAND ${IMCBF_CLI} campaign --runs 2000 --seed 7 --duration 0.5 --no-progress
           --json ${IMCBF_CAMPAIGN_DIR}/small-1.json --worst ${IMCBF_CAMPAIGN_DIR}/small-worst.json)
  set_tests_properties(campaign_model_small PROPERTIES LABELS "campaign" FIXTURES_SETUP campaign_small)
  add_test(NAME campaign_model_small_check COMMAND ${IMCBF_CHECK} -DJSON=${IMCBF_CAMPAIGN_DIR}/small-1.json ${IMCBF_CHECK_SCRIPT})
  set_tests_properties(campaign_model_small_check PROPERTIES LABELS "campaign" FIXTURES_REQUIRED campaign_small)
  imcbf_add_checked_test(campaign_replay_model "\"reproduced\": true" ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/small-worst.json)
  set_tests_properties(campaign_replay_model PROPERTIES LABELS "campaign" FIXTURES_REQUIRED campaign_small)
  # a reproducer whose recorded result is not the run's (a status count changed, no final state):
  # each difference named, "reproduced": false, exit code 3 (a run inside the fence that does not
  # reproduce: the exit-code rule's missed target, not a safety failure)
  add_test(NAME campaign_replay_differs COMMAND ${CMAKE_COMMAND} -DRC=3
           "-DREGEX=NOT reproduced: status_counts\\[0\\]: recorded 1199, replayed 199.*NOT reproduced: the file records no 'final_state'.*\"reproduced\": false"
           -P ${IMCBF_CHECK_RUN} -- ${IMCBF_CLI} sim --replay ${CMAKE_CURRENT_LIST_DIR}/stale-result.json)
  set_tests_properties(campaign_replay_differs PROPERTIES LABELS "campaign;cli")
  # a reproducer that does not reproduce its recorded min h, inside the fence: exit 3, not 1
  add_test(NAME campaign_replay_mismatch_exit COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/truth/check_cli_contract.py
           replay-mismatch ${IMCBF_CLI} ${IMCBF_CAMPAIGN_DIR}/small-worst.json ${IMCBF_CAMPAIGN_DIR}/replay-mismatch)
  set_tests_properties(campaign_replay_mismatch_exit PROPERTIES LABELS "campaign;cli" FIXTURES_REQUIRED campaign_small)
  # Shards by run-index range (--first-run) merge exactly into the campaign above
  foreach(shard 0 1000)
    add_test(NAME campaign_model_shard_${shard} COMMAND ${IMCBF_CLI} campaign --runs 1000 --first-run ${shard} --seed 7
             --duration 0.5 --no-progress --json ${IMCBF_CAMPAIGN_DIR}/shard-${shard}.json)
    set_tests_properties(campaign_model_shard_${shard} PROPERTIES LABELS "campaign" FIXTURES_SETUP campaign_shards)
  endforeach()
  add_test(NAME campaign_model_shards_merge COMMAND ${CMAKE_COMMAND} -DA=${IMCBF_CAMPAIGN_DIR}/shard-0.json
           -DB=${IMCBF_CAMPAIGN_DIR}/shard-1000.json -DWHOLE=${IMCBF_CAMPAIGN_DIR}/small-1.json
           -P ${CMAKE_CURRENT_LIST_DIR}/check_shards.cmake)
  set_tests_properties(campaign_model_shards_merge PROPERTIES LABELS "campaign" FIXTURES_REQUIRED "campaign_small;campaign_shards")
  # the same shards appended to a scratch evidence file (tools/scripts/evidence.py) merge to the whole
  if(IMCBF_PYTHON3)
    add_test(NAME evidence_real_shards COMMAND ${CMAKE_COMMAND} -E env IMCBF_SHARD_A=${IMCBF_CAMPAIGN_DIR}/shard-0.json
             IMCBF_SHARD_B=${IMCBF_CAMPAIGN_DIR}/shard-1000.json IMCBF_WHOLE=${IMCBF_CAMPAIGN_DIR}/small-1.json
             ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/test/evidence/test_evidence.py RealShards)
    set_tests_properties(evidence_real_shards PROPERTIES LABELS "campaign;evidence" FIXTURES_REQUIRED "campaign_small;campaign_shards")
  else()
    imcbf_add_missing_tool_test(evidence_real_shards "campaign;evidence" "python3 not found (Debian: python3)")
  endif()

  # The truth-plant population (campaign.hpp Population: drag, wind and gusts, latency with jitter,
  # rate lag, thrust-curve error, noise) with the ONE configuration of its bounds: no violating run,
  # every run started in S_I (exit code and the field checks).
  add_test(NAME campaign_truth_small COMMAND ${IMCBF_CLI} campaign --plant truth --runs 200 --seed 3 --no-progress
           --json ${IMCBF_CAMPAIGN_DIR}/truth-small.json)
  set_tests_properties(campaign_truth_small PROPERTIES LABELS "campaign;robust" FIXTURES_SETUP campaign_truth)
  add_test(NAME campaign_truth_small_check COMMAND ${CMAKE_COMMAND} -DRUNS=200 -DSEED=3 -DPLANT=truth
           -DJSON=${IMCBF_CAMPAIGN_DIR}/truth-small.json ${IMCBF_CHECK_SCRIPT})
  set_tests_properties(campaign_truth_small_check PROPERTIES LABELS "campaign;robust" FIXTURES_REQUIRED campaign_truth)
  # A population without rate-lag spread and thrust-curve error (its derived tube leaves an S_I in
  # the envelope box): its worst run replays exactly from the reproducer, which records the draw
  # and the airframe.
  add_test(NAME campaign_truth_narrow COMMAND ${IMCBF_CLI} campaign --plant truth --runs 100 --seed 3 --no-progress
           --rate-lag-min 50 --rate-lag-max 50 --thrust-error 0
           --json ${IMCBF_CAMPAIGN_DIR}/truth-narrow.json --worst ${IMCBF_CAMPAIGN_DIR}/truth-narrow-worst.json)
  set_tests_properties(campaign_truth_narrow PROPERTIES LABELS "campaign;robust" FIXTURES_SETUP campaign_truth_narrow)
  add_test(NAME campaign_truth_narrow_check COMMAND ${CMAKE_COMMAND} -DRUNS=100 -DSEED=3 -DPLANT=truth
           -DJSON=${IMCBF_CAMPAIGN_DIR}/truth-narrow.json ${IMCBF_CHECK_SCRIPT})
  set_tests_properties(campaign_truth_narrow_check PROPERTIES LABELS "campaign;robust" FIXTURES_REQUIRED campaign_truth_narrow)
  imcbf_add_checked_test(campaign_replay_truth "\"airframe\": true.*\"reproduced\": true"
                         ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/truth-narrow-worst.json)
  set_tests_properties(campaign_replay_truth PROPERTIES LABELS "campaign;robust" FIXTURES_REQUIRED campaign_truth_narrow)
  # sim --replay --plot: the truth plant's per-step log plotted; the model plant has none (exit 2)
  add_test(NAME campaign_replay_truth_plot COMMAND ${CMAKE_COMMAND} -DRC=0 "-DREGEX=\"reproduced\": true"
           -DEXPECT_FILE=${IMCBF_CAMPAIGN_DIR}/truth-narrow-worst.png -P ${IMCBF_CHECK_RUN}
           -- ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/truth-narrow-worst.json --plot ${IMCBF_CAMPAIGN_DIR}/truth-narrow-worst.png)
  set_tests_properties(campaign_replay_truth_plot PROPERTIES LABELS "campaign;cli" FIXTURES_REQUIRED campaign_truth_narrow)
  add_test(NAME campaign_replay_model_plot COMMAND ${CMAKE_COMMAND} -DRC=2 "-DREGEX=--csv and --plot need a truth-plant reproducer"
           -P ${IMCBF_CHECK_RUN} -- ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/small-worst.json --plot ${IMCBF_CAMPAIGN_DIR}/x.png)
  set_tests_properties(campaign_replay_model_plot PROPERTIES LABELS "campaign;cli" FIXTURES_REQUIRED campaign_small)

  # Falsification on the model plant, short (the 10^4-evaluation figure is run by hand, see the user guide).
  add_test(NAME falsify_model_short COMMAND ${IMCBF_CLI} falsify --evaluations 1000 --seed 1 --no-progress
           --json ${IMCBF_CAMPAIGN_DIR}/falsify.json --worst ${IMCBF_CAMPAIGN_DIR}/falsify-worst.json)
  # exit code 0 only if min_robustness_m >= 0
  set_tests_properties(falsify_model_short PROPERTIES LABELS "campaign" FIXTURES_SETUP campaign_falsify)
  imcbf_add_checked_test(falsify_replay "\"reproduced\": true" ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/falsify-worst.json)
  set_tests_properties(falsify_replay PROPERTIES LABELS "campaign" FIXTURES_REQUIRED campaign_falsify)
  # Falsification on the truth plant over states, stick attacks and the population's parameters
  # (drag, wind and gusts, latency with jitter, rate lag, thrust-curve error, noise; each within its
  # documented bound), the filter configured once from the population's bounds; 300 evaluations,
  # about 13 s. Exit code 0 only if a start in S_I was found and min_robustness_m >= 0. The worst
  # case's reproducer holds the plant draw ("mismatch") and the filter's airframe, both required
  # on replay, and reruns bit for bit.
  add_test(NAME falsify_truth_short COMMAND ${IMCBF_CLI} falsify --plant truth --evaluations 300 --seed 2 --no-progress
           --json ${IMCBF_CAMPAIGN_DIR}/falsify-truth.json --worst ${IMCBF_CAMPAIGN_DIR}/falsify-truth-worst.json)
  set_tests_properties(falsify_truth_short PROPERTIES LABELS "campaign" FIXTURES_SETUP campaign_falsify_truth)
  imcbf_add_checked_test(falsify_truth_replay "\"airframe\": true.*\"reproduced\": true.*\"violations\": 0"
                         ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/falsify-truth-worst.json)
  set_tests_properties(falsify_truth_replay PROPERTIES LABELS "campaign" FIXTURES_REQUIRED campaign_falsify_truth)

  # The CI campaign: 10^5 runs of 0.4 s (160 filter steps each, 1.6e7 steps in all) on the model
  # plant, on 2 MPI ranks when MPI is there, checked field by field. Cost measured: 3.4 ms of CPU
  # per 0.5 s run, so about 2.8 ms per run here: about 140 s on 2 idle cores.
  set(IMCBF_CI_RUNS 100000)
  set(IMCBF_RUN_MPI "")
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
    set(IMCBF_RUN_MPI sh ${CMAKE_CURRENT_LIST_DIR}/mpirun2.sh ${MPIEXEC_EXECUTABLE})
  endif()
  add_test(NAME campaign_model_ci COMMAND ${IMCBF_RUN_MPI} ${IMCBF_CLI} campaign --runs ${IMCBF_CI_RUNS} --seed 1 --duration 0.4
           --no-progress --json ${IMCBF_CAMPAIGN_DIR}/ci.json --reproducers ${IMCBF_CAMPAIGN_DIR}/ci-violations)
  set_tests_properties(campaign_model_ci PROPERTIES LABELS "campaign;slow" TIMEOUT 1200 PROCESSORS 2 FIXTURES_SETUP campaign_ci)
  add_test(NAME campaign_model_ci_check COMMAND ${CMAKE_COMMAND} -DRUNS=${IMCBF_CI_RUNS} -DSEED=1 -DPLANT=model
           -DJSON=${IMCBF_CAMPAIGN_DIR}/ci.json -P ${CMAKE_CURRENT_LIST_DIR}/check_campaign.cmake)
  set_tests_properties(campaign_model_ci_check PROPERTIES LABELS "campaign;slow" FIXTURES_REQUIRED campaign_ci)
  if(IMCBF_RUN_MPI)
    # MPI equivalence: 2 ranks merge to exactly the 1-rank result of campaign_model_small
    imcbf_add_checked_test(campaign_mpi_2ranks "2 ranks" ${IMCBF_RUN_MPI} ${IMCBF_CLI} campaign --runs 2000 --seed 7 --duration 0.5
             --no-progress --json ${IMCBF_CAMPAIGN_DIR}/small-2.json --worst ${IMCBF_CAMPAIGN_DIR}/small-worst-2.json)
    set_tests_properties(campaign_mpi_2ranks PROPERTIES LABELS "campaign;mpi" PROCESSORS 2 FIXTURES_SETUP campaign_mpi)
    add_test(NAME campaign_mpi_equivalence COMMAND ${IMCBF_CHECK} -DJSON=${IMCBF_CAMPAIGN_DIR}/small-2.json
             -DSAME_AS=${IMCBF_CAMPAIGN_DIR}/small-1.json ${IMCBF_CHECK_SCRIPT})
    set_tests_properties(campaign_mpi_equivalence PROPERTIES LABELS "campaign;mpi" FIXTURES_REQUIRED "campaign_small;campaign_mpi")
    add_test(NAME campaign_mpi_same_worst COMMAND ${CMAKE_COMMAND} -E compare_files ${IMCBF_CAMPAIGN_DIR}/small-worst.json
             ${IMCBF_CAMPAIGN_DIR}/small-worst-2.json)
    set_tests_properties(campaign_mpi_same_worst PROPERTIES LABELS "campaign;mpi" FIXTURES_REQUIRED "campaign_small;campaign_mpi")
  else()
    # without MPI the 2-rank test is skipped with a message outside CI, failed under CI=true
    include(${PROJECT_SOURCE_DIR}/cmake/skip_or_fail.cmake)
    imcbf_add_missing_tool_test(campaign_mpi_2ranks "campaign;mpi" "MPI not found (Debian: libopenmpi-dev openmpi-bin)")
  endif()

  # The CI gate of the truth population: 30,000 runs of 0.5 s (enough to see a 1e-4 rate) with
  # the one configuration of the population's bounds, on 2 MPI ranks when MPI is there, checked
  # field by field. Cost measured (CPU time, 0.5 s runs): 54 runs per CPU-second when the starts
  # are in S_I (5.6 s for 300 runs of a population whose tube leaves an S_I), so about 560 CPU-s,
  # under 5 minutes on 2 idle cores; 30 run indices per CPU-second when no start is in S_I (4096
  # rejected draws each), about 1,000 CPU-s.
  set(IMCBF_CI_TRUTH_RUNS 30000)
  add_test(NAME campaign_truth_ci COMMAND ${IMCBF_RUN_MPI} ${IMCBF_CLI} campaign --plant truth --runs ${IMCBF_CI_TRUTH_RUNS}
           --seed 1 --no-progress --json ${IMCBF_CAMPAIGN_DIR}/truth-ci.json --reproducers ${IMCBF_CAMPAIGN_DIR}/truth-ci-violations)
  set_tests_properties(campaign_truth_ci PROPERTIES LABELS "campaign;robust;slow" TIMEOUT 3600 PROCESSORS 2
                       FIXTURES_SETUP campaign_truth_ci)
  add_test(NAME campaign_truth_ci_check COMMAND ${CMAKE_COMMAND} -DRUNS=${IMCBF_CI_TRUTH_RUNS} -DSEED=1 -DPLANT=truth
           -DJSON=${IMCBF_CAMPAIGN_DIR}/truth-ci.json -P ${CMAKE_CURRENT_LIST_DIR}/check_campaign.cmake)
  set_tests_properties(campaign_truth_ci_check PROPERTIES LABELS "campaign;robust;slow" FIXTURES_REQUIRED campaign_truth_ci)

  # The corners of the declared bounds (--corners): 4 s runs started 3-15 m from a face and pushed
  # into it at full authority (bang-bang rates, full-throttle climbs, sinks, full tilt), drag,
  # latency, jitter, rate lag and thrust error at their ends or between, against the one
  # configuration of 12.5 +- 12.5 ms. Gated: no violating run, every start in S_I, at least 90 % of
  # the runs within 2 m of a face. Cost measured: about 9 runs per CPU-second, so 5,000 runs are
  # about 560 CPU-s, under 5 minutes on 2 idle cores.
  set(IMCBF_CI_CORNER_RUNS 5000)
  set(IMCBF_CORNER_POPULATION --plant truth --corners --duration 4 --latency 0.0125 --latency-offset 0.0125 --latency-jitter 0)
  add_test(NAME campaign_truth_corners COMMAND ${IMCBF_RUN_MPI} ${IMCBF_CLI} campaign ${IMCBF_CORNER_POPULATION}
           --runs ${IMCBF_CI_CORNER_RUNS} --seed 1 --no-progress --json ${IMCBF_CAMPAIGN_DIR}/truth-corners.json
           --worst ${IMCBF_CAMPAIGN_DIR}/truth-corners-worst.json --reproducers ${IMCBF_CAMPAIGN_DIR}/truth-corners-violations)
  set_tests_properties(campaign_truth_corners PROPERTIES LABELS "campaign;robust;slow" TIMEOUT 3600 PROCESSORS 2
                       FIXTURES_SETUP campaign_truth_corners)
  add_test(NAME campaign_truth_corners_check COMMAND ${CMAKE_COMMAND} -DRUNS=${IMCBF_CI_CORNER_RUNS} -DSEED=1 -DPLANT=truth
           -DREACHED_PERCENT=90 -DJSON=${IMCBF_CAMPAIGN_DIR}/truth-corners.json -P ${CMAKE_CURRENT_LIST_DIR}/check_campaign.cmake)
  set_tests_properties(campaign_truth_corners_check PROPERTIES LABELS "campaign;robust;slow" FIXTURES_REQUIRED campaign_truth_corners)
  # its worst run replays bit for bit: status counts, distances and the final state
  imcbf_add_checked_test(campaign_truth_corners_replay "\"differences\": \\[\\].*\"reproduced\": true"
                         ${IMCBF_CLI} sim --replay ${IMCBF_CAMPAIGN_DIR}/truth-corners-worst.json)
  set_tests_properties(campaign_truth_corners_replay PROPERTIES LABELS "campaign;robust;slow" FIXTURES_REQUIRED campaign_truth_corners)

  # The falsifier from the corners against the same configuration: the corner attacks (216
  # evaluations), then the global search; 600 evaluations, about 55 CPU-s. Exit code 0 only if
  # min_robustness_m >= 0. The figure of 10^4 evaluations is `tools/scripts/falsify-corners.sh`.
  add_test(NAME falsify_truth_corners COMMAND ${IMCBF_CLI} falsify ${IMCBF_CORNER_POPULATION} --evaluations 600 --seed 1
           --no-progress --json ${IMCBF_CAMPAIGN_DIR}/falsify-corners.json --worst ${IMCBF_CAMPAIGN_DIR}/falsify-corners-worst.json)
  set_tests_properties(falsify_truth_corners PROPERTIES LABELS "campaign;robust;slow" TIMEOUT 1800)
endif()
