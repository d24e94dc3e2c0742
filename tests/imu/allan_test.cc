// Allan-type deviations against NIST SP 1065's NBS14 values (facts), the allantools/Stable32
// reference files and the generated IMU vectors of ../shared/data/allan (read in place), and
// exact properties (README checks 1–9).
#include "apmap/imu/allan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "apmap/imu/chi_squared.h"
#include "reference_data.h"
#include "test_data.h"

namespace apmap::imu {
namespace {

using testing::Nbs14TenPoint;
using testing::Nbs14ThousandPoint;

AllanPoint At(const std::vector<double>& rate, double tau0, AllanStatistic s, std::int64_t m) {
  AllanOptions options;
  options.statistic = s;
  const std::int64_t ms[] = {m};
  return ComputeDeviationOfRate(rate, tau0, ms, options).points.at(0);
}

// Largest relative error seen by ExpectRel since the last Report (APMAP_IMU_REPORT=1 prints it,
// for docs/accuracy.md).
double g_max_rel = 0.0;

void ExpectRel(double got, double want, double rel, const std::string& what) {
  EXPECT_NEAR(got, want, std::fabs(want) * rel) << what;
  if (want != 0.0) g_max_rel = std::max(g_max_rel, std::fabs(got - want) / std::fabs(want));
}

void Report(const std::string& what) {
  if (std::getenv("APMAP_IMU_REPORT") != nullptr) {
    std::printf("[report] %s: max relative error %.3g\n", what.c_str(), g_max_rel);
  }
  g_max_rel = 0.0;
}

TEST(AllanTest, Nbs14TenPoint) {
  // NIST SP 1065 Table 31 (README check 1), tolerance 1e-6 relative, term counts exact.
  const auto y = Nbs14TenPoint();
  struct Row {
    AllanStatistic s;
    double tau1, tau2;
    std::int64_t n1, n2;
  };
  const Row rows[] = {
      {AllanStatistic::kAdev, 91.22945, 115.8082, 8, 3},
      {AllanStatistic::kOadev, 91.22945, 85.95287, 8, 6},
      {AllanStatistic::kMdev, 91.22945, 74.78849, 8, 5},
      {AllanStatistic::kTdev, 52.67135, 86.35831, 8, 5},
      {AllanStatistic::kHdev, 70.80607, 116.7980, 7, 2},
      {AllanStatistic::kOhdev, 70.80607, 85.61487, 7, 4},
      {AllanStatistic::kTotdev, 91.22945, 93.90379, 8, 8},
  };
  for (const Row& row : rows) {
    const AllanPoint p1 = At(y, 1.0, row.s, 1);
    const AllanPoint p2 = At(y, 1.0, row.s, 2);
    const std::string name(ToString(row.s));
    ExpectRel(p1.deviation, row.tau1, 1e-6, name + " tau=1");
    ExpectRel(p2.deviation, row.tau2, 1e-6, name + " tau=2");
    EXPECT_EQ(p1.terms, row.n1) << name;
    EXPECT_EQ(p2.terms, row.n2) << name;
  }
}

TEST(AllanTest, Nbs14ThousandPoint) {
  // README check 2 (NIST SP 1065 Table 32), tolerance 1e-6.
  const auto y = Nbs14ThousandPoint();
  struct Row {
    AllanStatistic s;
    double v[3];
    std::int64_t n[3];
  };
  const Row rows[] = {
      {AllanStatistic::kAdev, {0.2922319, 0.09965736, 0.03897804}, {999, 99, 9}},
      {AllanStatistic::kOadev, {0.2922319, 0.09159953, 0.03241343}, {999, 981, 801}},
      {AllanStatistic::kMdev, {0.2922319, 0.06172376, 0.02170921}, {999, 972, 702}},
      {AllanStatistic::kTdev, {0.1687202, 0.3563623, 1.253382}, {999, 972, 702}},
      {AllanStatistic::kHdev, {0.2943883, 0.1052754, 0.03910860}, {998, 98, 8}},
      {AllanStatistic::kOhdev, {0.2943883, 0.09581083, 0.03237638}, {998, 971, 701}},
      {AllanStatistic::kTotdev, {0.2922319, 0.09134743, 0.03406530}, {999, 999, 999}},
  };
  const std::int64_t ms[] = {1, 10, 100};
  for (const Row& row : rows) {
    for (int k = 0; k < 3; ++k) {
      const AllanPoint p = At(y, 1.0, row.s, ms[k]);
      ExpectRel(p.deviation, row.v[k], 1e-6,
                std::string(ToString(row.s)) + " m=" + std::to_string(ms[k]));
      EXPECT_EQ(p.terms, row.n[k]) << ToString(row.s) << " m=" << ms[k];
    }
  }
}

TEST(AllanTest, ExactProperties) {
  // README check 9 on the NBS14 1000-point set.
  const auto y = Nbs14ThousandPoint();
  const AllanStatistic all[] = {
      AllanStatistic::kAdev, AllanStatistic::kOadev, AllanStatistic::kMdev,  AllanStatistic::kTdev,
      AllanStatistic::kHdev, AllanStatistic::kOhdev, AllanStatistic::kTotdev};
  std::vector<double> shifted = y, scaled = y, constant(y.size(), 3.25), ramp(y.size());
  for (double& v : shifted) v += 1234.5;
  for (double& v : scaled) v *= -7.5;
  const double a = 0.01;
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = a * static_cast<double>(i);
  for (AllanStatistic s : all) {
    for (std::int64_t m : {1, 7, 64}) {
      const double base = At(y, 1.0, s, m).deviation;
      EXPECT_NEAR(At(shifted, 1.0, s, m).deviation, base, base * 1e-9) << ToString(s);
      EXPECT_NEAR(At(scaled, 1.0, s, m).deviation, 7.5 * base, 7.5 * base * 1e-12);
      EXPECT_LT(At(constant, 1.0, s, m).deviation, 1e-12);
    }
  }
  // A ramp y = a·t: ADEV = OADEV = MDEV = a·τ/√2.
  for (AllanStatistic s : {AllanStatistic::kAdev, AllanStatistic::kOadev, AllanStatistic::kMdev}) {
    for (std::int64_t m : {1, 5, 100}) {
      const double want = a * static_cast<double>(m) / std::sqrt(2.0);
      EXPECT_NEAR(At(ramp, 1.0, s, m).deviation, want, want * 1e-9) << ToString(s);
    }
  }
  // Term counts for M rate samples.
  const std::int64_t big_m = 1000;
  for (std::int64_t m : {1, 3, 10, 33, 100}) {
    EXPECT_EQ(TermCount(AllanStatistic::kAdev, big_m, m), big_m / m - 1);
    EXPECT_EQ(TermCount(AllanStatistic::kOadev, big_m, m), big_m - 2 * m + 1);
    EXPECT_EQ(TermCount(AllanStatistic::kMdev, big_m, m), big_m - 3 * m + 2);
    EXPECT_EQ(TermCount(AllanStatistic::kHdev, big_m, m), big_m / m - 2);
    EXPECT_EQ(TermCount(AllanStatistic::kOhdev, big_m, m), big_m - 3 * m + 1);
  }
}

TEST(AllanTest, TauListsMatchAllantools) {
  // Octave/decade lists for 1000 samples as in generated/expected_devs.csv.
  auto oct = AveragingFactors(TauSpacing::kOctave, AllanStatistic::kOadev, 1000);
  EXPECT_EQ(oct, (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64, 128, 256}));
  oct = AveragingFactors(TauSpacing::kOctave, AllanStatistic::kHdev, 1000);
  EXPECT_EQ(oct.back(), 128);
  oct = AveragingFactors(TauSpacing::kOctave, AllanStatistic::kTotdev, 1000);
  EXPECT_EQ(oct.back(), 512);
  const auto dec = AveragingFactors(TauSpacing::kDecade, AllanStatistic::kTotdev, 1000);
  EXPECT_EQ(dec, (std::vector<std::int64_t>{1, 2, 4, 10, 20, 40, 100, 200, 400, 1000}));
  EXPECT_EQ(AveragingFactors(TauSpacing::kAll, AllanStatistic::kAdev, 1000).size(), 333u);
  EXPECT_EQ(AveragingFactors(TauSpacing::kAll, AllanStatistic::kOadev, 1000).size(), 499u);
  EXPECT_EQ(AveragingFactors(TauSpacing::kAll, AllanStatistic::kHdev, 1000).size(), 250u);
  const auto capped = AveragingFactors(TauSpacing::kAll, AllanStatistic::kOadev, 10'000'000, 200);
  EXPECT_LE(capped.size(), 200u);
  EXPECT_EQ(capped.front(), 1);
  EXPECT_GT(capped.back(), 4'000'000);
  const double taus[] = {1, 3, 10, 100, 3};
  EXPECT_EQ(AveragingFactorsForTaus(taus, 0.01),
            (std::vector<std::int64_t>{100, 300, 1000, 10000}));
  const double bad[] = {0.001};
  EXPECT_THROW(AveragingFactorsForTaus(bad, 0.01), std::invalid_argument);
}

TEST(AllanTest, InPlaceMatchesConstVersion) {
  auto y = Nbs14ThousandPoint();
  const std::int64_t ms[] = {1, 3, 10, 100};
  for (AllanStatistic s : {AllanStatistic::kOadev, AllanStatistic::kAdev, AllanStatistic::kMdev}) {
    AllanOptions options;
    options.statistic = s;
    const AllanCurve a = ComputeDeviationOfRate(y, 0.5, ms, options);
    const AllanCurve b = ComputeDeviationOfRateInPlace(std::vector<double>(y), 0.5, ms, options);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(a.points[k].deviation, b.points[k].deviation);
      EXPECT_EQ(a.points[k].terms, b.points[k].terms);
    }
  }
  std::vector<double> bad = {1.0, std::numeric_limits<double>::infinity(), 2.0, 3.0};
  const std::int64_t one[] = {1};
  EXPECT_THROW(ComputeDeviationOfRateInPlace(std::move(bad), 1.0, one, AllanOptions{}),
               std::invalid_argument);
}

