#include "apmap/formats/datasets/ble_datasets.h"

#include <fmt/format.h>

#include <optional>
#include <sstream>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

struct Beacon {
  std::string label;  // the id column: unique in the file
  double x_m = 0.0, y_m = 0.0;
  std::size_t line = 0;  // where it was listed
};

std::vector<Beacon> ReadBeacons(std::istream& in, const std::string& name) {
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::string scratch;
  if (!reader.Next(line)) throw ParseError(name, 0, "empty file (expected header id,x,y)");
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed header");
  std::vector<std::string_view> names;
  for (std::string_view f : fields) names.push_back(Trim(f));
  const CsvHeader header(names, reader);
  const std::size_t c_id = header.Require("id", reader);
  const std::size_t c_x = header.Require("x", reader);
  const std::size_t c_y = header.Require("y", reader);
  std::vector<Beacon> beacons;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    if (!SplitCsvFields(line, fields, scratch) || fields.size() != header.size()) {
      reader.Fail("expected " + std::to_string(header.size()) + " fields");
    }
    Beacon b;
    b.label = Trim(fields[c_id]);
    for (const Beacon& other : beacons) {
      if (other.label == b.label) {
        reader.Fail("duplicate id " + QuoteForMessage(b.label) + " (listed on line " +
                    std::to_string(other.line) + " too)");
      }
    }
    b.line = reader.line_number();
    if (!ParseDouble(Trim(fields[c_x]), b.x_m) || !ParseDouble(Trim(fields[c_y]), b.y_m)) {
      reader.Fail("x, y: not finite numbers");
    }
    beacons.push_back(std::move(b));
  }
  if (beacons.empty()) throw ParseError(name, 0, "no beacons listed");
  if (beacons.size() > 255) throw ParseError(name, 0, "more than 255 beacons");
  return beacons;
}

std::string BeaconMac(int set, int zone, std::size_t index) {
  return fmt::format("00:0b:1e:{:02x}:{:02x}:{:02x}", set, zone, index + 1);
}

// Reads the rows of a headerless numeric CSV; every row must have `columns` values
// (0 = take the first row's count).
std::vector<std::vector<double>> ReadMatrix(std::istream& in, const std::string& name,
                                            std::size_t columns) {
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::vector<std::vector<double>> rows;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    SplitFields(line, ',', fields);
    if (columns == 0) columns = fields.size();
    if (fields.size() != columns) {
      reader.Fail("expected " + std::to_string(columns) + " values, found " +
                  std::to_string(fields.size()));
    }
    std::vector<double>& row = rows.emplace_back(fields.size());
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (!ParseDouble(Trim(fields[k]), row[k])) {
        reader.Fail("column " + std::to_string(k + 1) +
                    ": not a finite number: " + QuoteForMessage(fields[k]));
      }
    }
  }
  return rows;
}

}  // namespace

ConvertedDataSet ParseUjiBle(std::istream& rss, std::istream& crd, std::istream* tms,
                             std::istream& dep, const std::string& zone) {
  const int zone_id = zone == "lib" ? 1 : zone == "geo" ? 2 : 3;
  ConvertedDataSet out;
  const std::vector<Beacon> beacons = ReadBeacons(dep, "dep/" + zone + ".csv");
  const std::string rss_name = "rss/" + zone + "_rss.csv";
  const auto values = ReadMatrix(rss, rss_name, beacons.size());
  const auto coords = ReadMatrix(crd, "rss/" + zone + "_crd.csv", 2);
  if (values.empty()) throw ParseError(rss_name, 0, "no fingerprints");
  if (coords.size() != values.size()) {
    throw ParseError(
        "rss/" + zone + "_crd.csv", 0,
        fmt::format("{} coordinates for {} fingerprints", coords.size(), values.size()));
  }
  std::vector<std::vector<double>> times;
  if (tms != nullptr) {
    times = ReadMatrix(*tms, "rss/" + zone + "_tms.csv", beacons.size());
    if (times.size() != values.size()) {
      throw ParseError("rss/" + zone + "_tms.csv", 0, "row count differs from the RSS file");
    }
  }
  for (std::size_t k = 0; k < beacons.size(); ++k) {
    out.truth.push_back({BeaconMac(1, zone_id, k), beacons[k].x_m, beacons[k].y_m, 0, false});
  }
  for (std::size_t row = 0; row < values.size(); ++row) {
    for (std::size_t k = 0; k < beacons.size(); ++k) {
      const double v = values[row][k];
      if (v == 100.0) continue;  // not detected
      Measurement m;
      m.t_s =
          !times.empty() && times[row][k] > 0.0 ? times[row][k] * 1e-9 : static_cast<double>(row);
      m.bssid = BeaconMac(1, zone_id, k);
      m.ssid = beacons[k].label;
      m.rssi_dbm = v;
      m.x_m = coords[row][0];
      m.y_m = coords[row][1];
      m.e_m = 0.0;
      m.device = "uji-" + zone;
      out.measurements.push_back(std::move(m));
    }
  }
  out.report.records = out.measurements.size();
  return out;
}

