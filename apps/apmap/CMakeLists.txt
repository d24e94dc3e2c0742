add_executable(apmap
  main.cc
  cli_common.cc
  nav_options.cc
  filter_options.cc
  cmd_track.cc
  track_survey.cc
  cmd_eval_track.cc
  cli_limits.cc
  cmd_allan.cc
  cmd_calibrate.cc
  cmd_simulate_imu.cc
  ap_common.cc
  cmd_locate.cc
  cmd_aps.cc
  cmd_fit_pathloss.cc
  cmd_eval.cc
  cmd_position.cc
  cmd_serve.cc
  cmd_position_walk.cc
  cmd_worker.cc
  server_store.cc)
target_include_directories(apmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apmap PRIVATE apmap::formats apmap::nav apmap::imu apmap::locate apmap::position
  apmap::fusion   apmap::server
  CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt apmap_warnings apmap_sanitize)
