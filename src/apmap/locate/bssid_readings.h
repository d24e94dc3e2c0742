// The input of LocateAccessPoints (ap_locator.h), grouped by BSSID as it is read: a caller
// streams its rows in one by one (formats' ForEachMeasurement, or a span), and each usable
// row is kept once, as a 48-byte Reading (reading.h) in its BSSID's group, the strings once per
// BSSID (SSID) or per distinct value (device). Unusable rows (hygiene.h) are only counted.
// So the input never exists as a vector of Measurements: 10 M readings of one BSSID take
// ~0.5 GB here instead of ~1.8 GB as Measurements (issue 9; docs/performance.md).
//
// A group's readings grow in place (reading_buffer.h), so growing never holds two copies, and
// they become the AP's job as they are (locate_jobs.h), so the rows are never copied.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>

#include "apmap/core/measurement.h"
#include "apmap/locate/reading.h"
#include "apmap/locate/reading_buffer.h"

namespace apmap::locate {

class BssidReadings {
 public:
  struct Group {
    std::string ssid;  // the first non-empty SSID of the BSSID's rows (usable or not)
    ReadingBuffer usable;
    bool bad_rssi = false;  // some row was unusable
  };

  // One row: a usable one is kept in its BSSID's group, an unusable one counted.
  void Add(const Measurement& m);

  std::size_t rows() const { return rows_; }          // every row added
  std::size_t unusable() const { return unusable_; }  // rows IsUsableMeasurement rejected
  std::size_t usable() const { return rows_ - unusable_; }

  // By BSSID (sorted); ap_locator takes the readings out.
  std::map<std::string, Group, std::less<>>& groups() { return groups_; }
  const ReadingTables& tables() const { return tables_; }

 private:
  std::map<std::string, Group, std::less<>> groups_;
  ReadingTables tables_;
  std::size_t rows_ = 0, unusable_ = 0;
};

}  // namespace apmap::locate
