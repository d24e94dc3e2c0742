// Parameter sensitivity of the step detector on the Oxford walks (docs/steps.md). Not a test:
// prints the count error (%) per walk for each settings variant given on the command line.
//   step_detector_sweep "" thesis "T=3" "gate=6,maxiv=1.2" "scale=0.5" ...
// Keys: T threshold_mps3, f adaptive_threshold_fraction, W adaptive_window_s, h hysteresis (0/1),
// refr min_step_interval_s, gate gate_steps (0 = walking gate off), maxiv max_step_interval_s,
// fc cutoff_hz, order filter_order, rate rate_hz, gap max_gap_s, thesis=1 (start from
// Thesis()); input perturbations: scale (multiplies |a| − 9.81), skip (drops the first n
// samples: another grid phase), decim (keeps every n-th sample: a slower phone).
// Columns: the six validation walks of user1, then the two optimisation walks (truth: pads).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apmap/nav/step_detector.h"
#include "oxford_walks.h"

namespace {

using apmap::nav::StepDetector;
using apmap::nav::StepDetectorSettings;

struct Variant {
  StepDetectorSettings settings;
  double scale = 1.0;
  std::size_t skip = 0;
  std::size_t decimate = 1;
};

Variant Parse(const std::string& spec) {
  Variant v;
  if (spec == "thesis") {
    v.settings = StepDetectorSettings::Thesis();
    return v;
  }
  std::size_t p = 0;
  while (p < spec.size()) {
    std::size_t c = spec.find(',', p);
    if (c == std::string::npos) c = spec.size();
    const std::string kv = spec.substr(p, c - p);
    p = c + 1;
    const std::size_t e = kv.find('=');
    if (e == std::string::npos) continue;
    const std::string k = kv.substr(0, e);
    const double x = std::atof(kv.substr(e + 1).c_str());
    StepDetectorSettings& s = v.settings;
    if (k == "thesis") {
      s = StepDetectorSettings::Thesis();
    } else if (k == "T") {
      s.threshold_mps3 = x;
    } else if (k == "f") {
      s.adaptive_threshold_fraction = x;
    } else if (k == "W") {
      s.adaptive_window_s = x;
    } else if (k == "h") {
      s.hysteresis = x != 0.0;
    } else if (k == "refr") {
      s.min_step_interval_s = x;
    } else if (k == "gate") {
      s.walking_gate = x > 0.0;
      if (x > 0.0) s.gate_steps = static_cast<int>(x);
    } else if (k == "maxiv") {
      s.max_step_interval_s = x;
    } else if (k == "fc") {
      s.cutoff_hz = x;
    } else if (k == "order") {
      s.filter_order = static_cast<int>(x);
    } else if (k == "rate") {
      s.rate_hz = x;
    } else if (k == "gap") {
      s.max_gap_s = x;
    } else if (k == "scale") {
      v.scale = x;
    } else if (k == "skip") {
      v.skip = static_cast<std::size_t>(x);
    } else if (k == "decim") {
      v.decimate = static_cast<std::size_t>(x);
    } else {
      std::fprintf(stderr, "unknown key %s\n", k.c_str());
      std::exit(2);
    }
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string base = std::string(APMAP_SHARED_DATA_DIR) + "/oxford-steps/";
  const char* validation[] = {
      "user1_armband_1506423438471.csv", "user1_backpocket_1506422470497.csv",
      "user1_bag_1506423095164.csv",     "user1_frontpocket_1506422223341.csv",
      "user1_hand_1506421989895.csv",    "user1_neckpouch_1506422851785.csv"};
  std::vector<apmap::testing::OxfordWalk> walks;
  for (const char* f : validation) {
    walks.push_back(apmap::testing::ReadOxfordValidationWalk(base + "validation/" + f));
  }
  for (const char* d : {"Pixel_Jamie_Hard_InHand_1", "Samsung_Carmelo_Hard_FrontPocket_1"}) {
    walks.push_back(apmap::testing::ReadOxfordOptimisationWalk(base + "optimisation/" + d));
  }
  std::printf("%-28s %6s %6s %6s %6s %6s %6s | %6s %6s | worst val\n", "variant", "armb", "backp",
              "bag", "frontp", "hand", "neck", "pixel", "samsg");
  for (int a = 1; a < argc; ++a) {
    const Variant v = Parse(argv[a]);
    StepDetector detector(v.settings);
    double worst = 0.0;
    std::printf("%-28s", argv[a][0] ? argv[a] : "(defaults)");
    for (std::size_t i = 0; i < walks.size(); ++i) {
      detector.Reset();
      const std::vector<apmap::Vec3Sample>& accel = walks[i].accel;
      for (std::size_t j = v.skip; j < accel.size(); j += v.decimate) {
        Eigen::Vector3d f = accel[j].value;
        const double m = f.norm();
        if (m > 0.0) f *= (9.81 + v.scale * (m - 9.81)) / m;
        detector.Update(accel[j].t_s, f);
      }
      const double e = 100.0 * static_cast<double>(detector.step_count() - walks[i].truth_steps) /
                       static_cast<double>(walks[i].truth_steps);
      std::printf(" %+6.1f%s", e, i == 5 ? " |" : "");
      if (i < 6) worst = std::max(worst, std::abs(e));
    }
    std::printf(" %5.1f\n", worst);
  }
  return 0;
}
