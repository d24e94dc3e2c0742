// apmap allan: Allan deviation of a still log with noise read-outs (issue 3; docs/imu.md).
// The input is read by formats/imu/imu_rate_input.h, the curves computed by imu/allan.h and read by
// imu/noise_readout.h, imu.yaml filled by formats/imu/imu_yaml_mapping.h; here: options and output.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apmap/formats/imu/imu_outputs.h"
#include "apmap/formats/imu/imu_rate_input.h"
#include "apmap/formats/imu/imu_yaml.h"
#include "apmap/formats/imu/imu_yaml_mapping.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/formats/text/text_fields.h"
#include "apmap/imu/allan.h"
#include "apmap/imu/noise_readout.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

formats::RateInput ReadInput(const AllanArgs& a) {
  formats::RateInputOptions options;
  options.sensor =
      a.sensor == "gyro" ? formats::RateSensor::kGyroscope : formats::RateSensor::kAccelerometer;
  if (a.axis != "all") options.axis = a.axis[0] - 'x';
  options.rate_hz = a.rate_hz;
  ProgressBar reading("reading " + a.input, 1.0);
  return formats::ReadRateInput(fs::path(a.input), options,
                                [&](double fraction) { reading.Update(fraction); });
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

void WriteFiles(const AllanArgs& a, const std::vector<formats::LabelledAllanCurve>& curves,
                double tau0_s, const std::string& unit) {
  if (!a.csv.empty()) formats::WriteAllanCsv(fs::path(a.csv), curves);
  if (!a.yaml.empty()) {
    formats::WriteImuYaml(fs::path(a.yaml),
                          formats::ImuYamlFromAllan(curves, a.sensor == "gyro", tau0_s));
  }
  if (a.plot.empty()) return;
  const fs::path image(a.plot);
  const fs::path data = fs::path(image).replace_extension(".csv");
  const fs::path script = fs::path(image).replace_extension(".gp");
  formats::WriteAllanCsv(data, curves);
  formats::WriteAllanGnuplotScript(script, data, image, curves, unit);
  // A missing or failing gnuplot is a warning, never an error.
  const formats::PlotResult result = formats::RunGnuplot(script, image);
  if (!result.written) std::cerr << "apmap: warning: " << result.message << "\n";
}

void PrintJson(const AllanArgs& a, const formats::RateInput& in, imu::AllanStatistic statistic,
               std::int64_t samples, const std::vector<formats::LabelledAllanCurve>& curves,
               const std::string& unit) {
  json doc;
  doc["input"] = a.input;
  doc["sensor"] = a.sensor;
  doc["unit"] = unit;
  doc["statistic"] = std::string(imu::ToString(statistic));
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
  cli::PrintJson(doc);
}

void PrintReadout(const imu::NoiseReadout& r, bool gyro, const std::string& u) {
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

void PrintTable(const AllanArgs& a, const formats::RateInput& in, std::int64_t samples,
                const std::vector<formats::LabelledAllanCurve>& curves, const std::string& unit) {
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
    PrintReadout(c.readout, a.sensor == "gyro", unit);
  }
}

void RunAllan(const AllanArgs& a) {
  imu::AllanOptions options;
  options.statistic = a.overlap ? imu::AllanStatistic::kOadev : imu::AllanStatistic::kAdev;
  if (!a.stat.empty() && !imu::ParseAllanStatistic(a.stat, options.statistic)) {
    throw CommandError("--stat: unknown statistic " + a.stat, 2);
  }
  options.alpha = a.alpha;
  RequireInputFile(a.input);
  const auto beside_plot = [&](const char* extension) {
    return a.plot.empty() ? std::string() : fs::path(a.plot).replace_extension(extension).string();
  };
  RefuseToOverwriteInputs(
      {.inputs = {a.input},
       .outputs = {a.csv, a.yaml, a.plot, beside_plot(".csv"), beside_plot(".gp")}});
  formats::RateInput in = ReadInput(a);
  const auto samples = static_cast<std::int64_t>(in.axes.at(0).size());
  const std::vector<std::int64_t> ms =
      ParseTaus(a.taus, options.statistic, samples, in.tau0_s, a.max_taus);
  if (ms.empty()) throw CommandError(a.input + ": log too short for any tau");
  RequireWithinBudget(static_cast<double>(samples) * static_cast<double>(ms.size()) *
                          static_cast<double>(in.axes.size()),
                      kMaxAllanWork, "allan: samples x taus x axes");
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
  const std::string unit = a.sensor == "gyro" ? "rad/s" : "m/s^2";
  WriteFiles(a, curves, in.tau0_s, unit);
  if (a.json) {
    PrintJson(a, in, options.statistic, samples, curves, unit);
  } else {
    PrintTable(a, in, samples, curves, unit);
  }
}

}  // namespace

void RegisterAllanCommand(CLI::App& app) {
  auto a = std::make_shared<AllanArgs>();
  CLI::App* allan = app.add_subcommand(
      "allan", "Allan deviation of a still log (thesis §3.2.1) with noise read-outs");
  allan
      ->add_option("input", a->input,
                   "phone log (MS ILC, IPIN, Oxford, native t_s,sensor,x,y,z CSV) or plain text, "
                   "one sample per line")
      ->required();
  allan->add_option("--sensor", a->sensor, "gyro (rad/s) or accel (m/s^2)")
      ->check(CLI::IsMember({"gyro", "accel"}));
  allan->add_option("--axis", a->axis, "x, y, z or all")
      ->check(CLI::IsMember({"x", "y", "z", "all"}));
  allan->add_option("--taus", a->taus,
                    "octave, decade, all (capped by --max-taus) or a list of seconds: 1,3,10");
  allan->add_option("--max-taus", a->max_taus, "cap on the number of taus for --taus all")
      ->check(InRange(2, 100000));
  allan->add_flag("--overlap", a->overlap, "overlapping Allan deviation (OADEV)");
  allan->add_option("--stat", a->stat,
                    "statistic instead: adev, oadev, mdev, tdev, hdev, ohdev, totdev");
  allan
      ->add_option("--rate", a->rate_hz,
                   "sampling rate (Hz): required for plain text; overrides a log's mean rate")
      ->check(InRange(1e-6, 1e6, "Hz"));
  allan
      ->add_option("--alpha", a->alpha,
                   "noise exponent for the OADEV EDF intervals (-2..2; default from the slope)")
      ->check(InRange(-2, 2));
  allan->add_option("--csv", a->csv, "write the curves as CSV");
  allan->add_option("--yaml", a->yaml, "write Kalibr-style imu.yaml");
  allan->add_option("--plot", a->plot, "write a log-log plot (.png or .svg; gnuplot)");
  allan->add_flag("--json", a->json, "print one JSON document");
  allan->callback([a] { RunAllan(*a); });
}

}  // namespace apmap::cli
