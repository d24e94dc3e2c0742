#include "apmap/formats/logs/oxford_steps.h"

#include <cstdint>
#include <vector>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

constexpr std::size_t kFields = 7;

// "user1_hand_1506421989895.csv" -> "1506421989895" (the first '_'-separated part of the stem
// that is 13 digits); empty when there is none.
std::string StartTimeFromName(const std::string& name) {
  const std::string stem = std::filesystem::path(name).stem().string();
  std::vector<std::string_view> parts;
  SplitFields(stem, '_', parts);
  for (const std::string_view part : parts) {
    if (part.size() == 13 && part.find_first_not_of("0123456789") == std::string_view::npos) {
      return std::string(part);
    }
  }
  return {};
}

}  // namespace

SensorLog ReadOxfordSteps(std::istream& in, const std::string& name) {
  SensorLog log;
  log.source = name;
  log.format = LogFormat::kOxfordSteps;
  LineReader reader(in, name);
  std::string_view line;
  std::vector<std::string_view> fields;
  bool has_t0 = false;
  std::int64_t t0_ns = 0;
  std::int64_t hw_steps = 0;
  StepCountTruth last_row;  // the newest row's counts, appended at the end if not yet recorded
  bool last_row_recorded = true;

  const auto count = [&](std::size_t index, const char* what) {
    std::int64_t value = 0;
    if (!ParseInt64(fields[index], value) || value < 0) {
      reader.Fail(std::string(what) +
                  ": not a step count (integer >= 0): " + QuoteForMessage(fields[index]));
    }
    return value;
  };
  const auto number = [&](std::size_t index, const char* what) {
    double value = 0.0;
    if (!ParseDouble(fields[index], value)) {
      reader.Fail(std::string(what) + ": not a finite number: " + QuoteForMessage(fields[index]));
    }
    return value;
  };

  while (reader.Next(line)) {
    if (Trim(line).empty()) {
      log.report.Skip("blank line");
      continue;
    }
    SplitFields(line, ',', fields);
    if (fields.size() != kFields) {
      reader.Fail(
          "expected 7 fields (t_ns, ax, ay, az, steps_algo, steps_groundtruth, "
          "steps_hw_counter), found " +
          std::to_string(fields.size()));
    }
    std::int64_t t_ns = 0;
    if (!ParseInt64(fields[0], t_ns)) {
      reader.Fail("t_ns: not an integer time in ns: " + QuoteForMessage(fields[0]));
    }
    Vec3Sample sample;
    sample.value = {number(1, "ax"), number(2, "ay"), number(3, "az")};
    StepCountTruth steps;
    steps.steps_reference_algorithm = static_cast<long>(count(4, "steps_algo"));
    steps.steps_ground_truth = static_cast<long>(count(5, "steps_groundtruth"));
    hw_steps = count(6, "steps_hw_counter");
    if (!has_t0) {
      has_t0 = true;
      t0_ns = t_ns;
    }
    // Differences of int64 nanoseconds are exact; only then convert to seconds.
    double elapsed_ns = 0.0;
    if (!ExactTickDifference(t_ns, t0_ns, elapsed_ns)) {
      reader.Fail("t_ns: more than 104 days from the first row");
    }
    sample.t_s = elapsed_ns * 1e-9;
    steps.t_s = sample.t_s;

    if (sample.value.isZero()) {
      log.report.Skip("all-zero accel (sensor not started)");
    } else if (detail::AppendInTimeOrder(log.accel, sample, "accel", log.report, name,
                                         reader.line_number())) {
      ++log.report.records;
    }

    if (!log.step_truth.empty()) {
      const StepCountTruth& previous = log.step_truth.back();
      if (steps.steps_ground_truth < previous.steps_ground_truth ||
          steps.steps_reference_algorithm < previous.steps_reference_algorithm) {
        log.report.Skip("decreasing step count");
        continue;
      }
      if (steps.steps_ground_truth == previous.steps_ground_truth &&
          steps.steps_reference_algorithm == previous.steps_reference_algorithm) {
        if (steps.t_s > previous.t_s) {
          last_row = steps;
          last_row_recorded = false;
        }
        continue;
      }
    }
    if (detail::AppendInTimeOrder(log.step_truth, steps, "steps", log.report, name,
                                  reader.line_number())) {
      last_row_recorded = true;
    }
  }
  if (!last_row_recorded && !log.step_truth.empty() && last_row.t_s > log.step_truth.back().t_s) {
    log.step_truth.push_back(last_row);
  }
  log.report.lines = reader.line_number();
  if (reader.line_number() == 0) throw ParseError(name, 0, "empty file");
  log.metadata["steps_hw_counter_final"] = std::to_string(hw_steps);
  if (const std::string start = StartTimeFromName(name); !start.empty()) {
    log.metadata["file_start_unix_ms"] = start;
  }
  detail::RequireSamples(log);
  return log;
}

SensorLog ReadOxfordSteps(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadOxfordSteps(in, path.string());
}

}  // namespace apmap::formats
