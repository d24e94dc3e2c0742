// Reading any phone log: the format is detected from the first non-blank line, then the
// format's reader runs (ms_ilc.h, ipin.h, oxford_steps.h, native_csv.h).
//
// Detection rules (first non-blank line, a UTF-8 byte-order mark ignored):
//   native-csv   the line is exactly `t_s,sensor,x,y,z`
//   ms-ilc       starts with "#\t" (a header line), or is `<digits>\tTYPE_...`
//   ipin         starts with '%' (a comment), or is `<TAG>;...` with TAG of 1-8 A-Z/0-9
//   oxford-steps 7 comma-separated fields: an integer, three numbers, three integers
// A measurement file (header with bssid and rssi_dbm) is recognised and refused with a message
// that points to ReadMeasurements. Anything else is a ParseError at the line that was tried,
// naming the four formats. An empty (or blank-only) file is a ParseError at line 0.
#pragma once

#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

#include "apmap/formats/logs/ipin.h"
#include "apmap/formats/logs/sensor_log.h"

namespace apmap::formats {

// The format of a log whose first non-blank line is line; nullopt when none matches.
std::optional<LogFormat> DetectLogFormat(std::string_view first_line);

// Options of the individual readers that ReadSensorLog passes on.
struct ReadLogOptions {
  IpinOptions ipin;
};

// Detects the format and reads the log. name is used in messages and as SensorLog::source.
SensorLog ReadSensorLog(std::istream& in, const std::string& name,
                        const ReadLogOptions& options = {});
SensorLog ReadSensorLog(const std::filesystem::path& path, const ReadLogOptions& options = {});

}  // namespace apmap::formats
