// apmap allan | calibrate idle|rotation | simulate imu|ins (issue 3; docs/imu.md).
// Thin: argument parsing and printing; the work is in apmap::imu and apmap::formats.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/formats/file_io.h"
#include "apmap/formats/imu_outputs.h"
#include "apmap/formats/imu_text.h"
#include "apmap/formats/imu_yaml.h"
#include "apmap/formats/log_reader.h"
#include "apmap/formats/native_csv.h"
#include "apmap/formats/parse_error.h"
#include "apmap/formats/plot.h"
#include "apmap/formats/text_fields.h"
#include "apmap/imu/allan.h"
#include "apmap/imu/calibration.h"
#include "apmap/imu/drift_experiment.h"
#include "apmap/imu/imu_log_simulation.h"
#include "apmap/imu/noise_readout.h"
#include "apmap/imu/sampling.h"
#include "apmap/imu/scenario.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- input ---------------------------------------------------------------------------------

// The format of a phone log (formats/log_reader.h) from its first non-blank line; nullopt for
// anything else (e.g. the plain one-sample-per-line text).
std::optional<formats::LogFormat> DetectFormat(const std::string& path) {
  std::ifstream probe = formats::OpenForReading(path);
  std::string line;
  bool first = true;
  while (std::getline(probe, line)) {
    if (first && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    first = false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (formats::Trim(line).empty()) continue;
    return formats::DetectLogFormat(line);
  }
  return std::nullopt;
}

// One input: per-axis rate series plus the sampling period used.
struct RateInput {
  std::vector<std::vector<double>> axes;  // 1 (plain text) or 3 (x, y, z)
  std::vector<std::string> axis_names;
  double tau0_s = 0.0;
  imu::SamplingStats sampling;
  bool from_log = false;
  std::string sensor;  // "gyro" or "accel"
};

RateInput ReadRateInput(const std::string& path, const std::string& sensor, double rate_hz,
                        const std::string& axis) {
  RateInput in;
  in.sensor = sensor;
  if (DetectFormat(path).has_value()) {
    const formats::SensorLog log = formats::ReadSensorLog(fs::path(path));
    const std::vector<Vec3Sample>& samples = sensor == "gyro" ? log.gyro : log.accel;
    for (const auto& [what, count] : log.report.skipped) {
      if (what.starts_with("out-of-order") || what.starts_with("duplicate-time")) {
        if (what.ends_with(sensor)) {
          throw CommandError(
              fmt::format("{}: time goes backwards or repeats in the {} stream "
                          "({} samples: {})",
                          path, sensor, count, what));
        }
      }
    }
    if (samples.size() < 3) {
      throw CommandError(
          fmt::format("{}: only {} {} samples (need at least 3)", path, samples.size(), sensor));
    }
    std::vector<double> t(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) t[k] = samples[k].t_s;
    in.sampling = imu::ComputeSamplingStats(t);
    if (!in.sampling.usable) throw CommandError(path + ": timestamps do not increase");
    // Event-based samples are treated as uniform at the mean period (thesis §4.2.1).
    in.tau0_s = in.sampling.mean_period_s;
    if (rate_hz > 0.0) in.tau0_s = 1.0 / rate_hz;
    in.from_log = true;
    for (int a = 0; a < 3; ++a) {
      const std::string name(1, "xyz"[a]);
      if (axis != "all" && axis != name) continue;
      std::vector<double> y(samples.size());
      for (std::size_t k = 0; k < samples.size(); ++k) y[k] = samples[k].value[a];
      in.axes.push_back(std::move(y));
      in.axis_names.push_back(name);
    }
    return in;
  }
  if (!(rate_hz > 0.0)) {
    throw CommandError(path +
                       ": not a phone log (MS ILC, IPIN, Oxford or native t_s,sensor,x,y,z CSV); "
                       "for a plain text file of one sample per line give --rate HZ");
  }
  {
    ProgressBar reading("reading " + path, 1.0);
    in.axes.push_back(
        formats::ReadRateText(fs::path(path), [&](double fraction) { reading.Update(fraction); }));
    reading.Finish();
  }
  in.axis_names.push_back(axis == "all" ? "x" : axis);
  in.tau0_s = 1.0 / rate_hz;
  in.sampling.samples = in.axes[0].size();
  in.sampling.mean_period_s = in.tau0_s;
  in.sampling.mean_rate_hz = rate_hz;
  in.sampling.duration_s = in.tau0_s * static_cast<double>(in.axes[0].size());
  in.sampling.usable = true;
  if (in.axes[0].size() < 3) {
    throw CommandError(
        fmt::format("{}: only {} samples (need at least 3)", path, in.axes[0].size()));
  }
  return in;
}

std::vector<std::int64_t> ParseTaus(const std::string& spec, imu::AllanStatistic stat,
                                    std::int64_t samples, double tau0_s, std::size_t max_all) {
  if (spec == "octave") return imu::AveragingFactors(imu::TauSpacing::kOctave, stat, samples);
  if (spec == "decade") return imu::AveragingFactors(imu::TauSpacing::kDecade, stat, samples);
  if (spec == "all") return imu::AveragingFactors(imu::TauSpacing::kAll, stat, samples, max_all);
  std::vector<std::string_view> fields;
  formats::SplitFields(spec, ',', fields);
  std::vector<double> taus;
  for (std::string_view f : fields) {
    double tau = 0.0;
    if (!formats::ParseDouble(formats::Trim(f), tau)) {
      throw CommandError("--taus: expected octave, decade, all or comma-separated seconds, got \"" +
                             std::string(f) + "\"",
                         2);
    }
    taus.push_back(tau);
  }
  try {
    return imu::AveragingFactorsForTaus(taus, tau0_s);
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("--taus: ") + e.what(), 2);
  }
}

