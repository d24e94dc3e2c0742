// Shared pieces of the AP commands (cmd_locate.cc, cmd_aps.cc): reading measurement files as
// one input, and the number formats of their tables and JSON.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/bssid_readings.h"
#include "cli_common.h"

namespace apmap::cli {

// All rows of all files, in order; unusable_rows counts what the reader skipped.
std::vector<Measurement> ReadMeasurementFiles(const std::vector<std::string>& paths,
                                              std::size_t& unusable_rows);

// The same rows streamed into locate's per-BSSID groups (never held as Measurements: 48 bytes
// a usable row); note counts the rows read, for an out-of-memory message.
locate::BssidReadings GroupMeasurementFiles(const std::vector<std::string>& paths,
                                            std::size_t& unusable_rows, MemoryNote& note);

// A number with digits decimals, "-" when not finite.
std::string Fixed(double v, int digits = 1);

// A number, null when not finite.
nlohmann::json NumberOrNull(double v);

}  // namespace apmap::cli
