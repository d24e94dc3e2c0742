// Files written by `apmap allan` and `apmap simulate ins`: Allan-deviation curves and INS drift
// curves as CSV, and gnuplot scripts that plot them (log–log with fitted asymptotes, like
// thesis Figures 3.4/3.6; drift vs time like Figures 4.1/4.2/4.4).
//
// Allan CSV: `axis,statistic,tau_s,m,deviation,terms,simple_lo,simple_hi,edf,edf_lo,edf_hi`,
// one row per τ and axis, numbers in shortest round-trip form; deviations in SI units of the
// rate data (rad/s or m/s²). Drift CSV: `t_s,<label>_mean_m,<label>_rms_m,...`.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "apmap/imu/allan.h"
#include "apmap/imu/drift_experiment.h"
#include "apmap/imu/noise_readout.h"

namespace apmap::formats {

struct LabelledAllanCurve {
  std::string axis;  // "x", "y", "z"
  imu::AllanCurve curve;
  imu::NoiseReadout readout;
};

void WriteAllanCsv(std::ostream& out, const std::vector<LabelledAllanCurve>& curves);
void WriteAllanCsv(const std::filesystem::path& path,
                   const std::vector<LabelledAllanCurve>& curves);

struct LabelledDriftCurve {
  std::string label;  // e.g. "both_noisy", "perfect_gyro"
  imu::DriftCurve curve;
};

// All curves must share their time axis (same settings apart from the variant).
void WriteDriftCsv(std::ostream& out, const std::vector<LabelledDriftCurve>& curves);
void WriteDriftCsv(const std::filesystem::path& path,
                   const std::vector<LabelledDriftCurve>& curves);

// gnuplot script plotting csv_path (written by WriteAllanCsv) into image_path (.png with the
// pngcairo terminal, .svg with svg), one line per axis plus its −½ and +½ asymptotes
// (N/√τ and K·√(τ/3)) and the minimum. unit_label e.g. "rad/s".
void WriteAllanGnuplotScript(const std::filesystem::path& script_path,
                             const std::filesystem::path& csv_path,
                             const std::filesystem::path& image_path,
                             const std::vector<LabelledAllanCurve>& curves,
                             const std::string& unit_label);

void WriteDriftGnuplotScript(const std::filesystem::path& script_path,
                             const std::filesystem::path& csv_path,
                             const std::filesystem::path& image_path,
                             const std::vector<LabelledDriftCurve>& curves);

}  // namespace apmap::formats