// A missing or failing gnuplot is a warning, never an error.
void RunGnuplot(const fs::path& script, const fs::path& image) {
  const formats::PlotResult result = formats::RunGnuplot(script, image);
  if (!result.written) std::cerr << "apmap: warning: " << result.message << "\n";
}

json PointJson(const imu::AllanPoint& p) {
  return {{"tau_s", p.tau_s},
          {"m", p.m},
          {"deviation", p.deviation},
          {"terms", p.terms},
          {"simple_lo", p.simple_lo},
          {"simple_hi", p.simple_hi},
          {"edf", p.edf},
          {"edf_lo", p.edf_lo},
          {"edf_hi", p.edf_hi}};
}

json ReadoutJson(const imu::NoiseReadout& r) {
  auto line = [](const imu::LineFit& f) {
    return json{{"value", f.value},
                {"tau_lo_s", f.tau_lo_s},
                {"tau_hi_s", f.tau_hi_s},
                {"points", f.points},
                {"usable", f.usable}};
  };
  return {{"random_walk", line(r.random_walk)},
          {"value_at_1s", std::isnan(r.value_at_1s) ? json(nullptr) : json(r.value_at_1s)},
          {"minimum", r.min_deviation},
          {"tau_at_minimum_s", r.tau_at_min_s},
          {"bias_instability_ieee", r.bias_instability},
          {"rate_random_walk", line(r.rate_random_walk)},
          {"wls_noise_density", r.wls_white},
          {"wls_rate_random_walk", r.wls_rate_random_walk},
          {"wls_usable", r.wls_usable}};
}

// ---- allan ---------------------------------------------------------------------------------

struct AllanArgs {
  std::string input;
  std::string sensor = "gyro";
  std::string axis = "all";
  std::string taus = "octave";
  std::string stat;
  bool overlap = false;
  double rate_hz = 0.0;
  std::size_t max_taus = 1000;
  int alpha = imu::AllanOptions::kAutoAlpha;
  bool json = false;
  std::string csv, yaml, plot;
};

