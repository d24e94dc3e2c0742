// The step events CSV that `apmap track` writes: one row per detected step (thesis ch. 6),
//
//   t_s,index
//   0.62,31
//   1.18,59
//
// t_s: time of the step, s, the log's time base; index: the 0-based index in SensorLog::accel
// of the accelerometer sample at which the step was detected (so a step can be found in the log
// and plotted against the signal). Rows are in time order. The reader fails with file:line for
// a non-finite time or an index that is not an integer ≥ 0.
#pragma once

#include <cstddef>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

struct StepEventRow {
  double t_s = 0.0;
  std::size_t index = 0;
};

inline constexpr std::string_view kStepEventsHeader = "t_s,index";

void WriteStepEventsCsv(std::ostream& out, const std::vector<StepEventRow>& steps);
void WriteStepEventsCsv(const std::filesystem::path& path, const std::vector<StepEventRow>& steps);

std::vector<StepEventRow> ReadStepEventsCsv(std::istream& in, const std::string& name);
std::vector<StepEventRow> ReadStepEventsCsv(const std::filesystem::path& path);

}  // namespace apmap::formats
