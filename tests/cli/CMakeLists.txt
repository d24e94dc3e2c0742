# CLI tests: apmap_add_cli_test(<name> EXIT <code> STDOUT <regex> STDERR <regex> COMMAND <args>)
# (tests/CMakeLists.txt). Each family keeps its own marked block.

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
  STDOUT "4 APs located with --method joint.*"
  COMMAND locate ${LOC}/small_meas.csv -o locate_default_aps.csv)
apmap_locate_cli_chain(locate_csv_header EXIT 0
  STDOUT "^bssid,ssid,floor,x_m,y_m,method,a_m2,area95_m2,r95_m,n_meas,flags$"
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
  STDOUT "Table 10.1 reproduction, --method joint"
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
