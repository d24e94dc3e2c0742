# apmap_add_fuzzer(<name> SOURCE <file> DEPS ... CORPUS <dir>)
# - always (with the test suite): <name>_replay runs LLVMFuzzerTestOneInput over every file of
#   the committed corpus as an ordinary CTest test (fuzz/replay_main.cc);
# - with -DAPMAP_FUZZ=ON and clang: <name> is a libFuzzer binary (`make fuzz`).
function(apmap_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;CORPUS" "DEPS" ${ARGN})
  add_executable(${name}_replay ${ARG_SOURCE} ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cc)
  target_link_libraries(${name}_replay PRIVATE ${ARG_DEPS} apmap_warnings apmap_sanitize)
  add_test(NAME fuzz_replay.${name}
    COMMAND ${name}_replay ${PROJECT_SOURCE_DIR}/fuzz/corpus/${ARG_CORPUS})
  if(APMAP_FUZZ)
    add_executable(${name} ${ARG_SOURCE})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  endif()
endfunction()

# Fuzz targets (one per parser), each with its corpus under fuzz/corpus/<name>/.

# --- phone logs, native CSV, measurement file (issue 2) --------------------------------------
foreach(target msilc ipin oxford native_csv measurements log_reader)
  apmap_add_fuzzer(fuzz_${target} SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${target}.cc DEPS apmap::formats
    CORPUS fuzz_${target})
endforeach()


# --- IMU characterisation inputs (issue 3) ---------------------------------------------------
apmap_add_fuzzer(fuzz_imu_text SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_imu_text.cc
  DEPS apmap::formats CORPUS fuzz_imu_text)
apmap_add_fuzzer(fuzz_imu_yaml SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_imu_yaml.cc
  DEPS apmap::formats CORPUS fuzz_imu_yaml)


# --- radio / AP localisation inputs (issue 4) ------------------------------------------------
apmap_add_fuzzer(fuzz_ap_files SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_ap_files.cc
  DEPS apmap::formats CORPUS fuzz_ap_files)
apmap_add_fuzzer(fuzz_ble_datasets SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_ble_datasets.cc
  DEPS apmap::formats CORPUS fuzz_ble_datasets)

# The whole locate path on any measurement file (reader, hygiene, grid, joint fit, merging).
apmap_add_fuzzer(fuzz_locate SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_locate.cc
  DEPS apmap::formats apmap::locate CORPUS fuzz_locate)

# --- command-line values parsed by formats (issue 9) -----------------------------------------
apmap_add_fuzzer(fuzz_origin SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_origin.cc
  DEPS apmap::formats CORPUS fuzz_origin)

# --- the crowdsourcing server's request bodies (issue 11) ------------------------------------
apmap_add_fuzzer(fuzz_server_bodies SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_server_bodies.cc
  DEPS apmap::formats CORPUS fuzz_server_bodies)
# --- positioning inputs (issue 10) -----------------------------------------------------------
apmap_add_fuzzer(fuzz_floor_plan SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_floor_plan.cc
  DEPS apmap::formats CORPUS fuzz_floor_plan)
apmap_add_fuzzer(fuzz_png_size SOURCE ${PROJECT_SOURCE_DIR}/fuzz/fuzz_png_size.cc
  DEPS apmap::formats CORPUS fuzz_png_size)