void RunAllan(const AllanArgs& a) {
  imu::AllanOptions options;
  options.statistic = a.overlap ? imu::AllanStatistic::kOadev : imu::AllanStatistic::kAdev;
  if (!a.stat.empty() && !imu::ParseAllanStatistic(a.stat, options.statistic)) {
    throw CommandError("--stat: unknown statistic " + a.stat, 2);
  }
  options.alpha = a.alpha;
  RateInput in = ReadRateInput(a.input, a.sensor, a.rate_hz, a.axis);
  const auto samples = static_cast<std::int64_t>(in.axes.at(0).size());
  const std::vector<std::int64_t> ms =
      ParseTaus(a.taus, options.statistic, samples, in.tau0_s, a.max_taus);
  if (ms.empty()) throw CommandError(a.input + ": log too short for any tau");
  std::vector<formats::LabelledAllanCurve> curves;
  ProgressBar progress("allan", static_cast<double>(in.axes.size()));
  for (std::size_t k = 0; k < in.axes.size(); ++k) {
    formats::LabelledAllanCurve c;
    c.axis = in.axis_names[k];
    try {
      c.curve = imu::ComputeDeviationOfRateInPlace(std::move(in.axes[k]), in.tau0_s, ms, options);
    } catch (const std::invalid_argument& e) {
      throw CommandError(a.input + ": " + e.what());
    }
    c.readout = imu::ReadNoise(c.curve);
    curves.push_back(std::move(c));
    progress.Update(static_cast<double>(k + 1));
  }
  progress.Finish();
  const bool gyro = a.sensor == "gyro";
  const std::string unit = gyro ? "rad/s" : "m/s^2";
  if (!a.csv.empty()) formats::WriteAllanCsv(fs::path(a.csv), curves);
  if (!a.yaml.empty()) {
    formats::ImuYaml yaml;
    yaml.update_rate_hz = 1.0 / in.tau0_s;
    formats::ImuSensorNoise& n = gyro ? yaml.gyro : yaml.accel;
    n.present = true;
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const int axis = curves[k].axis[0] - 'x';
      const imu::NoiseReadout& r = curves[k].readout;
      n.noise_density[axis] = r.random_walk.usable ? r.random_walk.value : r.wls_white;
      n.random_walk[axis] =
          r.rate_random_walk.usable ? r.rate_random_walk.value : r.wls_rate_random_walk;
      n.bias_instability[axis] = r.bias_instability;
      n.allan_minimum[axis] = r.min_deviation;
      n.tau_at_minimum_s[axis] = r.tau_at_min_s;
    }
    formats::WriteImuYaml(fs::path(a.yaml), yaml);
  }
  if (!a.plot.empty()) {
    const fs::path image(a.plot);
    const fs::path data = fs::path(image).replace_extension(".csv");
    const fs::path script = fs::path(image).replace_extension(".gp");
    formats::WriteAllanCsv(data, curves);
    formats::WriteAllanGnuplotScript(script, data, image, curves, unit);
    RunGnuplot(script, image);
  }
  if (a.json) {
    json doc;
    doc["input"] = a.input;
    doc["sensor"] = a.sensor;
    doc["unit"] = unit;
    doc["statistic"] = std::string(imu::ToString(options.statistic));
    doc["tau0_s"] = in.tau0_s;
    doc["samples"] = samples;
    doc["sampling"] = {{"mean_rate_hz", in.sampling.mean_rate_hz},
                       {"mean_period_s", in.sampling.mean_period_s},
                       {"jitter_s", in.sampling.jitter_s},
                       {"gaps", in.sampling.gaps},
                       {"duration_s", in.sampling.duration_s},
                       {"timing", in.from_log ? "event timestamps treated as uniform at the "
                                                "mean period"
                                              : "uniform at --rate"}};
    for (const auto& c : curves) {
      json points = json::array();
      for (const auto& p : c.curve.points) points.push_back(PointJson(p));
      doc["axes"][c.axis] = {{"points", points}, {"readout", ReadoutJson(c.readout)}};
    }
    PrintJson(doc);
    return;
  }
  std::cout << fmt::format("{}: {} {} samples, tau0 = {:.6g} s", a.input, samples, a.sensor,
                           in.tau0_s);
  if (in.from_log) {
    std::cout << fmt::format(
        " (mean rate {:.4g} Hz, jitter {:.3g} s, {} gaps; event times "
        "treated as uniform at the mean period)",
        in.sampling.mean_rate_hz, in.sampling.jitter_s, in.sampling.gaps);
  }
  std::cout << "\n";
  for (const auto& c : curves) {
    std::cout << fmt::format("\naxis {}  {} ({})\n{:>12} {:>10} {:>14} {:>10} {:>14} {:>14}\n",
                             c.axis, imu::ToString(c.curve.statistic), unit, "tau_s", "m",
                             "deviation", "terms", "lo(68%)", "hi(68%)");
    for (const auto& p : c.curve.points) {
      const double lo = p.edf > 0.0 ? p.edf_lo : p.simple_lo;
      const double hi = p.edf > 0.0 ? p.edf_hi : p.simple_hi;
      std::cout << fmt::format("{:>12.6g} {:>10} {:>14.6g} {:>10} {:>14.6g} {:>14.6g}\n", p.tau_s,
                               p.m, p.deviation, p.terms, lo, hi);
    }
    const imu::NoiseReadout& r = c.readout;
    const std::string u = gyro ? "rad/s" : "m/s^2";
    if (r.random_walk.usable) {
      std::cout << fmt::format(
          "  random walk ({}) N = {:.6g} {}/sqrt(Hz)  [-1/2 line, tau {:.3g}"
          "-{:.3g} s, {} points]\n",
          gyro ? "ARW" : "VRW", r.random_walk.value, u, r.random_walk.tau_lo_s,
          r.random_walk.tau_hi_s, r.random_walk.points);
    } else {
      std::cout << "  random walk: no tau <= 1 s in the curve\n";
    }
    if (!std::isnan(r.value_at_1s)) {
      std::cout << fmt::format("  curve at tau = 1 s: {:.6g} {}  [thesis Tables 3.4/3.6]\n",
                               r.value_at_1s, u);
    }
    std::cout << fmt::format(
        "  bias instability: minimum {:.6g} {} at tau = {:.4g} s (thesis); "
        "IEEE minimum/0.664 = {:.6g} {}\n",
        r.min_deviation, u, r.tau_at_min_s, r.bias_instability, u);
    if (r.rate_random_walk.usable) {
      std::cout << fmt::format(
          "  rate random walk K = {:.6g} {}/s/sqrt(Hz)  [+1/2 line, tau "
          "{:.3g}-{:.3g} s, {} points]\n",
          r.rate_random_walk.value, u, r.rate_random_walk.tau_lo_s, r.rate_random_walk.tau_hi_s,
          r.rate_random_walk.points);
    } else {
      std::cout << "  rate random walk: no tau >= 4 x tau_min in the curve\n";
    }
    if (r.wls_usable) {
      std::cout << fmt::format(
          "  weighted fit sigma^2 = N^2/tau + K^2 tau/3 (all tau): N = "
          "{:.6g}, K = {:.6g}\n",
          r.wls_white, r.wls_rate_random_walk);
    }
  }
}

