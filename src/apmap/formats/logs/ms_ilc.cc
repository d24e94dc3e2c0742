#include "apmap/formats/logs/ms_ilc.h"

#include <cstdint>
#include <vector>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/mac_address.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

enum class Record { kAccel, kGyro, kMag, kRotationVector, kWifi, kWaypoint, kOther };

Record Classify(std::string_view type) {
  // Ordered by frequency in the real files (sensors ~50 Hz each, WiFi ~40 rows per 2 s scan).
  if (type == "TYPE_ACCELEROMETER") return Record::kAccel;
  if (type == "TYPE_GYROSCOPE") return Record::kGyro;
  if (type == "TYPE_MAGNETIC_FIELD") return Record::kMag;
  if (type == "TYPE_ROTATION_VECTOR") return Record::kRotationVector;
  if (type == "TYPE_WIFI") return Record::kWifi;
  if (type == "TYPE_WAYPOINT") return Record::kWaypoint;
  return Record::kOther;
}

double RequireDouble(const LineReader& reader, std::string_view field, const char* what) {
  double value = 0.0;
  if (!ParseDouble(field, value)) {
    reader.Fail(std::string(what) + ": not a finite number: " + QuoteForMessage(field));
  }
  return value;
}

std::int64_t RequireInt(const LineReader& reader, std::string_view field, const char* what) {
  std::int64_t value = 0;
  if (!ParseInt64(field, value)) {
    reader.Fail(std::string(what) + ": not an integer: " + QuoteForMessage(field));
  }
  return value;
}

void RequireFields(const LineReader& reader, const std::vector<std::string_view>& fields,
                   std::size_t count, std::string_view type, const char* layout) {
  if (fields.size() < count) {
    reader.Fail(std::string(type) + ": expected " + std::to_string(count) + " fields (" + layout +
                "), found " + std::to_string(fields.size()));
  }
}

// The WiFi scan being assembled: rows with the same record time.
struct OpenScan {
  bool open = false;
  std::int64_t time_ms = 0;
  WifiScan scan;
  std::vector<std::int64_t> last_seen_ms;  // per observation, to keep the freshest duplicate
};

class MsIlcParser {
 public:
  MsIlcParser(std::istream& in, const std::string& name) : reader_(in, name) {
    log_.source = name;
    log_.format = LogFormat::kMsIlc;
  }

  SensorLog Run() {
    std::string_view line;
    while (reader_.Next(line)) {
      if (line.empty() || Trim(line).empty()) {
        log_.report.Skip("blank line");
      } else if (line.front() == '#') {
        Header(line);
      } else {
        Data(line);
      }
    }
    CloseScan();
    log_.report.lines = reader_.line_number();
    if (reader_.line_number() == 0) throw ParseError(log_.source, 0, "empty file");
    if (!has_t0_) throw ParseError(log_.source, 0, "MS ILC path file without data records");
    FinishMetadata();
    detail::RequireSamples(log_);
    return std::move(log_);
  }

 private:
  void Header(std::string_view line) {
    SplitFields(line.substr(1), '\t', fields_);
    std::string sensor_prefix;  // "msilc.sensor.<type>." on a sensor description line
    for (const std::string_view field : fields_) {
      const std::string_view item = Trim(field);
      if (item.empty()) continue;
      const std::size_t colon = item.find(':');
      if (colon == std::string_view::npos) {
        log_.report.Skip("header field without ':'");
        continue;
      }
      const std::string_view key = item.substr(0, colon);
      const std::string_view value = item.substr(colon + 1);
      if (key == "type" && sensor_prefix.empty()) {
        sensor_prefix = "msilc.sensor." + std::string(value) + ".";
        continue;
      }
      if (!sensor_prefix.empty()) {
        log_.metadata[sensor_prefix + std::string(key)] = value;
      } else {
        log_.metadata["msilc." + std::string(key)] = value;
      }
    }
  }

