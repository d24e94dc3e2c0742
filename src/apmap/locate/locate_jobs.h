// How LocateAccessPoints divides its input (internal to the locate library): one Job per
// BSSID — its usable measurements on the floor where it was heard strongest (ties: more
// measurements), its median frequency and its misses — and units of work: one BSSID, or the
// BSSIDs of one physical AP (dual_band.h), largest first so that one big AP does not start
// last and leave the other threads idle (results do not depend on the order).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "apmap/locate/dual_band.h"
#include "apmap/locate/joint_model.h"
#include "apmap/locate/reading.h"
#include "apmap/locate/reading_buffer.h"

namespace apmap::locate {

struct Job {
  std::string bssid, ssid;
  ReadingBuffer own;
  int floor = 0;
  bool has_floor = false;
  bool multi_floor = false;
  bool bad_rssi = false;
  double freq_mhz = 0.0;          // median frequency of its measurements (0: unknown)
  std::vector<MissPoint> misses;  // scanned places where it was never heard (negative info)
};

// usable: the BSSID's usable readings (tables: what their floor_band indices stand for); they
// become the job's own, the other floors' taken out in place.
Job MakeJob(std::string bssid, std::string ssid, ReadingBuffer usable, bool bad_rssi,
            const ReadingTables& tables);

// What the dual-band rule needs to know of a job.
BssidSummary SummaryOf(const Job& job);

// Units of work over jobs: every job not in a group alone, then each group; largest first.
std::vector<std::vector<std::size_t>> WorkUnits(const std::vector<Job>& jobs,
                                                std::vector<std::vector<std::size_t>> groups);

}  // namespace apmap::locate