TEST(AllanTest, RejectsBadInput) {
  const std::vector<double> y = {1, 2, 3, 4, 5};
  AllanOptions options;
  const std::int64_t too_long[] = {3};
  EXPECT_THROW(ComputeDeviationOfRate(y, 1.0, too_long, options), std::invalid_argument);
  const std::vector<double> nan = {1, std::nan(""), 3, 4};
  const std::int64_t one[] = {1};
  EXPECT_THROW(ComputeDeviationOfRate(nan, 1.0, one, options), std::invalid_argument);
  EXPECT_THROW(ComputeDeviationOfRate(y, 0.0, one, options), std::invalid_argument);
}

TEST(ChiSquaredTest, KnownQuantiles) {
  // Tables of the chi-squared distribution (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4).
  EXPECT_NEAR(ChiSquaredQuantile(0.95, 10), 18.307, 1e-3);
  EXPECT_NEAR(ChiSquaredQuantile(0.05, 10), 3.940, 1e-3);
  EXPECT_NEAR(ChiSquaredQuantile(0.5, 1), 0.454936, 1e-6);
  EXPECT_NEAR(ChiSquaredQuantile(0.99, 100), 135.807, 1e-3);
  EXPECT_NEAR(RegularisedGammaP(1.0, 2.0), 1.0 - std::exp(-2.0), 1e-14);
}

