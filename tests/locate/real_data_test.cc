// Accuracy of the default method on the real BLE data sets with known beacon positions
// (docs/accuracy.md, "AP localisation"). The bounds are what the default achieves, plus a
// small margin, so that a regression fails; skipped where ../shared/data is absent.
#include <gtest/gtest.h>

#include <vector>

#include "apmap/formats/datasets/ble_datasets.h"
#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/ap_locator.h"
#include "test_data.h"

namespace apmap::locate {
namespace {

ApEvaluation LocateAndEvaluate(const formats::ConvertedDataSet& data, Method method) {
  LocateSettings s;
  s.method = method;
  const LocateSummary sum = LocateAccessPoints(data.measurements, s);
  std::vector<EstimatedAp> est;
  for (const auto& r : sum.aps)
    est.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
  std::vector<KnownAp> truth;
  for (const auto& t : data.truth) truth.push_back({t.bssid, t.x_m, t.y_m});
  return EvaluateAps(est, truth);
}

TEST(RealData, UjiLibraryZone) {
  APMAP_REQUIRE_SHARED_DATA("uji-ble/UJI_BLE_DB");
  const auto data = formats::ReadUjiBle(apmap::testing::SharedDataPath("uji-ble"), "lib");
  const ApEvaluation ev = LocateAndEvaluate(data, kDefaultMethod);
  EXPECT_EQ(ev.estimated, 24u);
  EXPECT_LT(ev.median_m, 1.40);           // achieved 1.32 m (strongest sample: 1.43 m)
  EXPECT_LT(ev.p90_m, 2.30);              // achieved 2.18 m
  EXPECT_GT(ev.inside95_fraction, 0.95);  // achieved 1.00 (24 of 24 regions)
  const ApEvaluation thesis = LocateAndEvaluate(data, Method::kThesis);
  EXPECT_GT(thesis.median_m, ev.median_m);
}

TEST(RealData, UjiGeotecZone) {
  APMAP_REQUIRE_SHARED_DATA("uji-ble/UJI_BLE_DB");
  const auto data = formats::ReadUjiBle(apmap::testing::SharedDataPath("uji-ble"), "geo");
  const ApEvaluation ev = LocateAndEvaluate(data, kDefaultMethod);
  EXPECT_EQ(ev.estimated, 22u);
  EXPECT_LT(ev.median_m, 0.65);           // achieved 0.58 m (strongest sample: 0.68 m)
  EXPECT_LT(ev.p90_m, 1.50);              // achieved 1.41 m
  EXPECT_GT(ev.inside95_fraction, 0.95);  // achieved 1.00 (22 of 22)
}

TEST(RealData, KolakowskiFlat) {
  APMAP_REQUIRE_SHARED_DATA("kolakowski-ble/anchors.csv");
  const auto data = formats::ReadKolakowskiBle(apmap::testing::SharedDataPath("kolakowski-ble"));
  const ApEvaluation ev = LocateAndEvaluate(data, kDefaultMethod);
  EXPECT_EQ(ev.estimated, 6u);
  EXPECT_LT(ev.median_m, 2.43);  // achieved 2.29 m (6 anchors; top-10 centroid 2.43 m)
}

}  // namespace
}  // namespace apmap::locate
