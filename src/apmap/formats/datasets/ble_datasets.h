// Converters from BLE fingerprint data sets with known transmitter positions to the
// measurement file (e = 0: positions are surveyed) plus a truth file (ap_files.h).
//
// UJI BLE (Mendoza-Silva et al., Zenodo 10.5281/zenodo.1618692), one zone ("lib" or "geo"):
//   data/rss/<zone>_rss.csv  one fingerprint per row, one column per beacon, dBm; 100 = not
//                            detected (skipped); any other value is kept as it is (a value
//                            ≥ 0 dBm is then flagged by locate, not hidden here)
//   data/rss/<zone>_crd.csv  x,y of each fingerprint, m
//   data/rss/<zone>_tms.csv  per beacon detection time (ns of the phone's clock; optional)
//   data/dep/<zone>.csv      id,x,y of the beacons in the order of the RSS columns
// Kołakowski BLE (Sensors 21 6270, Zenodo 10.5281/zenodo.5457591):
//   calibration/calibration_df.csv  robot positions x, y (m, LiDAR SLAM) with rssi_<id> per
//                                   anchor (empty = missing), ts in ns since the epoch
//   anchors.csv                     id,x,y,z of the six anchors (z is dropped: 2-D estimate)
// Beacons get synthetic globally administered MACs 00:0b:1e:<set>:<zone>:<index>; the SSID is
// the beacon's label. Errors: ParseError naming the file and line (row counts that disagree,
// a column count that does not match the beacon list, non-numeric values).
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

struct ConvertedDataSet {
  std::vector<Measurement> measurements;
  std::vector<ApTruth> truth;
  ParseReport report;
};

// Stream form (for tests and fuzzing): tms may be null (times then count fingerprints).
ConvertedDataSet ParseUjiBle(std::istream& rss, std::istream& crd, std::istream* tms,
                             std::istream& dep, const std::string& zone);
// dir = the UJI_BLE_DB folder (or its parent holding UJI_BLE_DB/); zone "lib" or "geo".
ConvertedDataSet ReadUjiBle(const std::filesystem::path& dir, const std::string& zone);

ConvertedDataSet ParseKolakowskiBle(std::istream& df, std::istream& anchors,
                                    const std::string& name);
// dir = the data set folder holding anchors.csv and calibration/calibration_df.csv;
// table = another *_df.csv with x and y columns relative to dir, if wanted.
ConvertedDataSet ReadKolakowskiBle(const std::filesystem::path& dir,
                                   const std::string& table = "calibration/calibration_df.csv");

}  // namespace apmap::formats
