// Oxford step counter data set (github.com/Oxford-step-counter/DataSet, validation CSVs; CC BY
// 4.0): comma-separated, no header, one accelerometer sample a row at ~100 Hz,
//
//   t_ns, ax, ay, az, steps_algo, steps_groundtruth, steps_hw_counter
//   1012471532132,0.48243165,2.4528596,4.9643774,0,0,0
//
// t_ns: ns since phone boot (integer); ax, ay, az: m/s² (Samsung S6, Android frame); the three
// step counts are cumulative (the authors' algorithm, the foot-mounted ground-truth device, the
// phone's hardware counter; 0 throughout for phones without one). t_s = (t_ns − first row's t_ns)
// · 1e-9; no Unix time (t0_unix_s NaN; a file name ending in _<13 digits>.csv gives
// metadata "file_start_unix_ms"). accel gets every row; step_truth gets the first row and every
// row where the ground-truth or algorithm count changed (cumulative counts are step functions,
// so nothing is lost), plus the last row.
//
// The first row quirk: a recording can start before the accelerometer delivered its first
// value, and then the row holds exactly 0.0,0.0,0.0 (user1_hand_1506421989895.csv, first row).
// Exactly zero specific force on all three axes is physically impossible for a phone that is not
// in free fall and never produced by a real sensor's noise, so such a row is dropped from accel
// (counted as "all-zero accel (sensor not started)") wherever it occurs; its step counts are
// still used. A count that decreases is dropped and counted as "decreasing step count".
#pragma once

#include <filesystem>
#include <istream>
#include <string>

#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

SensorLog ReadOxfordSteps(std::istream& in, const std::string& name);
SensorLog ReadOxfordSteps(const std::filesystem::path& path);

}  // namespace apmap::formats
