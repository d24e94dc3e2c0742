#include "ap_common.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>

#include "apmap/formats/track/measurement_file.h"
#include "cli_common.h"

namespace apmap::cli {

std::vector<Measurement> ReadMeasurementFiles(const std::vector<std::string>& paths,
                                              std::size_t& unusable_rows) {
  RequireInputFiles(paths);
  std::vector<Measurement> all;
  unusable_rows = 0;
  for (const std::string& p : paths) {
    formats::ParseReport report;
    std::vector<Measurement> part = formats::ReadMeasurements(std::filesystem::path(p), &report);
    unusable_rows += report.SkippedTotal();
    if (all.empty()) {
      all = std::move(part);  // one file (the usual case): no second buffer
    } else {
      all.insert(all.end(), std::make_move_iterator(part.begin()),
                 std::make_move_iterator(part.end()));
    }
  }
  return all;
}

std::string Fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace apmap::cli
