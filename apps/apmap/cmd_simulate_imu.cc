// apmap simulate imu | ins: a simulated phone IMU log, and the Monte Carlo strapdown INS drift
// of a still phone (issue 3; thesis §4.2; docs/imu.md). The work is in imu/imu_log_simulation.h,
// imu/drift_experiment.h and formats/imu/imu_yaml_mapping.h; here: options, budgets and output.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/formats/imu/imu_outputs.h"
#include "apmap/formats/imu/imu_yaml.h"
#include "apmap/formats/imu/imu_yaml_mapping.h"
#include "apmap/formats/logs/native_csv.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/imu/drift_curve_at.h"
#include "apmap/imu/drift_experiment.h"
#include "apmap/imu/imu_log_simulation.h"
#include "apmap/imu/scenario.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A missing or failing gnuplot is a warning, never an error.
void RunGnuplot(const fs::path& script, const fs::path& image) {
  const formats::PlotResult result = formats::RunGnuplot(script, image);
  if (!result.written) std::cerr << "apmap: warning: " << result.message << "\n";
}

struct SimImuArgs {
  std::string params, scenario = "walk", out;
  double duration_s = 60.0, rate_hz = 100.0, jitter_s = 0.0, drop = 0.0, rotation_dps = 36.0;
  std::uint64_t seed = 1;
  bool json = false;
};

void RunSimulateImu(const SimImuArgs& a) {
  RequireWithinBudget(a.duration_s * a.rate_hz, kMaxSimulatedImuSamples,
                      "simulate imu: duration x rate (samples)");
  imu::ImuErrorModel errors;
  if (!a.params.empty()) RequireInputFile(a.params);
  RefuseToOverwriteInputs({.inputs = {a.params}, .outputs = {a.out}});
  if (!a.params.empty())
    errors = formats::ErrorModelFromImuYaml(formats::ReadImuYaml(fs::path(a.params)), a.rate_hz);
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
  if (!a.params.empty()) RequireInputFile(a.params);
  RefuseToOverwriteInputs(
      {.inputs = {a.params},
       .outputs = {a.out, a.plot,
                   a.plot.empty() ? "" : fs::path(a.plot).replace_extension(".gp").string()}});
  imu::DriftExperimentSettings base;
  base.runs = a.runs;
  base.duration_s = a.duration_s;
  base.rate_hz = a.rate_hz;
  base.seed = a.seed;
  base.noise_scale = a.scale;
  base.errors = a.params.empty() ? imu::ThesisTable41Errors(a.deg_as_rad)
                                 : formats::ErrorModelFromImuYaml(
                                       formats::ReadImuYaml(fs::path(a.params)), a.rate_hz);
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
  RequireWithinBudget(static_cast<double>(variants.size()) * a.runs * a.duration_s * a.rate_hz,
                      kMaxInsSteps, "simulate ins: variants x runs x duration x rate (steps)");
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
  if (a.json) {
    json doc{{"out", a.out}, {"runs", a.runs}, {"duration_s", a.duration_s}};
    for (const auto& c : curves) {
      doc["variants"][c.label] = {
          {"mean_drift_at_end_m", c.curve.mean_drift_m.back()},
          {"mean_drift_at_half_m", imu::MeanDriftAt(c.curve, 0.5 * a.duration_s)}};
    }
    PrintJson(doc);
    return;
  }
  std::cout << fmt::format("{} runs, {:.0f} s at {} Hz, noise scale {}; wrote {}\n", a.runs,
                           a.duration_s, a.rate_hz, a.scale, a.out);
  for (const auto& c : curves) {
    std::cout << fmt::format(
        "  {:<28} mean drift {:>10.3f} m at {:.0f} s, {:>10.3f} m at {:.0f} s\n", c.label,
        imu::MeanDriftAt(c.curve, 0.5 * a.duration_s), 0.5 * a.duration_s,
        c.curve.mean_drift_m.back(), a.duration_s);
  }
}

}  // namespace

