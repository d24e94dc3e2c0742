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
# Survey mode with a floor plan (fusion/floor_plan_matching.h): the path kept inside the walls.
apmap_add_cli_test(track_floor_map EXIT 0 STDOUT "\"matched_to_floor_plan\": true"
  COMMAND track ${WALK} --floor-map ${FIX}/position/box_floor.geojson -o track_floor_map --json)
apmap_add_cli_test(track_floor_map_or_pin EXIT 2 STDERR "two survey modes"
  COMMAND track ${WALK} --floor-map ${FIX}/position/box_floor.geojson --pin-waypoints -o track_fm2)
apmap_add_cli_test(track_bad_floor_map EXIT 1 STDERR "bad_floor\\.geojson: not valid JSON"
  COMMAND track ${WALK} --floor-map ${FIX}/position/bad_floor.geojson -o track_fm3)
# Both checked before the log is read (and so before its replay): a bad log is never reached.
apmap_add_cli_test(track_floor_map_or_pin_first EXIT 2 STDERR "two survey modes"
  COMMAND track ${FIX}/ipin/ipin_bad_number.txt --floor-map ${FIX}/position/box_floor.geojson
          --pin-waypoints -o track_fm4)
apmap_add_cli_test(track_bad_floor_map_first EXIT 1 STDERR "bad_floor\\.geojson: not valid JSON"
  COMMAND track ${FIX}/ipin/ipin_bad_number.txt --floor-map ${FIX}/position/bad_floor.geojson
          -o track_fm5)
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
# Heading sources and survey mode (issue 10).
apmap_add_cli_test(track_heading_source_bad EXIT 2 STDERR "heading-source"
  COMMAND track ${WALK} --heading-source compass)
apmap_add_cli_test(track_map_rotation_needs_absolute_source EXIT 2 STDERR "needs --heading-source"
  COMMAND track ${WALK} --map-rotation-deg 5)
apmap_add_cli_test(track_map_rotation_out_of_range EXIT 2 STDERR "map-rotation-deg"
  COMMAND track ${WALK} --heading-source ahrs --map-rotation-deg 1000)
apmap_add_cli_test(track_rotation_vector_needs_it_in_the_log EXIT 1 STDERR "has no rotation vector"
  COMMAND track ${FIX}/ipin/ipin_walk.txt --heading-source rotation-vector -o track_rv_ipin)
apmap_add_cli_test(track_heading_ahrs EXIT 0 STDOUT "steps, "
  COMMAND track ${WALK} --heading-source ahrs -o track_ahrs)
apmap_add_cli_test(track_pin_waypoints EXIT 0 STDOUT "\"pinned_to_waypoints\": true"
  COMMAND track ${WALK} --pin-waypoints --heading-source rotation-vector --json -o track_pinned)
apmap_add_cli_test(track_pin_waypoints_needs_truth EXIT 1 STDERR "needs at least two ground-truth"
  COMMAND track ${FIX}/oxford/user1_hand_1506421989895_first600.csv --pin-waypoints -o track_pin_ox)
apmap_add_cli_test(eval_track_absolute_heading EXIT 0 STDOUT "map rotation \\(leave-one-walk-out\\)"
  COMMAND eval-track ${WALK} ${WALK} --heading-source rotation-vector --absolute-heading)
apmap_add_cli_test(eval_track_absolute_needs_source EXIT 2 STDERR "needs --heading-source"
  COMMAND eval-track ${WALK} --absolute-heading)
apmap_add_cli_test(track_absolute_start_needs_rotation EXIT 2 STDERR "needs --map-rotation-deg"
  COMMAND track ${WALK} --heading-source rotation-vector --absolute-start)
apmap_add_cli_test(track_absolute_start EXIT 0 STDOUT "steps, "
  COMMAND track ${WALK} --heading-source rotation-vector --map-rotation-deg -4 --absolute-start -o track_abs_start)
apmap_add_cli_test(eval_track_fitted_step_length EXIT 0 STDOUT "fitted step scale"
  COMMAND eval-track ${WALK} ${WALK} --fitted-step-length)
apmap_add_cli_test(eval_track_needs_truth EXIT 1 STDERR "needs at least two ground-truth points"
  COMMAND eval-track ${FIX}/oxford/user1_hand_1506421989895_first600.csv)

