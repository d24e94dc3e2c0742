#include "apmap/formats/scan_file.h"

#include "apmap/formats/measurement_file.h"

namespace apmap::formats {

std::vector<position::PositionedScan> ReadScans(const std::filesystem::path& path,
                                                ParseReport* report) {
  return position::GroupMeasurementsIntoScans(ReadMeasurements(path, report));
}

}  // namespace apmap::formats
