// TEMPORARY local reader for the Oxford step-counter CSVs (../shared/data/oxford-steps), used
// only by the step-detection tests until the formats layer has its Oxford reader
// (apmap::formats::ReadSensorLog); then this file goes and the tests use that.
//   validation/*.csv:   t_ns, ax, ay, az, steps_algo, steps_truth, steps_hw   (cumulative counts)
//   optimisation/<walk>/accelerometer.csv: t_ns, accuracy, ax, ay, az
//   optimisation/<walk>/stepcounter.csv:   t_ns, padA, padB  (truth: rising edges 0 -> 1 of
//                                          either pad, see oxford-steps/SOURCE.md)
// The first row of a validation file is skipped (it is all zeros in user1_hand).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/formats/text_fields.h"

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

inline OxfordWalk ReadOxfordValidationWalk(const std::filesystem::path& path) {
  const std::vector<std::vector<double>> rows = ReadNumberRows(path);
  OxfordWalk walk;
  if (rows.size() < 2) return walk;
  const double t0_ns = rows[1][0];
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<double>& r = rows[i];
    walk.accel.push_back({(r[0] - t0_ns) * 1e-9, Eigen::Vector3d(r[1], r[2], r[3])});
  }
  walk.authors_steps = static_cast<long>(rows.back()[4]);
  walk.truth_steps = static_cast<long>(rows.back()[5]);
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
