#include "apmap/formats/text/geodetic_origin_text.h"

#include <fmt/format.h>

#include <vector>

#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

struct Field {
  const char* name;
  double min, max;
};

constexpr Field kFields[] = {
    {"latitude", -90.0, 90.0}, {"longitude", -180.0, 180.0}, {"height", -11000.0, 100000.0}};

// At most 40 bytes of text for a message, each byte outside printable ASCII as '?' (so that
// the message never carries a control byte to a terminal).
std::string Printable(std::string_view text) {
  std::string out(text.substr(0, 40));
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return out;
}

// Empty when text is a number of field's range; else the reason.
std::string ParseField(std::string_view text, const Field& field, double& value) {
  text = Trim(text);
  if (!ParseDouble(text, value)) {
    return fmt::format("{} {} is not a number", field.name, Printable(text));
  }
  if (value < field.min || value > field.max) {
    return fmt::format("{} {:g} is not in [{:g}, {:g}]", field.name, value, field.min, field.max);
  }
  return {};
}

}  // namespace

GeodeticOriginParse ParseGeodeticOrigin(std::string_view text) {
  GeodeticOriginParse result;
  std::vector<std::string_view> fields;
  SplitFields(text, ',', fields);
  if (fields.size() != 2 && fields.size() != 3) {
    result.error = "expected LAT,LON[,H]";
    return result;
  }
  GeodeticOrigin origin;
  double* values[] = {&origin.latitude_deg, &origin.longitude_deg, &origin.height_m};
  for (std::size_t k = 0; k < fields.size(); ++k) {
    result.error = ParseField(fields[k], kFields[k], *values[k]);
    if (!result.error.empty()) return result;
  }
  result.origin = origin;
  return result;
}

}  // namespace apmap::formats
