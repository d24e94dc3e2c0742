#include "apmap/nav/dead_reckoning.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "apmap/core/units.h"
#include "apmap/nav/error_model.h"
#include "apmap/nav/step_length.h"

namespace apmap::nav {
namespace {

TEST(DeadReckoning, ThesisUpdateEquation) {
  DeadReckoning dr(Eigen::Vector2d(50.0, 50.0));
  dr.Step(0.0, 0.9);  // north
  EXPECT_NEAR(dr.position_m().x(), 50.0, 1e-12);
  EXPECT_NEAR(dr.position_m().y(), 50.9, 1e-12);
  dr.Step(0.5 * kPi, 0.9);  // counter-clockwise from north = west
  EXPECT_NEAR(dr.position_m().x(), 49.1, 1e-12);
  EXPECT_NEAR(dr.position_m().y(), 50.9, 1e-12);
  EXPECT_EQ(dr.steps(), 2);
  EXPECT_NEAR(dr.path_length_m(), 1.8, 1e-12);
  EXPECT_NEAR(dr.distance_from_start_m(), std::hypot(0.9, 0.9), 1e-12);
  dr.Step(std::nan(""), 0.9);
  EXPECT_EQ(dr.steps(), 2);
}

TEST(StepLength, ConstantAndWeinberg) {
  StepEvent e;
  e.magnitude_max_mps2 = 12.0;
  e.magnitude_min_mps2 = 8.0;
  EXPECT_DOUBLE_EQ(StepLengthModel(StepLengthSettings::Thesis()).LengthM(e), 0.9);
  EXPECT_DOUBLE_EQ(StepLengthModel().LengthM(e), 0.7);
  StepLengthSettings s;
  s.model = StepLengthSettings::Model::kWeinberg;
  s.weinberg_k = 0.5;
  EXPECT_NEAR(StepLengthModel(s).LengthM(e), 0.5 * std::sqrt(2.0), 1e-12);  // 4^¼ = √2
  e.magnitude_max_mps2 = 8.0;
  EXPECT_DOUBLE_EQ(StepLengthModel(s).LengthM(e), s.min_m);
  e.magnitude_max_mps2 = 1e6;
  EXPECT_DOUBLE_EQ(StepLengthModel(s).LengthM(e), s.max_m);
  s.constant_m = 0.0;
  EXPECT_THROW(StepLengthModel{s}, std::invalid_argument);
}

TEST(ErrorModel, ThesisCoefficientsAndClamp) {
  const ErrorModel m = ErrorModel::Thesis();
  EXPECT_DOUBLE_EQ(m.ErrorM(0.0, 0.0), 0.0);  // −0.2398 clamped
  EXPECT_NEAR(m.ErrorM(120.0, 30.0), -0.2398 + 0.0152 * 120.0 + 0.1081 * 30.0, 1e-12);
  ErrorModel bad;
  bad.k2 = std::nan("");
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::nav
