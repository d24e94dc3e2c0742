#include "apmap/formats/logs/ipin.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

void ValidateOptions(const IpinOptions& options) {
  const bool has_lat = !std::isnan(options.origin_lat_deg);
  const bool has_lon = !std::isnan(options.origin_lon_deg);
  if (has_lat != has_lon) {
    throw std::invalid_argument("IpinOptions: give both origin_lat_deg and origin_lon_deg");
  }
  if (has_lat &&
      !(std::abs(options.origin_lat_deg) <= 90.0 && std::abs(options.origin_lon_deg) <= 180.0)) {
    throw std::invalid_argument("IpinOptions: origin out of range (|lat| <= 90, |lon| <= 180)");
  }
}

// A record tag: 1 to 8 upper-case letters or digits ("ACCE", "BLE4").
bool LooksLikeTag(std::string_view tag) {
  if (tag.empty() || tag.size() > 8) return false;
  for (const char c : tag) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
  }
  return true;
}

class IpinParser {
 public:
  IpinParser(std::istream& in, const std::string& name, const IpinOptions& options)
      : reader_(in, name) {
    log_.source = name;
    log_.format = LogFormat::kIpin;
    if (!std::isnan(options.origin_lat_deg)) {
      SetOrigin(options.origin_lat_deg, options.origin_lon_deg);
    }
  }

  SensorLog Run() {
    std::string_view line;
    while (reader_.Next(line)) {
      const std::string_view trimmed = Trim(line);
      if (trimmed.empty()) {
        log_.report.Skip("blank line");
      } else if (trimmed.front() == '%') {
        ++comments_;
      } else {
        Record(line);
      }
    }
    CloseScan();
    log_.report.lines = reader_.line_number();
    if (reader_.line_number() == 0) throw ParseError(log_.source, 0, "empty file");
    log_.metadata["ipin.comment_lines"] = std::to_string(comments_);
    detail::RequireSamples(log_);
    return std::move(log_);
  }

 private:
  void Record(std::string_view line) {
    SplitFields(line, ';', fields_);
    const std::string_view tag = Trim(fields_[0]);
    if (!LooksLikeTag(tag)) {
      reader_.Fail("not an IPIN record (expected TAG;AppTimestamp;...): " + QuoteForMessage(line));
    }
    if (tag == "ACCE") {
      Vector(log_.accel, tag, "accel");
    } else if (tag == "GYRO") {
      Vector(log_.gyro, tag, "gyro");
    } else if (tag == "MAGN") {
      Vector(log_.mag, tag, "mag");
    } else if (tag == "WIFI") {
      Wifi();
    } else if (tag == "POSI") {
      Position();
    } else {
      log_.report.Skip(tag);
    }
  }

  void RequireFields(std::size_t count, std::string_view tag, const char* layout) const {
    if (fields_.size() < count) {
      reader_.Fail(std::string(tag) + ": expected " + std::to_string(count) + " fields (" + layout +
                   "), found " + std::to_string(fields_.size()));
    }
  }

  double Number(std::size_t index, const char* what) const {
    double value = 0.0;
    if (!ParseDouble(fields_[index], value)) {
      reader_.Fail(std::string(what) + ": not a finite number: " + QuoteForMessage(fields_[index]));
    }
    return value;
  }

  void Vector(std::vector<Vec3Sample>& stream, std::string_view tag, std::string_view name) {
    RequireFields(7, tag, "tag, AppTimestamp, SensorTimestamp, x, y, z, accuracy");
    Vec3Sample sample;
    sample.t_s = Number(1, "AppTimestamp");
    sample.value.x() = Number(3, "x");
    sample.value.y() = Number(4, "y");
    sample.value.z() = Number(5, "z");
    if (detail::AppendInTimeOrder(stream, sample, name, log_.report, log_.source,
                                  reader_.line_number())) {
      ++log_.report.records;
    }
  }

