// The Oxford step-counter walks (../shared/data/oxford-steps) for the step-detection tests.
//   validation/*.csv: read by the formats layer (apmap::formats::ReadSensorLog).
//   optimisation/<walk>/: a folder layout the formats layer does not read (two undocumented
//     CSVs), so a minimal local reader stays here, over the formats layer's text parsing:
//       accelerometer.csv: t_ns, accuracy, ax, ay, az
//       stepcounter.csv:   t_ns, padA, padB  (truth: rising edges 0 -> 1 of either pad, see
//                          oxford-steps/SOURCE.md)
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::testing {

struct OxfordWalk {
  std::vector<Vec3Sample> accel;  // t_s from the first kept row
  long truth_steps = 0;
  long authors_steps = -1;  // the data set authors' algorithm; -1 when not in the file
};

inline std::vector<std::vector<double>> ReadNumberRows(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  formats::LineReader reader(in, path.string());
  std::string_view line;
  std::vector<std::string_view> fields;
  std::vector<std::vector<double>> rows;
  while (reader.Next(line)) {
    if (formats::Trim(line).empty()) continue;
    formats::SplitFields(line, ',', fields);
    std::vector<double> row;
    for (std::string_view f : fields) {
      double v = 0.0;
      if (!formats::ParseDouble(formats::Trim(f), v)) reader.Fail("not a number");
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A validation walk through the formats layer (apmap::formats::ReadSensorLog, Oxford reader:
// all-zero first rows dropped, duplicate times dropped, t_s from the first row).
inline OxfordWalk ReadOxfordValidationWalk(const std::filesystem::path& path) {
  const formats::SensorLog log = formats::ReadSensorLog(path);
  OxfordWalk walk;
  walk.accel = log.accel;
  if (!log.step_truth.empty()) {
    walk.truth_steps = log.step_truth.back().steps_ground_truth;
    walk.authors_steps = log.step_truth.back().steps_reference_algorithm;
  }
  return walk;
}

inline OxfordWalk ReadOxfordOptimisationWalk(const std::filesystem::path& dir) {
  const std::vector<std::vector<double>> accel = ReadNumberRows(dir / "accelerometer.csv");
  const std::vector<std::vector<double>> pads = ReadNumberRows(dir / "stepcounter.csv");
  OxfordWalk walk;
  if (accel.empty()) return walk;
  for (const std::vector<double>& r : accel) {
    walk.accel.push_back({(r[0] - accel[0][0]) * 1e-9, Eigen::Vector3d(r[2], r[3], r[4])});
  }
  for (std::size_t i = 1; i < pads.size(); ++i) {
    for (std::size_t c : {1u, 2u}) {
      if (pads[i - 1][c] == 0.0 && pads[i][c] == 1.0) ++walk.truth_steps;
    }
  }
  return walk;
}

}  // namespace apmap::testing