// ---- calibrate -----------------------------------------------------------------------------

formats::SensorLog ReadLog(const std::string& path) {
  return formats::ReadSensorLog(fs::path(path));
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void RunCalibrateIdle(const std::vector<std::string>& logs, double g, bool as_json) {
  json doc = json::array();
  for (const std::string& path : logs) {
    const formats::SensorLog log = ReadLog(path);
    json entry{{"log", path}};
    if (!as_json) std::cout << path << "\n";
    for (const std::string sensor : {"accel", "gyro"}) {
      const auto& samples = sensor == "accel" ? log.accel : log.gyro;
      if (samples.size() < 2) continue;
      const imu::IdleStatistics s = imu::ComputeIdleStatistics(samples, g);
      json j{{"samples", s.samples},
             {"duration_s", s.duration_s},
             {"mean", Vec(s.mean)},
             {"std", Vec(s.std)}};
      if (sensor == "accel") {
        j["gravity_axis"] = std::string(1, "xyz"[s.gravity_axis]);
        j["scale_factor"] = s.gravity_scale;
      } else {
        j["bias_rad_s"] = Vec(s.mean);
      }
      entry[sensor] = j;
      if (!as_json) {
        const double rate = s.duration_s > 0 ? double(s.samples - 1) / s.duration_s : 0.0;
        std::cout << fmt::format("  {}: {} samples, {:.1f} s ({:.1f} Hz mean)\n", sensor, s.samples,
                                 s.duration_s, rate);
        const std::string u = sensor == "accel" ? "m/s^2" : "deg/s";
        const double k = sensor == "accel" ? 1.0 : RadToDeg(1.0);
        for (int a = 0; a < 3; ++a) {
          std::cout << fmt::format("    {} mean {:>10.4f} {}  std {:.4f}\n", "xyz"[a],
                                   s.mean[a] * k, u, s.std[a] * k);
        }
        if (sensor == "accel") {
          std::cout << fmt::format(
              "    axis {} along gravity: scale factor K = |mean|/g = {:.4f} "
              "(g = {} m/s^2)\n",
              "xyz"[s.gravity_axis], s.gravity_scale, g);
        } else {
          std::cout << "    constant bias = mean (thesis Table 3.5)\n";
        }
      }
    }
    if (!entry.contains("accel") && !entry.contains("gyro")) {
      throw CommandError(path + ": no accelerometer or gyroscope samples");
    }
    doc.push_back(entry);
  }
  if (as_json) PrintJson(doc);
}

void RunCalibrateRotation(const std::string& path, double angle_deg, double still_s, bool as_json) {
  if (!(angle_deg > 0.0)) throw CommandError("--angle must be positive", 2);
  const formats::SensorLog log = ReadLog(path);
  if (log.gyro.size() < 2) throw CommandError(path + ": fewer than 2 gyroscope samples");
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  if (still_s > 0.0) {
    std::vector<Vec3Sample> still;
    for (const auto& s : log.gyro) {
      if (s.t_s - log.gyro.front().t_s <= still_s) still.push_back(s);
    }
    if (still.size() < 2) throw CommandError(path + ": no samples in the --still-s window");
    bias = imu::ComputeIdleStatistics(still, kStandardGravity).mean;
  }
  const imu::RotationCalibration r = imu::CalibrateRotation(log.gyro, bias, DegToRad(angle_deg));
  if (as_json) {
    PrintJson({{"log", path},
               {"axis", std::string(1, "xyz"[r.axis])},
               {"bias_rad_s", Vec(bias)},
               {"net_angle_deg", Vec(r.net_angle_rad * RadToDeg(1.0))},
               {"absolute_angle_deg", Vec(r.absolute_angle_rad * RadToDeg(1.0))},
               {"commanded_deg", angle_deg},
               {"scale_factor", r.scale_factor}});
    return;
  }
  std::cout << fmt::format("{}: rotation about {} (bias removed: {:.4f} {:.4f} {:.4f} deg/s)\n",
                           path, "xyz"[r.axis], RadToDeg(bias.x()), RadToDeg(bias.y()),
                           RadToDeg(bias.z()));
  for (int a = 0; a < 3; ++a) {
    std::cout << fmt::format("  {} net {:>10.1f} deg  absolute {:>10.1f} deg\n", "xyz"[a],
                             RadToDeg(r.net_angle_rad[a]), RadToDeg(r.absolute_angle_rad[a]));
  }
  std::cout << fmt::format("  scale factor K = {:.1f} / {:.1f} = {:.4f}\n",
                           RadToDeg(r.absolute_angle_rad[r.axis]), angle_deg, r.scale_factor);
}

// ---- simulate ------------------------------------------------------------------------------

// Error model from imu.yaml densities at rate_hz (per-sample σ = N·√rate, step = K/√rate).
imu::ImuErrorModel ErrorsFromYaml(const formats::ImuYaml& yaml, double rate_hz) {
  imu::ImuErrorModel m;
  const double dt = 1.0 / rate_hz;
  for (std::size_t a = 0; a < 3; ++a) {
    const int i = static_cast<int>(a);
    m.gyro.axis[a].white_sigma = imu::WhiteSigmaFromRandomWalk(yaml.gyro.noise_density[i], dt);
    m.gyro.axis[a].bias_step_sigma =
        imu::BiasStepSigmaFromRateRandomWalk(yaml.gyro.random_walk[i], dt);
    m.accel.axis[a].white_sigma = imu::WhiteSigmaFromRandomWalk(yaml.accel.noise_density[i], dt);
    m.accel.axis[a].bias_step_sigma =
        imu::BiasStepSigmaFromRateRandomWalk(yaml.accel.random_walk[i], dt);
  }
  return m;
}

struct SimImuArgs {
  std::string params, scenario = "walk", out;
  double duration_s = 60.0, rate_hz = 100.0, jitter_s = 0.0, drop = 0.0, rotation_dps = 36.0;
  std::uint64_t seed = 1;
  bool json = false;
};

void RunSimulateImu(const SimImuArgs& a) {
  imu::ImuErrorModel errors;
  if (!a.params.empty())
    errors = ErrorsFromYaml(formats::ReadImuYaml(fs::path(a.params)), a.rate_hz);
  std::unique_ptr<imu::Scenario> scenario;
  try {
    if (a.scenario == "still") {
      scenario = imu::MakeStillScenario(a.duration_s, Quaternion::Identity());
    } else if (a.scenario == "rotation") {
      scenario = imu::MakeConstantRotationScenario(a.duration_s, Quaternion::Identity(),
                                                   Vector3(0, 0, DegToRad(a.rotation_dps)));
    } else if (a.scenario == "walk") {
      imu::WalkSettings w;
      w.duration_s = a.duration_s;
      scenario = imu::MakeWalkScenario(w);
    } else {
      throw CommandError("--scenario: expected still, rotation or walk", 2);
    }
    imu::SamplingModel sampling{a.rate_hz, a.jitter_s, a.drop};
    const imu::SimulatedImuLog sim = imu::SimulateImuLog(*scenario, errors, sampling, a.seed);
    formats::SensorLog log;
    log.source = a.out;
    log.accel = sim.accel;
    log.gyro = sim.gyro;
    formats::WriteNativeCsv(fs::path(a.out), log);
    if (a.json) {
      PrintJson({{"out", a.out},
                 {"scenario", a.scenario},
                 {"samples", sim.gyro.size()},
                 {"duration_s", a.duration_s},
                 {"rate_hz", a.rate_hz},
                 {"seed", a.seed},
                 {"steps", sim.step_times_s.size()}});
    } else {
      std::cout << fmt::format(
          "wrote {}: {} accel + {} gyro samples, {} scenario, {:.1f} s at "
          "{} Hz (jitter {} s), seed {}{}\n",
          a.out, sim.accel.size(), sim.gyro.size(), a.scenario, a.duration_s, a.rate_hz, a.jitter_s,
          a.seed,
          sim.step_times_s.empty() ? "" : fmt::format(", {} true steps", sim.step_times_s.size()));
    }
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what(), 2);
  }
}

