// Mozilla ichnaea's JSON bodies (https://ichnaea.readthedocs.io/en/latest/api/), the protocol
// beaconDB and NeoStumbler-style clients speak: the geosubmit v2 report batch, the geolocate
// v1 query, and ichnaea's error body (the Google Geolocation API shape).
//
//   geosubmit: {"items": [{"timestamp": ms, "position": {"latitude", "longitude", "accuracy",
//               "age", ...}, "wifiAccessPoints": [{"macAddress", "signalStrength",
//               "frequency" | "channel", "age", "ssid", ...}], ...}]}
//   geolocate: {"wifiAccessPoints": [{"macAddress", "signalStrength", "frequency", "age"}], ...}
//   error:     {"error": {"errors": [{"domain", "reason", "message", "location",
//               "locationType"}], "code", "message"}}
//
// Unknown fields are ignored (cellTowers, bluetoothBeacons, fallbacks, …). A field of the wrong
// JSON type is a schema error: IchnaeaFieldError with the field's path ("items[2].position.
// latitude"); the server answers 400 with that path in the error's "location". Values of the
// right type but unusable drop their entry instead, counted (ichnaea does the same): a report
// without a position or with latitude/longitude out of range or a negative accuracy; an AP
// without a valid MAC or signalStrength outside [−127, 0) dBm; an AP whose SSID ends in
// "_nomap" (the opt-out convention) or is present and empty (a hidden network, which its owner
// did not publish). An absent SSID is unknown, not hidden: the AP is kept.
// age: ms (ichnaea), converted to s; channel → frequency by IEEE 802.11 (2.4 GHz: 2407 + 5 ch,
// ch 14 = 2484; 5 GHz: 5000 + 5 ch).
#pragma once

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace apmap::formats {

class IchnaeaFieldError : public std::runtime_error {
 public:
  IchnaeaFieldError(std::string path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message),
        path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct IchnaeaWifi {
  std::string bssid;  // normalised lower-case ':' form
  std::string ssid;   // empty when absent
  double rssi_dbm = 0.0;
  double freq_mhz = 0.0;  // 0: unknown
  double age_s = 0.0;     // s since the AP was seen, relative to the report's timestamp
};

struct IchnaeaReport {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double timestamp_s = kNone;  // Unix time, s; NaN: absent
  double latitude_deg = 0.0, longitude_deg = 0.0;
  double accuracy_m = kNone;  // NaN: absent
  double position_age_s = 0.0;
  std::vector<IchnaeaWifi> wifi;
};

struct GeosubmitBody {
  std::vector<IchnaeaReport> reports;
  std::size_t reports_dropped = 0;  // no usable position
  std::size_t wifi_dropped = 0;     // invalid MAC or signal, _nomap, hidden
};

struct GeolocateBody {
  std::vector<IchnaeaWifi> wifi;
  std::size_t wifi_dropped = 0;
};

// Throw IchnaeaFieldError (path "" for a body that is not JSON or not an object).
GeosubmitBody ParseGeosubmit(std::string_view body);
GeolocateBody ParseGeolocate(std::string_view body);

// ichnaea's error body. field_path, when not empty, goes into the error item's "location"
// (with "locationType": "body"), as the Google API error items carry it.
nlohmann::json IchnaeaErrorBody(int code, std::string_view domain, std::string_view reason,
                                std::string_view message, std::string_view field_path = {});

}  // namespace apmap::formats
