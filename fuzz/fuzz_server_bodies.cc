// libFuzzer target: the server's request-body readers on arbitrary bytes — measurement rows as
// CSV and as JSON (formats/measurement_rows.h) and ichnaea's geosubmit and geolocate bodies
// (formats/ichnaea.h). Their documented failures are ParseError and IchnaeaFieldError; anything
// else, or an accepted row that the store's CHECK constraints would refuse, is a bug. When the
// strict file reader accepts the same CSV, every one of its rows must be accepted or rejected
// by line here (none lost, none invented).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "apmap/formats/ichnaea.h"
#include "apmap/formats/measurement_rows.h"
#include "apmap/locate/hygiene.h"
#include "fuzz_common.h"

namespace {

void CheckRows(const apmap::formats::MeasurementRows& rows) {
  if (rows.errors.size() > rows.rejected ||
      rows.errors.size() > apmap::formats::MeasurementRows::kMaxRowErrors) {
    apmap::fuzz::Violated("error list inconsistent with the rejected count");
  }
  for (const apmap::Measurement& m : rows.accepted) {
    if (m.bssid.size() != 17 || !apmap::locate::IsUsableMeasurement(m) || !(m.e_m >= 0.0) ||
        m.freq_mhz < 0.0 || m.ssid.size() > apmap::formats::kMaxTextBytes) {
      apmap::fuzz::Violated("accepted a row the store would refuse");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  try {
    const auto rows = apmap::formats::ReadMeasurementCsvRows(body, "body.csv");
    CheckRows(rows);
    if (const auto strict = apmap::fuzz::ReadMeasurementsOrNothing(data, size);
        strict && strict->size() != rows.accepted.size() + rows.rejected) {
      apmap::fuzz::Violated("CSV rows lost or invented against ReadMeasurements");
    }
  } catch (const apmap::formats::ParseError&) {
  }
  try {
    CheckRows(apmap::formats::ReadMeasurementJsonRows(body, "body.json"));
  } catch (const apmap::formats::ParseError&) {
  }
  try {
    const auto submit = apmap::formats::ParseGeosubmit(body);
    for (const auto& r : submit.reports) {
      if (!(std::abs(r.latitude_deg) <= 90.0) || !(std::abs(r.longitude_deg) <= 180.0)) {
        apmap::fuzz::Violated("geosubmit report with an impossible position");
      }
      for (const auto& w : r.wifi) {
        if (w.bssid.size() != 17 || !(w.rssi_dbm < 0.0) || w.ssid.ends_with("_nomap")) {
          apmap::fuzz::Violated("geosubmit AP that should have been dropped");
        }
      }
    }
  } catch (const apmap::formats::IchnaeaFieldError&) {
  }
  try {
    (void)apmap::formats::ParseGeolocate(body);
  } catch (const apmap::formats::IchnaeaFieldError&) {
  }
  return 0;
}