  void Data(std::string_view line) {
    SplitFields(line, '\t', fields_);
    const std::int64_t time_ms = RequireInt(reader_, fields_[0], "timestamp (Unix ms)");
    if (fields_.size() < 2 || Trim(fields_[1]).empty()) {
      reader_.Fail("expected a record type after the timestamp");
    }
    if (!has_t0_) {
      has_t0_ = true;
      t0_ms_ = time_ms;
      log_.t0_unix_s = static_cast<double>(t0_ms_) / 1000.0;
    }
    // Differences of int64 milliseconds are exact; only then convert to seconds.
    double elapsed_ms = 0.0;
    if (!ExactTickDifference(time_ms, t0_ms_, elapsed_ms)) {
      reader_.Fail("timestamp: implausibly far from the first record's");
    }
    const double t_s = elapsed_ms / 1000.0;
    const std::string_view type = Trim(fields_[1]);
    switch (Classify(type)) {
      case Record::kAccel:
        Vector(log_.accel, t_s, type, "accel");
        break;
      case Record::kGyro:
        Vector(log_.gyro, t_s, type, "gyro");
        break;
      case Record::kMag:
        Vector(log_.mag, t_s, type, "mag");
        break;
      case Record::kRotationVector:
        Vector(log_.rotation_vector, t_s, type, "rotation-vector");
        break;
      case Record::kWifi:
        Wifi(time_ms, t_s);
        break;
      case Record::kWaypoint:
        Waypoint(t_s);
        break;
      case Record::kOther:
        log_.report.Skip(type);
        break;
    }
  }

  void Vector(std::vector<Vec3Sample>& stream, double t_s, std::string_view type,
              std::string_view stream_name) {
    RequireFields(reader_, fields_, 5, type, "time, type, x, y, z, accuracy");
    Vec3Sample sample;
    sample.t_s = t_s;
    sample.value.x() = RequireDouble(reader_, fields_[2], "x");
    sample.value.y() = RequireDouble(reader_, fields_[3], "y");
    sample.value.z() = RequireDouble(reader_, fields_[4], "z");
    if (detail::AppendInTimeOrder(stream, sample, stream_name, log_.report, log_.source,
                                  reader_.line_number())) {
      ++log_.report.records;
    }
  }

  void Waypoint(double t_s) {
    RequireFields(reader_, fields_, 4, "TYPE_WAYPOINT", "time, type, x, y");
    TruthPoint point;
    point.t_s = t_s;
    point.x_m = RequireDouble(reader_, fields_[2], "x");
    point.y_m = RequireDouble(reader_, fields_[3], "y");
    if (detail::AppendInTimeOrder(log_.truth, point, "truth", log_.report, log_.source,
                                  reader_.line_number())) {
      ++log_.report.records;
    }
  }