ConvertedDataSet ReadUjiBle(const std::filesystem::path& dir, const std::string& zone) {
  std::filesystem::path base = dir;
  if (std::filesystem::exists(base / "UJI_BLE_DB")) base /= "UJI_BLE_DB";
  if (std::filesystem::exists(base / "data")) base /= "data";
  std::ifstream rss = OpenForReading(base / "rss" / (zone + "_rss.csv"));
  std::ifstream crd = OpenForReading(base / "rss" / (zone + "_crd.csv"));
  std::ifstream dep = OpenForReading(base / "dep" / (zone + ".csv"));
  const std::filesystem::path tms_path = base / "rss" / (zone + "_tms.csv");
  std::optional<std::ifstream> tms;
  if (std::filesystem::exists(tms_path)) tms = OpenForReading(tms_path);
  return ParseUjiBle(rss, crd, tms ? &*tms : nullptr, dep, zone);
}

ConvertedDataSet ParseKolakowskiBle(std::istream& df, std::istream& anchors_in,
                                    const std::string& name) {
  ConvertedDataSet out;
  const std::vector<Beacon> anchors = ReadBeacons(anchors_in, "anchors.csv");
  LineReader reader(df, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::string scratch;
  if (!reader.Next(line)) throw ParseError(name, 0, "empty file");
  if (!SplitCsvFields(line, fields, scratch)) reader.Fail("malformed header");
  std::vector<std::string_view> names;
  for (std::string_view f : fields) names.push_back(Trim(f));
  const CsvHeader header(names, reader);
  const std::size_t c_x = header.Require("x", reader);
  const std::size_t c_y = header.Require("y", reader);
  const std::optional<std::size_t> c_ts = header.Find("ts");
  std::vector<std::optional<std::size_t>> c_rssi;
  bool any = false;
  for (const Beacon& a : anchors) {
    c_rssi.push_back(header.Find("rssi_" + a.label));
    any = any || c_rssi.back().has_value();
  }
  if (!any) reader.Fail("no rssi_<anchor id> column matches anchors.csv");
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    out.truth.push_back({BeaconMac(2, 1, k), anchors[k].x_m, anchors[k].y_m, 0, false});
  }
  std::size_t row = 0;
  while (reader.Next(line)) {
    if (Trim(line).empty()) continue;
    if (!SplitCsvFields(line, fields, scratch) || fields.size() != header.size()) {
      reader.Fail("expected " + std::to_string(header.size()) + " fields");
    }
    double x = 0.0, y = 0.0, ts = static_cast<double>(row);
    if (!ParseDouble(Trim(fields[c_x]), x) || !ParseDouble(Trim(fields[c_y]), y)) {
      reader.Fail("x, y: not finite numbers");
    }
    if (c_ts && !ParseDouble(Trim(fields[*c_ts]), ts)) reader.Fail("ts: not a finite number");
    if (c_ts) ts *= 1e-9;
    for (std::size_t k = 0; k < anchors.size(); ++k) {
      if (!c_rssi[k]) continue;
      const std::string_view text = Trim(fields[*c_rssi[k]]);
      if (text.empty()) continue;  // not received at this point
      double v = 0.0;
      if (!ParseDouble(text, v)) {
        reader.Fail("rssi_" + anchors[k].label + ": not a finite number: " + QuoteForMessage(text));
      }
      Measurement m;
      m.t_s = ts;
      m.bssid = BeaconMac(2, 1, k);
      m.ssid = "anchor " + anchors[k].label;
      m.rssi_dbm = v;
      m.x_m = x;
      m.y_m = y;
      m.device = "kolakowski-robot";
      out.measurements.push_back(std::move(m));
    }
    ++row;
  }
  out.report.records = out.measurements.size();
  return out;
}

ConvertedDataSet ReadKolakowskiBle(const std::filesystem::path& dir, const std::string& table) {
  std::ifstream df = OpenForReading(dir / table);
  std::ifstream anchors = OpenForReading(dir / "anchors.csv");
  return ParseKolakowskiBle(df, anchors, (dir / table).string());
}

}  // namespace apmap::formats