void RegisterSimulateImuCommands(CLI::App& simulate) {
  // simulate imu
  auto sim = std::make_shared<SimImuArgs>();
  CLI::App* imu_cmd = simulate.add_subcommand("imu", "simulate a phone IMU log (native CSV)");
  imu_cmd->add_option("--params", sim->params, "imu.yaml noise parameters (default: noise-free)");
  imu_cmd->add_option("--scenario", sim->scenario, "still, rotation or walk")
      ->check(CLI::IsMember({"still", "rotation", "walk"}));
  imu_cmd->add_option("--duration", sim->duration_s, "seconds")->check(InRange(0.01, 1e6, "s"));
  imu_cmd->add_option("--rate", sim->rate_hz, "mean sampling rate (Hz)")
      ->check(InRange(1.0, 1e5, "Hz"));
  imu_cmd->add_option("--jitter", sim->jitter_s, "std of each sampling interval (s)")
      ->check(InRange(0.0, 1.0, "s"));
  imu_cmd->add_option("--drop", sim->drop, "probability of a dropped event")
      ->check(InRange(0.0, 0.9));
  imu_cmd
      ->add_option("--rotation-dps", sim->rotation_dps, "z rate of the rotation scenario (deg/s)")
      ->check(InRange(-5000.0, 5000.0, "deg/s"));
  imu_cmd->add_option("--seed", sim->seed, "random seed");
  imu_cmd->add_option("--out,-o", sim->out, "output native sensor CSV")->required();
  imu_cmd->add_flag("--json", sim->json, "print one JSON document");
  imu_cmd->callback([sim] { RunSimulateImu(*sim); });

  // simulate ins
  auto ins = std::make_shared<SimInsArgs>();
  CLI::App* ins_cmd = simulate.add_subcommand(
      "ins", "Monte Carlo strapdown INS drift of a still phone (thesis §4.2, Fig. 4.1)");
  ins_cmd->add_option("--runs", ins->runs, "Monte Carlo runs")->check(InRange(1, 100000));
  ins_cmd->add_option("--duration", ins->duration_s, "seconds")->check(InRange(0.1, 1e5, "s"));
  ins_cmd->add_option("--rate", ins->rate_hz, "sampling rate (Hz)")->check(InRange(1.0, 1e4, "Hz"));
  ins_cmd->add_option("--params", ins->params, "imu.yaml (default: thesis Table 4.1 sigmas)");
  ins_cmd->add_flag("--deg-as-rad", ins->deg_as_rad,
                    "use Table 4.1's deg/s gyro sigmas as rad/s (what Fig. 4.1 implies)");
  ins_cmd->add_flag("--perfect-gyro", ins->perfect_gyro, "noise-free gyroscope");
  ins_cmd->add_flag("--perfect-accel", ins->perfect_accel, "noise-free accelerometer");
  ins_cmd->add_flag("--compare", ins->compare, "both noisy, perfect gyro and perfect accel");
  ins_cmd->add_option("--scale", ins->scale, "scale all noise (Fig. 4.2: 0.0005)")
      ->check(InRange(0.0, 1e6));
  ins_cmd->add_flag("--zupt", ins->zupt, "zero-velocity updates every --zupt-period (Fig. 4.4)");
  ins_cmd->add_flag("--orientation-fix", ins->orientation_fix, "with --zupt: also reset attitude");
  ins_cmd->add_option("--zupt-period", ins->zupt_period_s, "seconds")
      ->check(InRange(0.01, 1e5, "s"));
  ins_cmd->add_option("--seed", ins->seed, "random seed");
  ins_cmd->add_option("--out,-o", ins->out, "drift vs time CSV");
  ins_cmd->add_option("--plot", ins->plot, "drift plot (.png or .svg; gnuplot)");
  ins_cmd->add_flag("--json", ins->json, "print one JSON document");
  ins_cmd->callback([ins] { RunSimulateIns(*ins); });
}

}  // namespace apmap::cli
