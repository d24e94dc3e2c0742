// Step counts on the real Oxford walks (../shared/data/oxford-steps; skipped when absent).
// The expected counts are what this implementation achieves (docs/accuracy.md, "## Step
// detection"); a change of more than one step on any walk fails, so does any walk beyond
// ±1 % with the defaults. Set APMAP_STEP_REPORT=1 to print the table for the docs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "apmap/nav/step_detector.h"
#include "oxford_walks.h"
#include "test_data.h"

namespace apmap::nav {
namespace {

struct Expected {
  const char* file;
  long truth;
  long defaults;  // our count with StepDetectorSettings{}
  long thesis;    // our count with StepDetectorSettings::Thesis()
};

long CountSteps(const StepDetectorSettings& settings, const std::vector<Vec3Sample>& accel) {
  StepDetector detector(settings);
  for (const Vec3Sample& s : accel) detector.Update(s.t_s, s.value);
  return static_cast<long>(detector.step_count());
}

double ErrorPercent(long count, long truth) {
  return 100.0 * static_cast<double>(count - truth) / static_cast<double>(truth);
}

bool Report() { return std::getenv("APMAP_STEP_REPORT") != nullptr; }

TEST(StepDetectorOxford, ValidationWalksOfUser1) {
  APMAP_REQUIRE_SHARED_DATA("oxford-steps/validation");
  const Expected walks[] = {
      {"user1_armband_1506423438471.csv", 335, 335, 335},
      {"user1_backpocket_1506422470497.csv", 343, 344, 346},
      {"user1_bag_1506423095164.csv", 346, 345, 350},
      {"user1_frontpocket_1506422223341.csv", 327, 325, 325},
      {"user1_hand_1506421989895.csv", 326, 327, 328},
      {"user1_neckpouch_1506422851785.csv", 346, 346, 347},
  };
  for (const Expected& w : walks) {
    const testing::OxfordWalk walk = testing::ReadOxfordValidationWalk(
        apmap::testing::SharedDataPath("oxford-steps/validation") / w.file);
    ASSERT_EQ(walk.truth_steps, w.truth) << w.file;
    const long ours = CountSteps(StepDetectorSettings{}, walk.accel);
    const long thesis = CountSteps(StepDetectorSettings::Thesis(), walk.accel);
    if (Report()) {
      std::printf("| %s | %ld | %ld | %+.1f %% | %ld | %+.1f %% | %ld | %+.1f %% |\n", w.file,
                  walk.truth_steps, ours, ErrorPercent(ours, walk.truth_steps), thesis,
                  ErrorPercent(thesis, walk.truth_steps), walk.authors_steps,
                  ErrorPercent(walk.authors_steps, walk.truth_steps));
    }
    EXPECT_LE(std::abs(ErrorPercent(ours, walk.truth_steps)), 1.0) << w.file;
    EXPECT_LE(std::abs(ours - w.defaults), 1) << w.file << " defaults: " << ours;
    EXPECT_LE(std::abs(thesis - w.thesis), 1) << w.file << " thesis: " << thesis;
  }
}

TEST(StepDetectorOxford, OptimisationWalksOfOtherUsersAndPhones) {
  APMAP_REQUIRE_SHARED_DATA("oxford-steps/optimisation");
  // truth: foot-pad rising edges (SOURCE.md); Samsung's notes.txt hand count is 271.
  const Expected walks[] = {
      {"Pixel_Jamie_Hard_InHand_1", 292, 292, 292},
      {"Samsung_Carmelo_Hard_FrontPocket_1", 277, 271, 276},
  };
  for (const Expected& w : walks) {
    const testing::OxfordWalk walk = testing::ReadOxfordOptimisationWalk(
        apmap::testing::SharedDataPath("oxford-steps/optimisation") / w.file);
    ASSERT_EQ(walk.truth_steps, w.truth) << w.file;
    const long ours = CountSteps(StepDetectorSettings{}, walk.accel);
    const long thesis = CountSteps(StepDetectorSettings::Thesis(), walk.accel);
    if (Report()) {
      std::printf("| %s | %ld | %ld | %+.1f %% | %ld | %+.1f %% |\n", w.file, walk.truth_steps,
                  ours, ErrorPercent(ours, walk.truth_steps), thesis,
                  ErrorPercent(thesis, walk.truth_steps));
    }
    EXPECT_LE(std::abs(ours - w.defaults), 1) << w.file << " defaults: " << ours;
    EXPECT_LE(std::abs(thesis - w.thesis), 1) << w.file << " thesis: " << thesis;
  }
}

}  // namespace
}  // namespace apmap::nav