TEST(AllanTest, EdfIntervalsNearStable32) {
  // Stable32's 68.3 % intervals for OADEV of PHASE.DAT at alpha = 0 use Greenhall's EDF; the
  // SP 1065 Table 5 approximation used here must agree within 5 % on the interval bounds.
  APMAP_REQUIRE_SHARED_DATA("allan/allantools-ref/phasedat");
  const auto ref = testing::ReadStable32(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/phasedat/phase_dat_oadev_octave.txt"));
  const auto x = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/phasedat/PHASE.DAT"));
  AllanOptions options;
  options.alpha = 0;
  std::vector<std::int64_t> ms;
  for (const auto& row : ref.rows) ms.push_back(row.m);
  const AllanCurve curve = ComputeDeviation(x, 1.0, ms, options);
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const auto& p = curve.points[k];
    ExpectRel(p.edf_lo, ref.rows[k].min_sigma, 0.05, "min m=" + std::to_string(p.m));
    ExpectRel(p.edf_hi, ref.rows[k].max_sigma, 0.05, "max m=" + std::to_string(p.m));
    EXPECT_LT(p.edf_lo, p.deviation);
    EXPECT_GT(p.edf_hi, p.deviation);
  }
}

// --- allantools / Stable32 reference files (README checks 3-6) ------------------------------

bool StatisticFromSigmaType(const std::string& type, AllanStatistic& s) {
  static const std::map<std::string, AllanStatistic> kTypes = {
      {"Allan", AllanStatistic::kAdev},          {"Overlapping Allan", AllanStatistic::kOadev},
      {"Modified Allan", AllanStatistic::kMdev}, {"Time", AllanStatistic::kTdev},
      {"Hadamard", AllanStatistic::kHdev},       {"Overlapping Hadamard", AllanStatistic::kOhdev},
      {"Total", AllanStatistic::kTotdev}};
  const auto it = kTypes.find(type);
  if (it == kTypes.end()) return false;
  s = it->second;
  return true;
}

