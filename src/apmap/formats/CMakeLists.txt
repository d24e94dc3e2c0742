# formats: every byte apmap reads or writes, one folder per concept (docs/architecture.md).
apmap_add_library(formats
  SOURCES
    # text/: the parsing kit every reader uses (line reader, fields, errors, safe file I/O)
    text/parse_error.cc
    text/text_fields.cc
    text/file_io.cc
    text/mac_address.cc
    text/geodetic_origin_text.cc

    # logs/: phone-log readers (MS ILC, IPIN, Oxford steps, native CSV) and format detection
    logs/sensor_log.cc
    logs/native_csv.cc
    logs/ms_ilc.cc
    logs/ipin.cc
    logs/oxford_steps.cc
    logs/log_reader.cc

    # track/: what `apmap track` writes and the scans read back from measurement files
    track/measurement_file.cc
    track/trajectory_csv.cc
    track/step_events_csv.cc
    track/geojson.cc
    track/scan_file.cc
    track/fused_trajectory_file.cc

    # imu/: IMU characterisation inputs and outputs (allan, imu.yaml, simulate)
    imu/imu_text.cc
    imu/imu_yaml.cc
    imu/imu_outputs.cc
    imu/imu_rate_input.cc
    imu/imu_yaml_mapping.cc

    # aps/: AP files (truth, aps.csv, GeoJSON), the AP map for positioning, the eval report
    aps/ap_files.cc
    aps/ap_geojson.cc
    aps/ap_result_files.cc
    aps/ap_map_file.cc
    aps/eval_report.cc

    # plots/: gnuplot figures (line/scatter, AP heatmaps)
    plots/plot.cc
    plots/ap_heatmap.cc
    plots/ap_result_heatmap.cc

    # site/: a floor's plan (walls from geojson_map.json) for the particle filter
    site/floor_plan_file.cc

    # api/: request bodies of the server (measurement rows as CSV/JSON, ichnaea geosubmit and
    # geolocate JSON)
    api/measurement_rows.cc
    api/ichnaea.cc

    # datasets/: converters from public data sets to measurement + truth files
    datasets/ble_datasets.cc

  DEPS apmap::core nlohmann_json::nlohmann_json fmt::fmt GeographicLib::GeographicLib)

# imu/ writes apmap::imu types; aps/eval_report apmap::locate results; aps/ap_map_file and
# track/scan_file make apmap::position types.
target_link_libraries(apmap_formats PUBLIC apmap::imu apmap::locate apmap::position)