struct SimInsArgs {
  std::string params, out = "ins_drift.csv", plot;
  int runs = 100;
  double duration_s = 30.0, rate_hz = 100.0, scale = 1.0, zupt_period_s = 1.0;
  bool perfect_gyro = false, perfect_accel = false, zupt = false, orientation_fix = false;
  bool compare = false, deg_as_rad = false, json = false;
  std::uint64_t seed = 1;
};

void RunSimulateIns(const SimInsArgs& a) {
  imu::DriftExperimentSettings base;
  base.runs = a.runs;
  base.duration_s = a.duration_s;
  base.rate_hz = a.rate_hz;
  base.seed = a.seed;
  base.noise_scale = a.scale;
  base.errors = a.params.empty()
                    ? imu::ThesisTable41Errors(a.deg_as_rad)
                    : ErrorsFromYaml(formats::ReadImuYaml(fs::path(a.params)), a.rate_hz);
  std::vector<std::pair<std::string, imu::DriftExperimentSettings>> variants;
  if (a.compare) {
    variants.push_back({"both_noisy", base});
    auto g = base;
    g.perfect_gyro = true;
    variants.push_back({"perfect_gyro", g});
    auto acc = base;
    acc.perfect_accel = true;
    variants.push_back({"perfect_accel", acc});
  } else {
    auto v = base;
    v.perfect_gyro = a.perfect_gyro;
    v.perfect_accel = a.perfect_accel;
    if (a.zupt) {
      v.zupt_period_s = a.zupt_period_s;
      v.orientation_fix = a.orientation_fix;
    }
    std::string label = a.perfect_gyro    ? "perfect_gyro"
                        : a.perfect_accel ? "perfect_accel"
                                          : "both_noisy";
    if (a.zupt) label += a.orientation_fix ? "_zupt_orientation" : "_zupt";
    variants.push_back({label, v});
  }
  std::vector<formats::LabelledDriftCurve> curves;
  ProgressBar progress("simulate ins", static_cast<double>(variants.size()) * a.runs);
  try {
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const double done = static_cast<double>(k) * a.runs;
      curves.push_back({variants[k].first,
                        imu::RunDriftExperiment(variants[k].second,
                                                [&](int runs) { progress.Update(done + runs); })});
    }
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what(), 2);
  }
  progress.Finish();
  formats::WriteDriftCsv(fs::path(a.out), curves);
  if (!a.plot.empty()) {
    const fs::path script = fs::path(a.plot).replace_extension(".gp");
    formats::WriteDriftGnuplotScript(script, fs::path(a.out), fs::path(a.plot), curves);
    RunGnuplot(script, fs::path(a.plot));
  }
  auto at = [](const imu::DriftCurve& c, double t) {
    for (std::size_t k = 0; k < c.t_s.size(); ++k) {
      if (c.t_s[k] >= t - 1e-9) return c.mean_drift_m[k];
    }
    return c.mean_drift_m.empty() ? 0.0 : c.mean_drift_m.back();
  };
  if (a.json) {
    json doc{{"out", a.out}, {"runs", a.runs}, {"duration_s", a.duration_s}};
    for (const auto& c : curves) {
      doc["variants"][c.label] = {{"mean_drift_at_end_m", c.curve.mean_drift_m.back()},
                                  {"mean_drift_at_half_m", at(c.curve, 0.5 * a.duration_s)}};
    }
    PrintJson(doc);
    return;
  }
  std::cout << fmt::format("{} runs, {:.0f} s at {} Hz, noise scale {}; wrote {}\n", a.runs,
                           a.duration_s, a.rate_hz, a.scale, a.out);
  for (const auto& c : curves) {
    std::cout << fmt::format(
        "  {:<28} mean drift {:>10.3f} m at {:.0f} s, {:>10.3f} m at {:.0f} s\n", c.label,
        at(c.curve, 0.5 * a.duration_s), 0.5 * a.duration_s, c.curve.mean_drift_m.back(),
        a.duration_s);
  }
}

}  // namespace