# --- IMU characterisation: allan, calibrate, simulate imu|ins (issue 3) ----------------------
set(IMU_DATA ${PROJECT_SOURCE_DIR}/tests/data/imu)
# NIST SP 1065 NBS14 10-point values: ADEV(1) = 91.22945, ADEV(2) = 115.8082.
apmap_add_cli_test(imu_allan_nbs14 EXIT 0 STDOUT "91\\.2294.*8 +[0-9.]+ +[0-9.]+"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 1,2)
apmap_add_cli_test(imu_allan_nbs14_json EXIT 0 STDOUT "\"deviation\": 115\\.8082"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 1,2 --json)
apmap_add_cli_test(imu_allan_nbs14_overlap EXIT 0 STDOUT "85\\.952"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 2 --overlap)
apmap_add_cli_test(imu_allan_nbs14_hdev EXIT 0 STDOUT "70\\.806"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 1 --stat hdev)
apmap_add_cli_test(imu_allan_needs_rate EXIT 1 STDERR "give --rate HZ"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt)
apmap_add_cli_test(imu_allan_bad_text EXIT 1 STDERR "bad_text\\.txt:3: expected one finite number"
  COMMAND allan ${IMU_DATA}/bad_text.txt --rate 10)
apmap_add_cli_test(imu_allan_nan EXIT 1 STDERR "bad_nan\\.txt:3:"
  COMMAND allan ${IMU_DATA}/bad_nan.txt --rate 10)
apmap_add_cli_test(imu_allan_too_short EXIT 1 STDERR "log too short for tau = 5"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 5)
apmap_add_cli_test(imu_allan_short_file EXIT 1 STDERR "only 2 samples"
  COMMAND allan ${IMU_DATA}/short.txt --rate 1)
apmap_add_cli_test(imu_allan_backwards EXIT 1 STDERR "time goes backwards"
  COMMAND allan ${IMU_DATA}/backwards.csv)
apmap_add_cli_test(imu_allan_missing EXIT 1 STDERR "cannot open"
  COMMAND allan ${IMU_DATA}/no_such_file.txt --rate 1)
apmap_add_cli_test(imu_allan_bad_taus EXIT 2 STDERR "--taus"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1 --taus 1,x)
apmap_add_cli_test(imu_allan_bad_sensor EXIT 2
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --sensor compass)

# Phone logs of the foundation issue (MS ILC fixture: 2245 gyro samples at 50.3 Hz).
apmap_add_cli_test(imu_allan_msilc EXIT 0 STDOUT "2245 gyro samples.*mean rate 50\\.3"
  COMMAND allan ${PROJECT_SOURCE_DIR}/tests/data/msilc/5dd3a33227889b0006b76d2d_excerpt.txt
          --taus 0.1,1)
apmap_add_cli_test(imu_calibrate_idle_msilc EXIT 0 STDOUT "\"gravity_axis\": \"z\""
  COMMAND calibrate idle ${PROJECT_SOURCE_DIR}/tests/data/msilc/5dd3a33227889b0006b76d2d_excerpt.txt
          --json)

# simulate imu → allan / calibrate (fixtures written in the build directory).
apmap_add_cli_test(imu_simulate_still EXIT 0 STDOUT "wrote .*30001 gyro samples"
  COMMAND simulate imu --params ${IMU_DATA}/imu.yaml --scenario still --duration 300 --rate 100
          --seed 11 -o imu_still.csv)
set_tests_properties(cli.imu_simulate_still PROPERTIES FIXTURES_SETUP imu_still)
# White density 1e-3 rad/s/√Hz in, N read back within the spread (±3 %: 1.0e-3 ± 3e-5).
apmap_add_cli_test(imu_allan_roundtrip EXIT 0
  STDOUT "random walk \\(ARW\\) N = 0\\.00(09[7-9]|10[0-3])"
  COMMAND allan imu_still.csv --sensor gyro --axis z --overlap --yaml imu_out.yaml
          --csv imu_out.csv)
set_tests_properties(cli.imu_allan_roundtrip PROPERTIES FIXTURES_REQUIRED imu_still)
apmap_add_cli_test(imu_calibrate_idle EXIT 0 STDOUT "axis z along gravity: scale factor K = \\|mean\\|/g = 0\\.999[0-9]"
  COMMAND calibrate idle imu_still.csv)
set_tests_properties(cli.imu_calibrate_idle PROPERTIES FIXTURES_REQUIRED imu_still)
apmap_add_cli_test(imu_simulate_walk_json EXIT 0 STDOUT "\"steps\": 18"
  COMMAND simulate imu --scenario walk --duration 10 --rate 100 --jitter 0.001 --json
          -o imu_walk.csv)
apmap_add_cli_test(imu_simulate_rotation EXIT 0 STDOUT "wrote"
  COMMAND simulate imu --scenario rotation --rotation-dps 36 --duration 10 --rate 50
          -o imu_rotation.csv)