// Checks every supported result file in dir whose name matches filter against data.
int CheckResultFiles(const std::string& dir, const std::vector<double>& data, bool is_phase,
                     double tau0, double tolerance, const std::string& name_filter,
                     const std::string& exclude = "\x01") {
  int checked = 0;
  const auto path = ::apmap::testing::SharedDataPath(dir);
  const std::vector<double> phase = is_phase ? data : PhaseFromRate(data, tau0);
  for (const auto& entry : std::filesystem::directory_iterator(path)) {
    const std::string file = entry.path().filename().string();
    if (file.find(name_filter) == std::string::npos) continue;
    if (file.find(exclude) != std::string::npos) continue;
    if (entry.path().extension() != ".txt") continue;
    const auto ref = testing::ReadStable32(entry.path());
    AllanStatistic s;
    if (ref.rows.empty() || !StatisticFromSigmaType(ref.sigma_type, s)) continue;
    if (file.find("alpha0") != std::string::npos && s != AllanStatistic::kTotdev) continue;
    AllanOptions options;
    options.statistic = s;
    std::vector<std::int64_t> ms;
    for (const auto& row : ref.rows) ms.push_back(row.m);
    const AllanCurve curve = ComputeDeviation(phase, tau0, ms, options);
    for (std::size_t k = 0; k < ms.size(); ++k) {
      ExpectRel(curve.points[k].deviation, ref.rows[k].sigma, tolerance,
                file + " AF=" + std::to_string(ms[k]));
      EXPECT_EQ(curve.points[k].terms, ref.rows[k].terms) << file << " AF=" << ms[k];
    }
    Report(dir + "/" + file);
    ++checked;
  }
  return checked;
}

TEST(AllanReferenceTest, PhaseDat) {
  APMAP_REQUIRE_SHARED_DATA("allan/allantools-ref/phasedat");
  const auto x = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/phasedat/PHASE.DAT"));
  ASSERT_EQ(x.size(), 1001u);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/phasedat", x, true, 1.0, 5e-5, "phase_dat_"),
            14);
}

TEST(AllanReferenceTest, PinkFrequency) {
  APMAP_REQUIRE_SHARED_DATA("allan/allantools-ref/pink_frequency");
  const auto y = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/pink_frequency/pink_frequency.txt"));
  ASSERT_EQ(y.size(), 10000u);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/pink_frequency", y, false, 42.0, 5e-5, ""), 8);
}

TEST(AllanReferenceTest, Ocxo) {
  APMAP_REQUIRE_SHARED_DATA("allan/allantools-ref/ocxo");
  auto y = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/ocxo/ocxo_frequency.txt"));
  for (double& v : y) v = (v - 1e7) / 1e7;
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/ocxo", y, false, 1.0, 5e-5, "_alltau"), 7);
  // Stable32 was fed f/f0 ratios for the octave files and lost digits (README): 2e-3. Its
  // octave TOTDEV on those ratios differs by up to 1.2 % at AF ≥ 256, while the same statistic
  // on fractional data (stable32_totdev_alltau.txt) agrees to 5e-5 above, so the octave TOTDEV
  // file is checked at 2e-2.
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/ocxo", y, false, 1.0, 2e-3, "_octave", "totdev"),
            6);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/ocxo", y, false, 1.0, 2e-2, "totdev_octave"), 1);
}

TEST(AllanReferenceTest, LongLogs) {
  APMAP_REQUIRE_SHARED_DATA("allan/allantools-ref/Cs5071A");
  const auto tic = testing::ReadNumberColumn(::apmap::testing::SharedDataPath(
      "allan/allantools-ref/Keysight53230A_ti_noise_floor/tic_phase.txt"));
  EXPECT_EQ(tic.size(), 55688u);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/Keysight53230A_ti_noise_floor", tic, true, 1.0,
                             5e-5, "tic_"),
            7);
  const auto gps = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/gps/gps_1pps_phase_data.txt.gz"));
  EXPECT_EQ(gps.size(), 241218u);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/gps", gps, true, 1.0, 5e-5, "stable32_"), 7);
  const auto cs = testing::ReadNumberColumn(
      ::apmap::testing::SharedDataPath("allan/allantools-ref/Cs5071A/5071A_phase.txt.gz"));
  EXPECT_EQ(cs.size(), 556990u);
  EXPECT_EQ(CheckResultFiles("allan/allantools-ref/Cs5071A", cs, true, 1.0, 5e-5, "dev_"), 14);
}

// --- generated IMU vectors and full NBS14 curves (README checks 2 and 7) ---------------------