void RegisterImuCommands(CLI::App& app, CLI::App& simulate) {
  // allan
  auto allan_args = std::make_shared<AllanArgs>();
  CLI::App* allan = app.add_subcommand(
      "allan", "Allan deviation of a still log (thesis §3.2.1) with noise read-outs");
  allan
      ->add_option("input", allan_args->input,
                   "phone log (MS ILC, IPIN, Oxford, native t_s,sensor,x,y,z CSV) or plain text, "
                   "one sample per line")
      ->required();
  allan->add_option("--sensor", allan_args->sensor, "gyro (rad/s) or accel (m/s^2)")
      ->check(CLI::IsMember({"gyro", "accel"}));
  allan->add_option("--axis", allan_args->axis, "x, y, z or all")
      ->check(CLI::IsMember({"x", "y", "z", "all"}));
  allan->add_option("--taus", allan_args->taus,
                    "octave, decade, all (capped by --max-taus) or a list of seconds: 1,3,10");
  allan->add_option("--max-taus", allan_args->max_taus, "cap on the number of taus for --taus all")
      ->check(CLI::Range(2, 100000));
  allan->add_flag("--overlap", allan_args->overlap, "overlapping Allan deviation (OADEV)");
  allan->add_option("--stat", allan_args->stat,
                    "statistic instead: adev, oadev, mdev, tdev, hdev, ohdev, totdev");
  allan
      ->add_option("--rate", allan_args->rate_hz,
                   "sampling rate (Hz): required for plain text; overrides a log's mean rate")
      ->check(CLI::PositiveNumber);
  allan
      ->add_option("--alpha", allan_args->alpha,
                   "noise exponent for the OADEV EDF intervals (-2..2; default from the slope)")
      ->check(CLI::Range(-2, 2));
  allan->add_option("--csv", allan_args->csv, "write the curves as CSV");
  allan->add_option("--yaml", allan_args->yaml, "write Kalibr-style imu.yaml");
  allan->add_option("--plot", allan_args->plot, "write a log-log plot (.png or .svg; gnuplot)");
  allan->add_flag("--json", allan_args->json, "print one JSON document");
  allan->callback([allan_args] { RunAllan(*allan_args); });

  // calibrate
  CLI::App* calibrate = app.add_subcommand("calibrate", "Static IMU calibration (thesis §3.2)");
  calibrate->require_subcommand(1);
  auto idle_logs = std::make_shared<std::vector<std::string>>();
  auto idle_g = std::make_shared<double>(9.81);
  auto idle_json = std::make_shared<bool>(false);
  CLI::App* idle = calibrate->add_subcommand(
      "idle", "per-axis mean/std of still logs, accelerometer scale factor, gyroscope bias");
  idle->add_option("logs", *idle_logs, "phone logs (any format of `apmap track`)")->required();
  idle->add_option("--g", *idle_g, "gravity (m/s^2) for K = mean/g (thesis: 9.81)")
      ->check(CLI::PositiveNumber);
  idle->add_flag("--json", *idle_json, "print one JSON document");
  idle->callback([=] { RunCalibrateIdle(*idle_logs, *idle_g, *idle_json); });

  struct RotationArgs {
    std::string log;
    double angle_deg = 0.0, still_s = 0.0;
    bool json = false;
  };
  auto rot = std::make_shared<RotationArgs>();
  CLI::App* rotation = calibrate->add_subcommand(
      "rotation", "gyroscope scale factor: accumulated angle / commanded angle (§3.2.3)");
  rotation->add_option("log", rot->log, "phone log of the rotation test")->required();
  rotation->add_option("--angle", rot->angle_deg, "total commanded rotation (deg)")->required();
  rotation
      ->add_option("--still-s", rot->still_s,
                   "take the gyroscope bias from the first S seconds (still)")
      ->check(CLI::NonNegativeNumber);
  rotation->add_flag("--json", rot->json, "print one JSON document");
  rotation->callback(
      [rot] { RunCalibrateRotation(rot->log, rot->angle_deg, rot->still_s, rot->json); });

  // simulate imu
  auto sim = std::make_shared<SimImuArgs>();
  CLI::App* imu_cmd = simulate.add_subcommand("imu", "simulate a phone IMU log (native CSV)");
  imu_cmd->add_option("--params", sim->params, "imu.yaml noise parameters (default: noise-free)");
  imu_cmd->add_option("--scenario", sim->scenario, "still, rotation or walk")
      ->check(CLI::IsMember({"still", "rotation", "walk"}));
  imu_cmd->add_option("--duration", sim->duration_s, "seconds")->check(CLI::Range(0.01, 1e6));
  imu_cmd->add_option("--rate", sim->rate_hz, "mean sampling rate (Hz)")
      ->check(CLI::Range(1.0, 1e5));
  imu_cmd->add_option("--jitter", sim->jitter_s, "std of each sampling interval (s)")
      ->check(CLI::NonNegativeNumber);
  imu_cmd->add_option("--drop", sim->drop, "probability of a dropped event")
      ->check(CLI::Range(0.0, 0.9));
  imu_cmd->add_option("--rotation-dps", sim->rotation_dps, "z rate of the rotation scenario");
  imu_cmd->add_option("--seed", sim->seed, "random seed");
  imu_cmd->add_option("--out,-o", sim->out, "output native sensor CSV")->required();
  imu_cmd->add_flag("--json", sim->json, "print one JSON document");
  imu_cmd->callback([sim] { RunSimulateImu(*sim); });

  // simulate ins
  auto ins = std::make_shared<SimInsArgs>();
  CLI::App* ins_cmd = simulate.add_subcommand(
      "ins", "Monte Carlo strapdown INS drift of a still phone (thesis §4.2, Fig. 4.1)");
  ins_cmd->add_option("--runs", ins->runs, "Monte Carlo runs")->check(CLI::Range(1, 100000));
  ins_cmd->add_option("--duration", ins->duration_s, "seconds")->check(CLI::Range(0.1, 1e5));
  ins_cmd->add_option("--rate", ins->rate_hz, "sampling rate (Hz)")->check(CLI::Range(1.0, 1e4));
  ins_cmd->add_option("--params", ins->params, "imu.yaml (default: thesis Table 4.1 sigmas)");
  ins_cmd->add_flag("--deg-as-rad", ins->deg_as_rad,
                    "use Table 4.1's deg/s gyro sigmas as rad/s (what Fig. 4.1 implies)");
  ins_cmd->add_flag("--perfect-gyro", ins->perfect_gyro, "noise-free gyroscope");
  ins_cmd->add_flag("--perfect-accel", ins->perfect_accel, "noise-free accelerometer");
  ins_cmd->add_flag("--compare", ins->compare, "both noisy, perfect gyro and perfect accel");
  ins_cmd->add_option("--scale", ins->scale, "scale all noise (Fig. 4.2: 0.0005)")
      ->check(CLI::NonNegativeNumber);
  ins_cmd->add_flag("--zupt", ins->zupt, "zero-velocity updates every --zupt-period (Fig. 4.4)");
  ins_cmd->add_flag("--orientation-fix", ins->orientation_fix, "with --zupt: also reset attitude");
  ins_cmd->add_option("--zupt-period", ins->zupt_period_s, "seconds")->check(CLI::PositiveNumber);
  ins_cmd->add_option("--seed", ins->seed, "random seed");
  ins_cmd->add_option("--out,-o", ins->out, "drift vs time CSV");
  ins_cmd->add_option("--plot", ins->plot, "drift plot (.png or .svg; gnuplot)");
  ins_cmd->add_flag("--json", ins->json, "print one JSON document");
  ins_cmd->callback([ins] { RunSimulateIns(*ins); });
}

}  // namespace apmap::cli