  // ssid, bssid, rssi, frequency, last-seen: parsed from the end of the row, so that an SSID
  // holding a tab (joined back) cannot shift the numeric columns; trailing empty fields beyond
  // the 7 of the layout (trailing tabs) are ignored.
  void Wifi(std::int64_t time_ms, double t_s) {
    std::size_t n = fields_.size();
    while (n > 7 && Trim(fields_[n - 1]).empty()) --n;
    if (n < 7) {
      reader_.Fail(
          "TYPE_WIFI: expected 7 fields (time, type, ssid, bssid, rssi, frequency, "
          "last-seen ms), found " +
          std::to_string(n));
    }
    WifiObservation observation;
    if (!NormalizeMac(fields_[n - 4], observation.bssid)) {
      reader_.Fail("TYPE_WIFI: bssid is not a MAC address: " + QuoteForMessage(fields_[n - 4]));
    }
    observation.rssi_dbm = RequireDouble(reader_, fields_[n - 3], "TYPE_WIFI rssi");
    observation.freq_mhz = RequireDouble(reader_, fields_[n - 2], "TYPE_WIFI frequency");
    const std::int64_t last_seen_ms = RequireInt(reader_, fields_[n - 1], "TYPE_WIFI last-seen");
    double age_ms = 0.0;
    if (!ExactTickDifference(time_ms, last_seen_ms, age_ms)) {
      reader_.Fail("TYPE_WIFI last-seen: implausibly far from the record time");
    }
    observation.age_s = age_ms / 1000.0;
    observation.ssid = fields_[2];
    for (std::size_t i = 3; i + 4 < n; ++i) {
      observation.ssid += '\t';
      observation.ssid += fields_[i];
    }

    if (!scan_.open || time_ms != scan_.time_ms) {
      const bool has_last = scan_.open || !log_.wifi.empty();
      const double last_t_s = scan_.open ? scan_.scan.t_s : has_last ? log_.wifi.back().t_s : 0.0;
      if (!detail::AcceptInTimeOrder(t_s, last_t_s, has_last, "wifi", log_.report, log_.source,
                                     reader_.line_number())) {
        return;
      }
      CloseScan();
      scan_.open = true;
      scan_.time_ms = time_ms;
      scan_.scan.t_s = t_s;
    }
    // The same BSSID twice in one scan (seen in the real files: an AP that changed channel,
    // reported with its old cached entry too): keep the most recently seen entry.
    auto& observations = scan_.scan.observations;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (observations[i].bssid == observation.bssid) {
        log_.report.Skip("duplicate bssid in wifi scan");
        if (last_seen_ms > scan_.last_seen_ms[i]) {
          observations[i] = std::move(observation);
          scan_.last_seen_ms[i] = last_seen_ms;
        }
        return;
      }
    }
    observations.push_back(std::move(observation));
    scan_.last_seen_ms.push_back(last_seen_ms);
    ++log_.report.records;
  }

  void CloseScan() {
    if (!scan_.open) return;
    log_.wifi.push_back(std::move(scan_.scan));
    scan_.scan = WifiScan();
    scan_.last_seen_ms.clear();
    scan_.open = false;
  }

  void FinishMetadata() {
    auto& m = log_.metadata;
    const auto raw = [&](const char* key) -> std::string {
      const auto it = m.find(std::string("msilc.") + key);
      return it == m.end() ? std::string() : it->second;
    };
    const std::string brand = raw("Brand");
    const std::string model = raw("Model");
    if (!brand.empty() || !model.empty()) {
      m["phone"] = brand.empty() ? model : model.empty() ? brand : brand + " " + model;
    }
    if (const std::string floor = raw("FloorName"); !floor.empty()) {
      m["floor"] = floor;
      int number = 0;
      if (ParseMsIlcFloorName(floor, number)) {
        for (TruthPoint& point : log_.truth) {
          point.floor = number;
          point.has_floor = true;
        }
      }
    }
    if (const std::string site = raw("SiteName"); !site.empty()) m["site"] = site;
    if (const std::string start = raw("startTime"); !start.empty()) m["start_unix_ms"] = start;
    if (const std::string end = raw("endTime"); !end.empty()) m["end_unix_ms"] = end;
  }

  LineReader reader_;
  SensorLog log_;
  std::vector<std::string_view> fields_;
  bool has_t0_ = false;
  std::int64_t t0_ms_ = 0;
  OpenScan scan_;
};

}  // namespace

bool ParseMsIlcFloorName(std::string_view floor_name, int& floor) {
  floor_name = Trim(floor_name);
  if (floor_name.size() < 2) return false;
  char letter = floor_name.front();
  std::string_view digits = floor_name.substr(1);
  if (letter >= '0' && letter <= '9') {  // "4F", "1B"
    letter = floor_name.back();
    digits = floor_name.substr(0, floor_name.size() - 1);
  }
  if (letter != 'F' && letter != 'B') return false;
  std::int64_t number = 0;
  if (digits.empty() || digits.front() < '0' || digits.front() > '9') return false;
  if (!ParseInt64(digits, number) || number > 1000) return false;
  floor = static_cast<int>(letter == 'B' ? -number : number);
  return true;
}

SensorLog ReadMsIlc(std::istream& in, const std::string& name) {
  return MsIlcParser(in, name).Run();
}

SensorLog ReadMsIlc(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadMsIlc(in, path.string());
}

}  // namespace apmap::formats
