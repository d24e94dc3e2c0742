apmap_add_library(formats
  SOURCES
    # --- shared text parsing -------------------------------------------------------------
    parse_error.cc
    text_fields.cc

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

    # --- radio / AP localisation inputs and outputs (issue 4) -----------------------------

  DEPS apmap::core nlohmann_json::nlohmann_json fmt::fmt GeographicLib::GeographicLib)