TEST(AllanReferenceTest, ExpectedDevsCsv) {
  APMAP_REQUIRE_SHARED_DATA("allan/generated/expected_devs.csv");
  std::map<std::string, std::vector<double>> data;
  data["nbs14_1000"] = Nbs14ThousandPoint();
  data["gyro_z_100Hz"] =
      testing::ReadF64le(::apmap::testing::SharedDataPath("allan/generated/gyro_z_100Hz.f64le"));
  data["accel_z_100Hz"] =
      testing::ReadF64le(::apmap::testing::SharedDataPath("allan/generated/accel_z_100Hz.f64le"));
  ASSERT_EQ(data["gyro_z_100Hz"].size(), 360000u);
  // Group rows by (dataset, stat, kind) and compute each group in one call.
  struct Group {
    std::vector<std::int64_t> ms;
    std::vector<std::int64_t> n;
    std::vector<double> dev;
  };
  std::map<std::string, Group> groups;
  std::ifstream in(::apmap::testing::SharedDataPath("allan/generated/expected_devs.csv"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string dataset, stat, kind, m, tau, n, dev;
    std::getline(ss, dataset, ',');
    std::getline(ss, stat, ',');
    std::getline(ss, kind, ',');
    std::getline(ss, m, ',');
    std::getline(ss, tau, ',');
    std::getline(ss, n, ',');
    std::getline(ss, dev, ',');
    Group& g = groups[dataset + "," + stat + "," + kind];
    g.ms.push_back(std::stoll(m));
    g.n.push_back(std::stoll(n));
    g.dev.push_back(std::stod(dev));
  }
  std::size_t rows = 0;
  for (const auto& [key, g] : groups) {
    const std::string dataset = key.substr(0, key.find(','));
    const std::string stat =
        key.substr(dataset.size() + 1, key.find(',', dataset.size() + 1) - dataset.size() - 1);
    AllanOptions options;
    ASSERT_TRUE(ParseAllanStatistic(stat, options.statistic)) << stat;
    const double tau0 = dataset == "nbs14_1000" ? 1.0 : 0.01;
    const double tolerance = dataset == "nbs14_1000" ? 1e-12 : 1e-9;
    const AllanCurve curve = ComputeDeviationOfRate(data[dataset], tau0, g.ms, options);
    for (std::size_t k = 0; k < g.ms.size(); ++k) {
      ExpectRel(curve.points[k].deviation, g.dev[k], tolerance,
                key + " m=" + std::to_string(g.ms[k]));
      EXPECT_EQ(curve.points[k].terms, g.n[k]) << key << " m=" << g.ms[k];
      ++rows;
    }
    Report("expected_devs.csv " + key);
    // The library's own octave/decade lists reproduce allantools' choice of τ.
    if (key.ends_with(",octave") || key.ends_with(",decade")) {
      const auto spacing = key.ends_with(",octave") ? TauSpacing::kOctave : TauSpacing::kDecade;
      EXPECT_EQ(AveragingFactors(spacing, options.statistic,
                                 static_cast<std::int64_t>(data[dataset].size())),
                g.ms)
          << key;
    }
  }
  EXPECT_EQ(rows, 2727u);
}

TEST(AllanReferenceTest, ImuSpotValuesFromRegeneratedVectors) {
  // README check 7 spot values (facts), on vectors regenerated from the portable spec, so this
  // runs without ../shared. Tolerance 1e-9: FMA contraction may change the last bits.
  auto make = [](std::uint64_t seed, double n_density, double k_density, double b0) {
    testing::ReadmeGenerator rng(seed);
    const double dt = 0.01;
    const double sigma_wn = n_density / std::sqrt(dt), sigma_rw = k_density * std::sqrt(dt);
    std::vector<double> y(360000);
    double b = b0;
    for (double& v : y) {
      const double g1 = rng.Gauss();
      const double g2 = rng.Gauss();
      v = b + sigma_wn * g1;
      b = b + sigma_rw * g2;
    }
    return y;
  };
  testing::ReadmeGenerator check(0x1234);
  EXPECT_EQ(check.Next(), 6873671191729682568ULL);
  const auto gyro = make(0x1036, 1e-3, 2e-5, 0.0);
  EXPECT_NEAR(gyro[0], -0.006868802624556105, 1e-15);
  const auto accel = make(0x2003, 2e-3, 3e-5, 9.80665);
  const AllanPoint g = At(gyro, 0.01, AllanStatistic::kOadev, 100);
  EXPECT_EQ(g.terms, 359801);
  ExpectRel(g.deviation, 0.0010061916795189615, 1e-9, "gyro oadev 1 s");
  const AllanPoint a = At(accel, 0.01, AllanStatistic::kAdev, 100);
  EXPECT_EQ(a.terms, 3599);
  ExpectRel(a.deviation, 0.0020074930593881215, 1e-9, "accel adev 1 s");
}

}  // namespace
}  // namespace apmap::imu
