apmap_add_test(apmap_formats_text_tests
  SOURCES
    text_fields_test.cc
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
