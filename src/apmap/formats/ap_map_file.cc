#include "apmap/formats/ap_map_file.h"

#include <cmath>

namespace apmap::formats {

std::vector<position::MapAp> ApMapRows(const std::vector<ApRecord>& records, ParseReport* report) {
  ParseReport ignored;
  ParseReport& r = report != nullptr ? *report : ignored;
  std::vector<position::MapAp> rows;
  for (const ApRecord& rec : records) {
    if (!rec.has_position()) {
      r.Skip("no position");
      continue;
    }
    if (!WithinLocalFrame(rec.x_m, rec.y_m)) {
      r.Skip("position beyond 100 km");
      continue;
    }
    position::MapAp a;
    a.bssid = rec.bssid;
    a.x_m = rec.x_m;
    a.y_m = rec.y_m;
    a.floor = rec.floor;
    a.has_floor = rec.has_floor;
    a.r95_m = rec.r95_m;
    if (!std::isnan(a.r95_m) && !(a.r95_m > 0.0)) {
      r.Skip("r95_m not positive");
      a.r95_m = kNoValue;
    }
    a.c_dbm = rec.c_dbm;
    a.n = rec.n;
    rows.push_back(std::move(a));
    ++r.records;
  }
  return rows;
}

position::ApMap ReadApMap(const std::filesystem::path& path, ParseReport* report,
                          const position::ApMapSettings& settings) {
  std::vector<position::MapAp> rows = ApMapRows(ReadApEstimates(path), report);
  if (rows.empty()) throw ParseError(path.string(), 0, "no AP with a position");
  return position::ApMap(std::move(rows), settings);
}

}  // namespace apmap::formats
