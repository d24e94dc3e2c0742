#include "apmap/formats/ap_result_files.h"

namespace apmap::formats {

ApRecord ToApRecord(const locate::ApResult& r) {
  ApRecord rec;
  rec.bssid = r.bssid;
  rec.ssid = r.ssid;
  rec.floor = r.floor;
  rec.has_floor = r.has_floor;
  if (r.has_position) {
    rec.x_m = r.x_m;
    rec.y_m = r.y_m;
  }
  if (r.method) rec.method = locate::MethodName(*r.method);
  rec.a_m2 = r.a_m2;
  rec.area95_m2 = r.area95_m2;
  rec.r95_m = r.r95_m;
  rec.n_meas = r.n_meas;
  rec.flags = locate::FlagsToString(r.flags);
  rec.c_dbm = r.c_dbm;
  rec.n = r.n;
  rec.note = r.note;
  return rec;
}

std::vector<ApRecord> ToApRecords(const std::vector<locate::ApResult>& results) {
  std::vector<ApRecord> records;
  records.reserve(results.size());
  for (const locate::ApResult& r : results) records.push_back(ToApRecord(r));
  return records;
}

std::vector<locate::EstimatedAp> ToEstimatedAps(const std::vector<ApRecord>& records) {
  std::vector<locate::EstimatedAp> out;
  out.reserve(records.size());
  for (const auto& r : records)
    out.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
  return out;
}

std::vector<locate::EstimatedAp> ToEstimatedAps(const std::vector<locate::ApResult>& results) {
  std::vector<locate::EstimatedAp> out;
  out.reserve(results.size());
  for (const auto& r : results)
    out.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
  return out;
}

std::vector<locate::KnownAp> ToKnownAps(const std::vector<ApTruth>& truth) {
  std::vector<locate::KnownAp> out;
  out.reserve(truth.size());
  for (const auto& t : truth) out.push_back({t.bssid, t.x_m, t.y_m});
  return out;
}

}  // namespace apmap::formats
