#include "ap_common.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "apmap/formats/text/file_io.h"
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

locate::BssidReadings GroupMeasurementFiles(const std::vector<std::string>& paths,
                                            std::size_t& unusable_rows, MemoryNote& note) {
  RequireInputFiles(paths);
  locate::BssidReadings input;
  unusable_rows = 0;
  for (const std::string& p : paths) {
    formats::ParseReport report;
    std::ifstream in = formats::OpenForReading(std::filesystem::path(p));
    formats::ForEachMeasurement(in, p, &report, [&](Measurement&& m) {
      input.Add(m);
      note.SetRows(input.rows());
    });
    unusable_rows += report.SkippedTotal();
  }
  return input;
}

std::string Fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace apmap::cli
