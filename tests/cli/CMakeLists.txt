# CLI tests: each subcommand on a fixture; malformed inputs give the documented message and exit
# status (0 success, 1 bad input, 2 bad command line). Fixtures: tests/data (see its READMEs).
set(FIX ${PROJECT_SOURCE_DIR}/tests/data)

# --- track, steps, eval-track (issue 2) -------------------------------------------------------
set(WALK ${FIX}/msilc/5dd3bbcc44333f00067aa7fc.txt)
apmap_add_cli_test(track_msilc EXIT 0
  STDOUT "start \\(194\\.50, 132\\.45\\) m from the log's first ground-truth point.*"
  COMMAND track ${WALK} -o track_msilc)
apmap_add_cli_test(track_msilc_json EXIT 0
  STDOUT "\"measurements_csv\": \"track_json/measurements.csv\""
  COMMAND track ${WALK} -o track_json --json --thesis)
apmap_add_cli_test(track_given_start EXIT 0
  STDOUT "start \\(1\\.00, 2\\.00\\) m from given; heading 90\\.0° from given"
  COMMAND track ${WALK} -o track_given --start 1,2 --heading 90)
apmap_add_cli_test(track_ipin EXIT 0 STDOUT "\\(ipin\\)" COMMAND track ${FIX}/ipin/ipin_walk.txt -o track_ipin)
apmap_add_cli_test(track_bad_number EXIT 1
  STDERR "^apmap: .*ipin_bad_number\\.txt:[0-9]+: "
  COMMAND track ${FIX}/ipin/ipin_bad_number.txt -o track_bad)
apmap_add_cli_test(track_missing_file EXIT 2 STDERR "does not exist|not exist"
  COMMAND track ${FIX}/no-such-log.txt)
apmap_add_cli_test(track_two_step_models EXIT 2 STDERR "excludes"
  COMMAND track ${WALK} --step-length 0.8 --weinberg 0.5)
apmap_add_cli_test(track_bad_step_length EXIT 2 STDERR "step-length"
  COMMAND track ${WALK} --step-length -1)
apmap_add_cli_test(track_start_needs_two_values EXIT 2 STDERR "start"
  COMMAND track ${WALK} --start 1)
apmap_add_cli_test(steps_oxford EXIT 0 STDOUT "[0-9]+ steps \\(ground truth [0-9]+, error [-+][0-9.]+ %"
  COMMAND steps ${FIX}/oxford/user1_hand_1506421989895_first600.csv)
apmap_add_cli_test(steps_json EXIT 0 STDOUT "\"steps\": [0-9]+"
  COMMAND steps ${WALK} --json)
apmap_add_cli_test(eval_track EXIT 0 STDOUT "thesis:  c = -0\\.2398 m, k1 = 0\\.0152 m/s, k2 = 0\\.1081"
  COMMAND eval-track ${WALK})
apmap_add_cli_test(eval_track_json EXIT 0 STDOUT "\"median_m\""
  COMMAND eval-track ${WALK} --json)
apmap_add_cli_test(eval_track_needs_truth EXIT 1 STDERR "needs at least two ground-truth points"
  COMMAND eval-track ${FIX}/oxford/user1_hand_1506421989895_first600.csv)