set_tests_properties(cli.imu_simulate_rotation PROPERTIES FIXTURES_SETUP imu_rotation)
apmap_add_cli_test(imu_calibrate_rotation EXIT 0 STDOUT "scale factor K = 360\\.0 / 360\\.0 = 1\\.000"
  COMMAND calibrate rotation imu_rotation.csv --angle 360)
set_tests_properties(cli.imu_calibrate_rotation PROPERTIES FIXTURES_REQUIRED imu_rotation)
apmap_add_cli_test(imu_simulate_bad_yaml EXIT 1 STDERR "bad\\.yaml:1: key gyroscope_noise_density"
  COMMAND simulate imu --params ${IMU_DATA}/bad.yaml --scenario still -o imu_bad.csv)
# Thesis Fig. 4.1 with Table 4.1's gyro sigmas used as rad/s: ~46 m at 15 s, ~256 m at 30 s.
apmap_add_cli_test(imu_simulate_ins_compare EXIT 0 STDOUT "both_noisy.* 2[45][0-9]\\.[0-9]+ m at 30 s"
  COMMAND simulate ins --compare --runs 100 --duration 30 --deg-as-rad -o imu_drift.csv)
apmap_add_cli_test(imu_simulate_ins_zupt_json EXIT 0 STDOUT "both_noisy_zupt_orientation"
  COMMAND simulate ins --runs 10 --duration 10 --zupt --orientation-fix --json -o imu_zupt.csv)
apmap_add_cli_test(imu_simulate_ins_bad_runs EXIT 2
  COMMAND simulate ins --runs 0)
# --- end IMU block --------------------------------------------------------------------------


