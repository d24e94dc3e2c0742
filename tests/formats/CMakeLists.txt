apmap_add_test(apmap_formats_text_tests
  SOURCES
    text_fields_test.cc
    file_io_test.cc
  DEPS apmap::formats)

apmap_add_test(apmap_formats_plot_tests
  SOURCES
    plot_test.cc
    floor_image_test.cc
  DEPS apmap::formats)

# --- phone logs, native sensor CSV, measurement file, trajectory outputs (issue 2) ----------
apmap_add_test(apmap_formats_log_tests
  SOURCES
    native_csv_test.cc
    measurement_file_test.cc
    ms_ilc_test.cc
    ipin_test.cc
    oxford_steps_test.cc
    log_reader_test.cc
    track_outputs_test.cc
  DEPS apmap::formats)

# --- radio / AP localisation files (issue 4) -------------------------------------------------
apmap_add_test(apmap_formats_ap_tests
  SOURCES
    ap_files_test.cc
    ap_map_file_test.cc
    ap_result_files_test.cc
    ble_datasets_test.cc
    geodetic_origin_text_test.cc
  DEPS apmap::formats apmap::locate)

# --- `apmap eval` report (issue 8) -------------------------------------------------------------
apmap_add_test(apmap_formats_eval_report_tests
  SOURCES
    eval_report_test.cc
  DEPS apmap::formats)
