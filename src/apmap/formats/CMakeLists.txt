apmap_add_library(formats
  SOURCES
    # --- shared text parsing -------------------------------------------------------------
    parse_error.cc
    text_fields.cc
    plot.cc

    # --- phone logs, native sensor CSV, measurement file (issue 2) ------------------------
    file_io.cc
    mac_address.cc
    sensor_log.cc
    native_csv.cc
    measurement_file.cc
    ms_ilc.cc
    ipin.cc
    oxford_steps.cc
    log_reader.cc
    trajectory_csv.cc
    step_events_csv.cc
    geojson.cc

    # --- IMU characterisation outputs (issue 3) --------------------------------------------
    imu_text.cc
    imu_yaml.cc
    imu_outputs.cc
    imu_rate_input.cc
    imu_yaml_mapping.cc

    # --- radio / AP localisation inputs and outputs (issue 4) -----------------------------
    ap_files.cc
    ap_geojson.cc
    ap_heatmap.cc
    ble_datasets.cc
    geodetic_origin_text.cc
    ap_result_files.cc
    ap_result_heatmap.cc

    # --- method comparison report of `apmap eval` (issue 8) --------------------------------
    eval_report.cc

    # --- AP map and scans for positioning (issue 10) ----------------------------------------
    ap_map_file.cc
    scan_file.cc
    floor_plan_file.cc
    fused_trajectory_file.cc

  DEPS apmap::core nlohmann_json::nlohmann_json fmt::fmt GeographicLib::GeographicLib)

# --- IMU characterisation outputs (issue 3): Allan/drift writers use apmap::imu types --------
target_link_libraries(apmap_formats PUBLIC apmap::imu)

# --- `apmap eval` report (issue 8): eval_report.h writes apmap::locate comparison results ----
target_link_libraries(apmap_formats PUBLIC apmap::locate)

# --- positioning inputs (issue 10): the AP map and scans are apmap::position types -----------
target_link_libraries(apmap_formats PUBLIC apmap::position)