# --- AP localisation: fit-pathloss, locate, eval-aps, convert, simulate survey (issue 4) ------
set(LOC ${PROJECT_SOURCE_DIR}/tests/data/locate)
# Like apmap_add_cli_test, for a shell pipeline of apmap commands (APMAP names the binary).
function(apmap_locate_cli_chain name)
  cmake_parse_arguments(ARG "" "EXIT;STDOUT;STDERR;SCRIPT" "" ${ARGN})
  add_test(NAME cli.${name}
    COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/check.sh "${ARG_EXIT}" "${ARG_STDOUT}" "${ARG_STDERR}"
            sh -c "APMAP=$<TARGET_FILE:apmap>; ${ARG_SCRIPT}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
apmap_add_cli_test(locate_default EXIT 0
  STDOUT "4 APs located with --method field.*"
  COMMAND locate ${LOC}/small_meas.csv -o locate_default_aps.csv)
apmap_locate_cli_chain(locate_csv_header EXIT 0
  STDOUT "^bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags,c_dbm,n$"
  SCRIPT "$APMAP locate ${LOC}/small_meas.csv --method thesis -o locate_hdr.csv >/dev/null && head -1 locate_hdr.csv")
apmap_add_cli_test(locate_flags_bad_rssi_single_nomap EXIT 0
  STDOUT "1 unusable.*1 _nomap AP\\(s\\) skipped"
  COMMAND locate ${LOC}/small_meas.csv --method loglik)
apmap_add_cli_test(locate_json EXIT 0
  STDOUT "\"method\": \"strongest\""
  COMMAND locate ${LOC}/small_meas.csv ${LOC}/small_meas.csv --method strongest --json)
apmap_locate_cli_chain(locate_geojson EXIT 0
  STDOUT "FeatureCollection"
  SCRIPT "$APMAP locate ${LOC}/small_meas.csv --method centroid --geojson loc.geojson --origin 55.7,13.2 >/dev/null && cat loc.geojson")
apmap_add_cli_test(locate_nan_is_error EXIT 1
  STDERR "nan_meas.csv:2: rssi_dbm: not a finite number"
  COMMAND locate ${LOC}/nan_meas.csv)
apmap_add_cli_test(locate_empty_file_is_error EXIT 1
  STDERR "empty.csv: empty file"
  COMMAND locate ${LOC}/empty.csv)
apmap_add_cli_test(locate_no_rows_is_error EXIT 1
  STDERR "no measurements"
  COMMAND locate ${LOC}/header_only.csv)
apmap_add_cli_test(locate_heatmaps_need_a_grid EXIT 2
  STDERR "--heatmaps: --method field has no probability grid"
  COMMAND locate ${LOC}/small_meas.csv --heatmaps heat_field)
apmap_add_cli_test(locate_bad_method EXIT 2
  COMMAND locate ${LOC}/small_meas.csv --method magic)
apmap_locate_cli_chain(locate_heatmaps EXIT 0
  SCRIPT "$APMAP locate ${LOC}/small_meas.csv --method thesis --res 1 --heatmaps heat --truth ${LOC}/small_truth.csv >/dev/null && test -s heat/00-1a-1e-00-20-01.png.gp")
apmap_locate_cli_chain(eval_aps_table EXIT 0
  STDOUT "3 estimated, 0 missing; error median"
  SCRIPT "$APMAP locate ${LOC}/small_meas.csv --method bbox -o eval_aps.csv >/dev/null && $APMAP eval-aps eval_aps.csv ${LOC}/small_truth.csv --plot eval_cdf.png")
apmap_locate_cli_chain(eval_aps_bad_truth EXIT 1
  STDERR "bad_truth.csv:2: bssid"
  SCRIPT "$APMAP locate ${LOC}/small_meas.csv --method bbox -o eval_bad.csv >/dev/null && $APMAP eval-aps eval_bad.csv ${LOC}/bad_truth.csv")
apmap_add_cli_test(fit_pathloss EXIT 0
  STDOUT "pooled +-3[0-9]\\.[0-9] +2\\.[6-9][0-9]|pooled +-3[0-9]\\.[0-9] +3\\.[0-4][0-9]"
  COMMAND fit-pathloss ${LOC}/small_meas.csv --truth ${LOC}/small_truth.csv)
apmap_add_cli_test(simulate_survey EXIT 0
  STDOUT "Table 10.1 reproduction, --method field"
  COMMAND simulate survey -o survey_meas.csv --truth survey_truth.csv)
apmap_add_cli_test(simulate_survey_json EXIT 0
  STDOUT "\"walks\": 18"
  COMMAND simulate survey --json)
if(EXISTS ${APMAP_SHARED_DATA_DIR}/uji-ble/UJI_BLE_DB)
  apmap_add_cli_test(convert_uji EXIT 0
    STDOUT "wrote 20108 measurements of 22 transmitters"
    COMMAND convert uji-ble ${APMAP_SHARED_DATA_DIR}/uji-ble --zone geo -o uji_geo.csv --truth uji_geo_truth.csv)
endif()
apmap_add_cli_test(convert_missing_dir EXIT 2
  COMMAND convert uji-ble /nonexistent/dir -o x.csv)

# --- eval: every method on every set with known positions (issue 8) ---------------------------
# A generated pair as the only set (--data an empty folder: every built-in set skipped): one
# report row per method (the count the command reports on stderr, baselines included) and one
# pooled row per method.
apmap_locate_cli_chain(eval_set_report EXIT 0
  SCRIPT "rm -rf eval_t && mkdir -p eval_t/empty && $APMAP simulate survey -o eval_t/m.csv --truth eval_t/t.csv >/dev/null && $APMAP eval --data eval_t/empty --set a=eval_t/m.csv,eval_t/t.csv --no-sim --threads 2 -o eval_t/out >eval_t/stdout 2>eval_t/stderr && test -s eval_t/out/report.md && grep -q 'skipped uji-ble' eval_t/stderr && grep -q 'eval_t/out/report.md' eval_t/stdout && k=$(sed -n 's/^apmap eval: a: .* \\([0-9][0-9]*\\) methods.*/\\1/p' eval_t/stderr) && test \"$k\" -ge 3 && test $(grep -c '^| a | ' eval_t/out/report.md) -eq \"$k\" && grep -q '^| a | strongest | 6 |' eval_t/out/report.md && grep -q '^| a | centroid10 | 6 |' eval_t/out/report.md && test $(grep -c '^| [a-z0-9]* | [0-9.–]* | [0-9.–]* | ' eval_t/out/report.md) -eq \"$k\"")
apmap_add_cli_test(eval_json EXIT 0 STDOUT "\"pooled\""
  COMMAND eval --data ${LOC}/no-such-dir --set s=${LOC}/small_meas.csv,${LOC}/small_truth.csv
          --no-sim --methods strongest --json -o eval_json)
apmap_add_cli_test(eval_unknown_method EXIT 2 STDERR "--methods: unknown method 'nosuch'"
  COMMAND eval --data ${LOC}/no-such-dir --no-sim --methods nosuch -o eval_bad)
apmap_add_cli_test(eval_malformed_set EXIT 2 STDERR "expected NAME=MEASUREMENTS.csv,TRUTH.csv"
  COMMAND eval --data ${LOC}/no-such-dir --no-sim --set a=${LOC}/small_meas.csv -o eval_bad)
apmap_add_cli_test(eval_missing_file EXIT 1 STDERR "no_such_meas\\.csv: cannot open"
  COMMAND eval --data ${LOC}/no-such-dir --no-sim
          --set a=${LOC}/no_such_meas.csv,${LOC}/small_truth.csv -o eval_bad)
apmap_add_cli_test(eval_malformed_file EXIT 1 STDERR "nan_meas\\.csv:2: rssi_dbm"
  COMMAND eval --data ${LOC}/no-such-dir --no-sim
          --set a=${LOC}/nan_meas.csv,${LOC}/small_truth.csv -o eval_bad)
apmap_add_cli_test(eval_no_sets EXIT 1 STDERR "no data set to evaluate"
  COMMAND eval --data ${LOC}/no-such-dir --no-sim -o eval_bad)

# --- option ranges and work budgets (issue 9; docs/cli.md): a short message, exit 2 ----------
apmap_add_cli_test(range_locate_res EXIT 2 STDERR "^--res: -1 is not in \\[0\\.05, 100\\] m$"
  COMMAND locate ${LOC}/small_meas.csv --res -1)
apmap_add_cli_test(range_locate_margin EXIT 2 STDERR "^--margin: -1 is not in \\[0, 1000\\] m$"
  COMMAND locate ${LOC}/small_meas.csv --margin -1)
apmap_add_cli_test(range_locate_c EXIT 2 STDERR "^--C: 5 is not in \\[-150, 0\\] dBm$"
  COMMAND locate ${LOC}/small_meas.csv --method thesis --C 5)
apmap_add_cli_test(range_locate_n EXIT 2 STDERR "^--n: 50 is not in \\[0\\.5, 10\\]$"
  COMMAND locate ${LOC}/small_meas.csv --method thesis --n 50)
apmap_add_cli_test(range_locate_threads EXIT 2 STDERR "^--threads: -1 is not in \\[0, 1024\\]$"
  COMMAND locate ${LOC}/small_meas.csv --threads -1)
apmap_add_cli_test(range_locate_origin_latitude EXIT 2
  STDERR "^apmap: --origin: latitude 91 is not in \\[-90, 90\\]$"
  COMMAND locate ${LOC}/small_meas.csv --method centroid --geojson range_origin.geojson --origin 91,13)
apmap_add_cli_test(range_locate_origin_height EXIT 2
  STDERR "^apmap: --origin: height x is not a number$"
  COMMAND locate ${LOC}/small_meas.csv --method centroid --geojson range_origin.geojson --origin 55.7,13.2,x)
apmap_add_cli_test(range_allan_rate EXIT 2 STDERR "^--rate: -1 is not in \\[1e-06, 1e\\+06\\] Hz$"
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate -1)
apmap_add_cli_test(range_allan_rate_huge EXIT 2 STDERR "^--rate: 1e400 is not in "
  COMMAND allan ${IMU_DATA}/nbs14_10.txt --rate 1e400)
apmap_add_cli_test(range_calibrate_angle EXIT 2 STDERR "^--angle: 0 is not in \\[1, 1e\\+06\\] deg$"
  COMMAND calibrate rotation ${IMU_DATA}/backwards.csv --angle 0)
apmap_add_cli_test(range_simulate_jitter EXIT 2 STDERR "^--jitter: -1 is not in \\[0, 1\\] s$"
  COMMAND simulate imu --jitter -1 -o range_jitter.csv)
apmap_add_cli_test(range_simulate_rotation_rate EXIT 2 STDERR "^--rotation-dps: 1e300 is not in "
  COMMAND simulate imu --scenario rotation --rotation-dps 1e300 -o range_rotation.csv)
apmap_add_cli_test(range_simulate_ins_runs EXIT 2 STDERR "^--runs: 0 is not in \\[1, 100000\\]$"
  COMMAND simulate ins --runs 0 -o range_ins.csv)
apmap_add_cli_test(budget_simulate_imu EXIT 2
  STDERR "^apmap: simulate imu: duration x rate \\(samples\\) = 1e\\+11 exceeds the budget of 1e\\+07"
  COMMAND simulate imu --duration 1e6 --rate 1e5 -o budget_imu.csv)
apmap_add_cli_test(budget_simulate_ins EXIT 2
  STDERR "^apmap: simulate ins: variants x runs x duration x rate \\(steps\\) = 3e\\+14 exceeds"
  COMMAND simulate ins --compare --runs 100000 --duration 1e5 --rate 1e4 -o budget_ins.csv)

# --- input and output safety (issue 9, part 2; docs/formats.md "Input and output safety") ------
# Each case is a function of tests/cli/io_safety.sh, run in a fresh folder io/<case> with copies
# of the fixtures it may be asked to overwrite; it prints what it checks on stdout.
function(apmap_io_safety_test name)
  cmake_parse_arguments(ARG "" "EXIT;STDOUT;STDERR" "" ${ARGN})
  add_test(NAME cli.${name}
    COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/check.sh "${ARG_EXIT}" "${ARG_STDOUT}" "${ARG_STDERR}"
            bash ${PROJECT_SOURCE_DIR}/tests/cli/io_safety.sh ${name} $<TARGET_FILE:apmap> ${FIX}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 60)
endfunction()
# Never overwrite an input: exit 2 before anything is written, for the same path, another
# spelling, a hard link and a symlink; the inputs are byte-identical afterwards.
apmap_io_safety_test(overwrite_locate_output_is_input EXIT 0 STDOUT "^refused 2 2 2 2 2, intact$")
apmap_io_safety_test(overwrite_track_trajectory_over_its_log EXIT 0
  STDOUT "^refused 2, intact$"
  STDERR "trajectory\\.csv is the input trajectory\\.csv: refusing to overwrite an input")
apmap_io_safety_test(overwrite_allan_csv_and_plot_script EXIT 0 STDOUT "^refused 2 2, intact$")
apmap_io_safety_test(overwrite_eval_aps_and_fit_pathloss_plots EXIT 0
  STDOUT "^refused 2 2, intact$")
apmap_io_safety_test(overwrite_convert_into_its_data_set EXIT 0 STDOUT "^refused 2, intact$"
  STDERR "ds/anchors\\.csv is the input ds/anchors\\.csv")
apmap_io_safety_test(overwrite_simulate_imu_over_its_params EXIT 0 STDOUT "^refused 2, intact$")
# A pipe gives the same result as the file (allan's format sniffing lost the first 8 190 bytes).
apmap_io_safety_test(pipe_allan_equals_file EXIT 0 STDOUT "^same$")
apmap_io_safety_test(pipe_locate_and_track_equal_file EXIT 0 STDOUT "^same$")
# Special files and line ends: refused fast with file:line and a reason; CRLF is still read.
apmap_io_safety_test(dev_zero_is_refused_fast EXIT 0 STDOUT "^refused 1 1 1$")
apmap_io_safety_test(cr_only_refused_crlf_read EXIT 0 STDOUT "^refused 1, crlf same$")
# Duplicate columns and converter ids; control bytes of the input escaped in messages.
apmap_io_safety_test(duplicate_column_is_an_error EXIT 1
  STDERR "^apmap: dup\\.csv:1: duplicate column 'x_m' in header \\(columns 6 and 11\\)")
apmap_io_safety_test(duplicate_anchor_id_is_an_error EXIT 1
  STDERR "anchors\\.csv:3: duplicate id '1' \\(listed on line 2 too\\)")
apmap_io_safety_test(control_bytes_are_escaped EXIT 0 STDOUT "^escaped$")
# Out of memory (issue 9): exit 1 and a message naming what was too big, not a crash. Not in
# sanitizer builds: their shadow memory needs more address space than any ulimit -v allows.
if(NOT APMAP_SANITIZE AND NOT APMAP_FUZZ)
  apmap_io_safety_test(out_of_memory_names_the_input EXIT 0 STDOUT "^exit 1$"
    STDERR "^apmap: out of memory reading big\\.csv at [0-9]+ rows; split the input")
endif()

# Issue 9, messages: an unknown command lists the commands there are (exit 2); a directory
# where a file is expected is the same error (exit 1) for every command that reads files.
apmap_add_cli_test(unknown_command_lists_commands EXIT 2
  STDERR "unknown command 'bogus'; the commands of apmap are: simulate, track, .*locate.*eval"
  COMMAND bogus)
apmap_add_cli_test(unknown_subcommand_lists_its_commands EXIT 2
  STDERR "unknown command 'bogus'; the commands of apmap simulate are: imu, ins, survey"
  COMMAND simulate bogus)
foreach(cmd IN ITEMS track steps allan locate eval-track)
  apmap_add_cli_test(directory_input_${cmd} EXIT 1 STDERR "is a directory, not a file"
    COMMAND ${cmd} ${PROJECT_SOURCE_DIR}/tests/data)
endforeach()
apmap_add_cli_test(directory_input_eval-position EXIT 1 STDERR "is a directory, not a file"
  COMMAND eval-position ${PROJECT_SOURCE_DIR}/tests/data --aps ${FIX}/position/small_aps.csv
          --wifi-only)

# --- positioning with the AP map: eval-position (issue 10) ------------------------------------
# The map of the fixture walk from its own measurements (track → locate), then every scan of
# the walk positioned alone against it.
apmap_locate_cli_chain(eval_position_wifi_only EXIT 0
  STDOUT "^all: [1-9][0-9]* scans, median [0-9.]+ m, p90 [0-9.]+ m, mean [0-9.]+ m, [0-9.]+ % inside r95 \\(median r95 [0-9.]+ m\\)$"
  SCRIPT "$APMAP track ${WALK} -o pos_track >/dev/null && $APMAP locate pos_track/measurements.csv -o pos_aps.csv >/dev/null && $APMAP eval-position ${WALK} --aps pos_aps.csv --wifi-only")
apmap_locate_cli_chain(eval_position_json EXIT 0
  STDOUT "\"all\": \\{.*\"median_m\".*\"walks\": .*\"errors_m\": . *[0-9]"
  SCRIPT "$APMAP track ${WALK} -o pos_track_json >/dev/null && $APMAP locate pos_track_json/measurements.csv -o pos_aps_json.csv >/dev/null && $APMAP eval-position ${WALK} --aps pos_aps_json.csv --wifi-only --json | tr -d '\\n'")
apmap_add_cli_test(eval_position_wifi_only_is_not_the_filter EXIT 2 STDERR "for the particle filter"
  COMMAND eval-position ${WALK} --aps ${FIX}/position/small_aps.csv --wifi-only --known-start)
# The kNN fingerprinting baseline: each log against the other logs' scans at their truth. The
# fixture walk against itself: with k = 1 every scan finds itself, error 0.
apmap_add_cli_test(eval_position_knn_finds_itself EXIT 0
  STDOUT "^all: [1-9][0-9]* scans, median 0.00 m, p90 0.00 m, mean 0.00 m, no r95$"
  COMMAND eval-position ${WALK} ${WALK} --wifi-only --knn 1)
apmap_add_cli_test(eval_position_knn_needs_wifi_only EXIT 2 STDERR "give --wifi-only"
  COMMAND eval-position ${WALK} ${WALK} --knn 7)
apmap_add_cli_test(eval_position_knn_takes_no_map EXIT 2 STDERR "not an AP map"
  COMMAND eval-position ${WALK} ${WALK} --wifi-only --knn 7 --aps ${FIX}/position/small_aps.csv)
apmap_add_cli_test(eval_position_needs_a_map EXIT 2 STDERR "--aps is required"
  COMMAND eval-position ${WALK} --wifi-only)
# The PDR + WiFi particle filter (apmap position, eval-position without --wifi-only).
apmap_locate_cli_chain(eval_position_known_start EXIT 0
  STDOUT "^all \\(filter-known-start\\): [1-9][0-9]* truth points, median [0-9.]+ m, p90 [0-9.]+ m, mean [0-9.]+ m, [0-9.]+ % inside r95 \\(median r95 [0-9.]+ m\\)$"
  SCRIPT "$APMAP track ${WALK} -o pf_track >/dev/null && $APMAP locate pf_track/measurements.csv -o pf_aps.csv >/dev/null && $APMAP eval-position ${WALK} --aps pf_aps.csv --known-start --particles 500 | tail -1")
apmap_locate_cli_chain(position_trajectory_columns EXIT 0
  STDOUT "^t_s,x_m,y_m,floor,r95_m [0-9.]+,-?[0-9.]+,-?[0-9.]+,,[0-9.]+ $"
  SCRIPT "$APMAP track ${WALK} -o pf_track2 >/dev/null && $APMAP locate pf_track2/measurements.csv -o pf_aps2.csv >/dev/null && $APMAP position ${WALK} --aps pf_aps2.csv --start 194.5,132.45 --heading 90 -o pf_out --particles 500 >/dev/null && head -2 pf_out/trajectory.csv | tr '\\n' ' '")
apmap_locate_cli_chain(position_json_unknown_start EXIT 0
  STDOUT "\"start\": \"unknown\".*\"trajectory\": \"pf_out_json/trajectory.csv\""
  SCRIPT "$APMAP position ${WALK} --aps ${FIX}/position/small_aps.csv -o pf_out_json --particles 200 --json | tr -d '\\n'")
apmap_add_cli_test(position_heading_needs_start EXIT 2 STDERR "--heading needs --start"
  COMMAND position ${WALK} --aps ${FIX}/position/small_aps.csv --heading 30 -o pf_bad)
apmap_add_cli_test(position_bad_map EXIT 1 STDERR "bad_aps\\.csv:3: x_m"
  COMMAND position ${WALK} --aps ${FIX}/position/bad_aps.csv -o pf_bad)
apmap_add_cli_test(position_bad_floor_map EXIT 1 STDERR "bad_floor\\.geojson: not valid JSON"
  COMMAND position ${WALK} --aps ${FIX}/position/small_aps.csv --floor-map
          ${FIX}/position/bad_floor.geojson -o pf_bad)
apmap_add_cli_test(range_position_particles EXIT 2 STDERR "^--particles: 0 is not in \\[1, 1e\\+06\\]$"
  COMMAND position ${WALK} --aps ${FIX}/position/small_aps.csv --particles 0)
apmap_add_cli_test(range_eval_position_shadowing_correlation EXIT 2
  STDERR "^--shadowing-correlation: 1 is not in \\[0, 0.95\\]$"
  COMMAND eval-position ${WALK} --aps ${FIX}/position/small_aps.csv --wifi-only
  --shadowing-correlation 1)
apmap_add_cli_test(range_position_relocalisation EXIT 2
  STDERR "^--relocalisation: 0.6 is not in \\[0, 0.5\\]$"
  COMMAND position ${WALK} --aps ${FIX}/position/small_aps.csv --relocalisation 0.6)
apmap_add_cli_test(range_position_map_error_length EXIT 2
  STDERR "^--map-error-length: -1 is not in \\[0, 10000\\]$"
  COMMAND position ${WALK} --aps ${FIX}/position/small_aps.csv --map-error-length -1)
apmap_add_cli_test(eval_position_fresh_map_error EXIT 0
  STDOUT "^.*all \\(filter-known-start\\): [1-9][0-9]* truth points, median [0-9.]+ m"
  COMMAND eval-position ${WALK} --aps ${FIX}/position/small_aps.csv --known-start
          --particles 200 --map-error-length 0)
apmap_add_cli_test(position_no_aps EXIT 2 STDERR "--aps is required"
  COMMAND position ${WALK} -o pf_bad)
apmap_locate_cli_chain(position_refuses_to_overwrite_its_map EXIT 2 STDERR "refusing to overwrite"
  SCRIPT "mkdir -p pf_ow && cp ${FIX}/position/small_aps.csv pf_ow/trajectory.csv && $APMAP position ${WALK} --aps pf_ow/trajectory.csv -o pf_ow")
apmap_add_cli_test(eval_position_maps_per_log EXIT 2 STDERR "one map or one per log"
  COMMAND eval-position ${WALK} ${WALK} --aps ${FIX}/position/bad_aps.csv
          --aps ${FIX}/position/bad_aps.csv --aps ${FIX}/position/bad_aps.csv --wifi-only)
apmap_add_cli_test(eval_position_bad_map EXIT 1 STDERR "bad_aps\\.csv:3: x_m"
  COMMAND eval-position ${WALK} --aps ${FIX}/position/bad_aps.csv --wifi-only)
apmap_add_cli_test(eval_position_no_truth EXIT 1 STDERR "no ground truth"
  COMMAND eval-position ${FIX}/oxford/user1_hand_1506421989895_first600.csv
          --aps ${FIX}/position/small_aps.csv --wifi-only)

# --- serve, keys add (issue 11; the server itself: tests/server) ------------------------------
apmap_add_cli_test(serve_needs_db EXIT 2 STDERR "--db is required" COMMAND serve)
apmap_add_cli_test(serve_bad_listen EXIT 2 STDERR "--listen: HOST:PORT"
  COMMAND serve --db serve_bad_listen.db --listen localhost)
apmap_add_cli_test(serve_bad_port EXIT 2 STDERR "PORT in \\[0, 65535\\]"
  COMMAND serve --db serve_bad_listen.db --listen 127.0.0.1:70000)
apmap_add_cli_test(keys_bad_role EXIT 2 STDERR "role"
  COMMAND keys add --db keys_bad_role.db --name x --role root)
apmap_add_cli_test(keys_add EXIT 0 STDOUT "^[0-9a-f]{64}$"
  COMMAND keys add --db keys_add.db --name phone --role contributor)
apmap_add_cli_test(keys_list EXIT 0 STDOUT "^id.contributor.role.created_s.revoked_s.name$"
  COMMAND keys list --db keys_list.db)
apmap_add_cli_test(keys_list_json EXIT 0 STDOUT "\"keys\": \\[\\]"
  COMMAND keys list --db keys_list.db --json)
apmap_add_cli_test(keys_revoke_unknown EXIT 1 STDERR "no key 9"
  COMMAND keys revoke --db keys_list.db 9)
apmap_add_cli_test(keys_revoke_bad_id EXIT 2 STDERR "id: 0 is not in"
  COMMAND keys revoke --db keys_list.db 0)
apmap_add_cli_test(keys_revoke_needs_id EXIT 2 STDERR "id is required"
  COMMAND keys revoke --db keys_list.db)
# add, list, revoke on one database; the revoked key's row says when
add_test(NAME cli.keys_add_list_revoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/keys_cycle.sh $<TARGET_FILE:apmap>
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
