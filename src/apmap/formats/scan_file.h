// Scans from measurement files (measurement_file.h): the rows `apmap track` writes for one
// scan share t_s and the dead-reckoned place, so grouping them (position/scan_grouping.h) gives
// back the scans, each with the position the file gives it. Errors: measurement_file.h's.
#pragma once

#include <filesystem>
#include <vector>

#include "apmap/formats/parse_error.h"
#include "apmap/position/scan_grouping.h"

namespace apmap::formats {

std::vector<position::PositionedScan> ReadScans(const std::filesystem::path& path,
                                                ParseReport* report = nullptr);

}  // namespace apmap::formats
