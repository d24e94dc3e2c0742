// The bridge between locate's results and the AP files of ap_files.h: an ApResult as an
// aps.csv row, and the rows of aps.csv and of a truth file as the inputs of EvaluateAps
// (locate/ap_evaluation.h). Field by field; a result without a position keeps the row's empty
// (NaN) x_m, y_m, and the flags bit set is written as its names ("a|b", FlagsToString).
#pragma once

#include <vector>

#include "apmap/formats/aps/ap_files.h"
#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/ap_locator.h"

namespace apmap::formats {

ApRecord ToApRecord(const locate::ApResult& result);
std::vector<ApRecord> ToApRecords(const std::vector<locate::ApResult>& results);

std::vector<locate::EstimatedAp> ToEstimatedAps(const std::vector<ApRecord>& records);
std::vector<locate::EstimatedAp> ToEstimatedAps(const std::vector<locate::ApResult>& results);
std::vector<locate::KnownAp> ToKnownAps(const std::vector<ApTruth>& truth);

}  // namespace apmap::formats
