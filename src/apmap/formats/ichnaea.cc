#include "apmap/formats/ichnaea.h"

#include <cmath>

#include "apmap/formats/mac_address.h"

namespace apmap::formats {
namespace {

using nlohmann::json;

const json* Member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}

// A number field, or NaN when absent; a non-number is a schema error.
double Number(const json& object, const char* key, const std::string& path) {
  const json* v = Member(object, key);
  if (v == nullptr) return std::numeric_limits<double>::quiet_NaN();
  if (!v->is_number()) throw IchnaeaFieldError(path + "." + key, "not a number");
  return v->get<double>();
}

const json* Object(const json& object, const char* key, const std::string& path) {
  const json* v = Member(object, key);
  if (v != nullptr && !v->is_object()) throw IchnaeaFieldError(path + "." + key, "not an object");
  return v;
}

const json* Array(const json& object, const char* key, const std::string& path) {
  const json* v = Member(object, key);
  if (v != nullptr && !v->is_array()) throw IchnaeaFieldError(path + "." + key, "not an array");
  return v;
}

double ChannelToMhz(double channel) {
  if (channel >= 1 && channel <= 13) return 2407.0 + 5.0 * channel;
  if (channel == 14) return 2484.0;
  if (channel >= 32 && channel <= 177) return 5000.0 + 5.0 * channel;
  return 0.0;
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Reads the wifiAccessPoints array under path; drops what is unusable.
void ReadWifi(const json& parent, const std::string& path, std::vector<IchnaeaWifi>& out,
              std::size_t& dropped) {
  const json* aps = Array(parent, "wifiAccessPoints", path);
  if (aps == nullptr) return;
  std::size_t index = 0;
  for (const json& ap : *aps) {
    const std::string p =
        path + (path.empty() ? "" : ".") + "wifiAccessPoints[" + std::to_string(index++) + "]";
    if (!ap.is_object()) throw IchnaeaFieldError(p, "not an object");
    IchnaeaWifi w;
    const json* mac = Member(ap, "macAddress");
    if (mac != nullptr && !mac->is_string()) {
      throw IchnaeaFieldError(p + ".macAddress", "not a string");
    }
    const json* ssid = Member(ap, "ssid");
    if (ssid != nullptr && !ssid->is_string()) throw IchnaeaFieldError(p + ".ssid", "not a string");
    const double rssi = Number(ap, "signalStrength", p);
    const double freq = Number(ap, "frequency", p);
    const double channel = Number(ap, "channel", p);
    const double age_ms = Number(ap, "age", p);
    if (mac == nullptr || !NormalizeMac(mac->get_ref<const std::string&>(), w.bssid) ||
        !std::isfinite(rssi) || rssi < -127.0 || rssi >= 0.0) {
      ++dropped;
      continue;
    }
    if (ssid != nullptr) {
      w.ssid = ssid->get<std::string>();
      if (w.ssid.empty() || EndsWith(w.ssid, "_nomap")) {
        ++dropped;
        continue;
      }
    }
    w.rssi_dbm = rssi;
    if (std::isfinite(freq) && freq > 0.0) {
      w.freq_mhz = freq;
    } else if (std::isfinite(channel)) {
      w.freq_mhz = ChannelToMhz(channel);
    }
    w.age_s = std::isfinite(age_ms) ? age_ms / 1000.0 : 0.0;
    out.push_back(std::move(w));
  }
}

json ParseObject(std::string_view body) {
  json doc = json::parse(body.begin(), body.end(), nullptr, false);
  if (doc.is_discarded()) throw IchnaeaFieldError("", "not valid JSON");
  if (!doc.is_object()) throw IchnaeaFieldError("", "the body is not a JSON object");
  return doc;
}

}  // namespace

GeosubmitBody ParseGeosubmit(std::string_view body) {
  const json doc = ParseObject(body);
  GeosubmitBody out;
  const json* items = Array(doc, "items", "");
  if (items == nullptr) throw IchnaeaFieldError("items", "missing");
  std::size_t index = 0;
  for (const json& item : *items) {
    const std::string p = "items[" + std::to_string(index++) + "]";
    if (!item.is_object()) throw IchnaeaFieldError(p, "not an object");
    IchnaeaReport r;
    const double ts_ms = Number(item, "timestamp", p);
    if (std::isfinite(ts_ms)) r.timestamp_s = ts_ms / 1000.0;
    const json* pos = Object(item, "position", p);
    if (pos != nullptr) {
      const std::string pp = p + ".position";
      r.latitude_deg = Number(*pos, "latitude", pp);
      r.longitude_deg = Number(*pos, "longitude", pp);
      r.accuracy_m = Number(*pos, "accuracy", pp);
      const double age_ms = Number(*pos, "age", pp);
      r.position_age_s = std::isfinite(age_ms) ? age_ms / 1000.0 : 0.0;
    }
    std::size_t dropped = 0;
    ReadWifi(item, p, r.wifi, dropped);
    const bool usable = pos != nullptr && std::isfinite(r.latitude_deg) &&
                        std::isfinite(r.longitude_deg) && std::abs(r.latitude_deg) <= 90.0 &&
                        std::abs(r.longitude_deg) <= 180.0 &&
                        !(std::isfinite(r.accuracy_m) && r.accuracy_m < 0.0);
    if (!usable) {
      ++out.reports_dropped;
      out.wifi_dropped += dropped + r.wifi.size();
      continue;
    }
    out.wifi_dropped += dropped;
    out.reports.push_back(std::move(r));
  }
  return out;
}

GeolocateBody ParseGeolocate(std::string_view body) {
  const json doc = ParseObject(body);
  GeolocateBody out;
  ReadWifi(doc, "", out.wifi, out.wifi_dropped);
  return out;
}

json IchnaeaErrorBody(int code, std::string_view domain, std::string_view reason,
                      std::string_view message, std::string_view field_path) {
  json item = {{"domain", domain}, {"reason", reason}, {"message", message}};
  if (!field_path.empty()) {
    item["location"] = field_path;
    item["locationType"] = "body";
  }
  return {{"error", {{"errors", json::array({item})}, {"code", code}, {"message", message}}}};
}

}  // namespace apmap::formats