  // Parsed from the end (an SSID holding ';' is joined back); see ms_ilc.cc for the same idea.
  void Wifi() {
    RequireFields(7, "WIFI", "tag, AppTimestamp, SensorTimestamp, SSID, BSSID, frequency, RSS");
    const std::size_t n = fields_.size();
    const double t_s = Number(1, "AppTimestamp");
    WifiObservation observation;
    if (!NormalizeMac(fields_[n - 3], observation.bssid)) {
      reader_.Fail("WIFI: MAC_BSSID is not a MAC address: " + QuoteForMessage(fields_[n - 3]));
    }
    observation.freq_mhz = Number(n - 2, "WIFI frequency");
    observation.rssi_dbm = Number(n - 1, "WIFI RSS");
    observation.ssid = fields_[3];
    for (std::size_t i = 4; i + 3 < n; ++i) {
      observation.ssid += ';';
      observation.ssid += fields_[i];
    }
    if (!scan_open_ || t_s != scan_.t_s) {
      const bool has_last = scan_open_ || !log_.wifi.empty();
      const double last_t_s = scan_open_ ? scan_.t_s : has_last ? log_.wifi.back().t_s : 0.0;
      if (!detail::AcceptInTimeOrder(t_s, last_t_s, has_last, "wifi", log_.report, log_.source,
                                     reader_.line_number())) {
        return;
      }
      CloseScan();
      scan_open_ = true;
      scan_.t_s = t_s;
    }
    for (const WifiObservation& seen : scan_.observations) {
      if (seen.bssid == observation.bssid) {  // no last-seen time to choose by: keep the first
        log_.report.Skip("duplicate bssid in wifi scan");
        return;
      }
    }
    scan_.observations.push_back(std::move(observation));
    ++log_.report.records;
  }

  void CloseScan() {
    if (!scan_open_) return;
    log_.wifi.push_back(std::move(scan_));
    scan_ = WifiScan();
    scan_open_ = false;
  }

  void Position() {
    RequireFields(7, "POSI", "tag, Timestamp, Counter, Latitude, Longitude, floor, building");
    const double t_s = Number(1, "POSI Timestamp");
    const double lat_deg = Number(3, "POSI Latitude");
    const double lon_deg = Number(4, "POSI Longitude");
    if (std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0) {
      reader_.Fail("POSI: latitude/longitude out of range: " + QuoteForMessage(fields_[3]) + ", " +
                   QuoteForMessage(fields_[4]));
    }
    std::int64_t floor = 0;
    if (!ParseInt64(fields_[5], floor) || floor < -1000 || floor > 1000) {
      reader_.Fail("POSI floor: not an integer floor number: " + QuoteForMessage(fields_[5]));
    }
    if (!projection_) SetOrigin(lat_deg, lon_deg);
    TruthPoint point;
    point.t_s = t_s;
    double up_m = 0.0;
    projection_->Forward(lat_deg, lon_deg, 0.0, point.x_m, point.y_m, up_m);
    point.floor = static_cast<int>(floor);
    point.has_floor = true;
    if (detail::AppendInTimeOrder(log_.truth, point, "truth", log_.report, log_.source,
                                  reader_.line_number())) {
      ++log_.report.records;
      if (log_.metadata.count("building") == 0) {
        log_.metadata["building"] = std::string(Trim(fields_[6]));
      }
    }
  }

  void SetOrigin(double lat_deg, double lon_deg) {
    projection_.emplace(lat_deg, lon_deg, 0.0);
    log_.origin_lat_deg = lat_deg;
    log_.origin_lon_deg = lon_deg;
  }

  LineReader reader_;
  SensorLog log_;
  std::vector<std::string_view> fields_;
  std::optional<GeographicLib::LocalCartesian> projection_;
  WifiScan scan_;
  bool scan_open_ = false;
  std::size_t comments_ = 0;
};

}  // namespace

SensorLog ReadIpin(std::istream& in, const std::string& name, const IpinOptions& options) {
  ValidateOptions(options);
  return IpinParser(in, name, options).Run();
}

SensorLog ReadIpin(const std::filesystem::path& path, const IpinOptions& options) {
  ValidateOptions(options);
  std::ifstream in = OpenForReading(path);
  return IpinParser(in, path.string(), options).Run();
}

}  // namespace apmap::formats
