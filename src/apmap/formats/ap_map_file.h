// The AP map of `apmap eval-position` / `apmap position` from aps.csv (ap_files.h, what
// `apmap locate -o` writes): per row with a position, bssid, x_m, y_m, floor, r95_m and the
// fitted c_dbm, n (empty: the map's default, position/ap_map.h). Rows without a position
// (no_estimate) or beyond kMaxLocalCoordinateM are skipped and counted ("no position",
// "position beyond 100 km"), as are non-positive r95 values, which are then unknown
// ("r95_m not positive"). Everything else that is wrong is ap_files.h's
// ParseError "file:line: column: reason"; a file with no positioned AP is a ParseError too.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "apmap/formats/ap_files.h"
#include "apmap/formats/parse_error.h"
#include "apmap/position/ap_map.h"

namespace apmap::formats {

// The map rows of the estimates (the skips counted in report when given).
std::vector<position::MapAp> ApMapRows(const std::vector<ApRecord>& records,
                                       ParseReport* report = nullptr);

position::ApMap ReadApMap(const std::filesystem::path& path, ParseReport* report = nullptr,
                          const position::ApMapSettings& settings = {});

}  // namespace apmap::formats
