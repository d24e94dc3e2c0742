#include "apmap/formats/imu/imu_yaml.h"

#include <fmt/format.h>

#include "apmap/formats/text/file_io.h"
#include "apmap/formats/text/parse_error.h"
#include "apmap/formats/text/text_fields.h"

namespace apmap::formats {
namespace {

std::string Xyz(const Eigen::Vector3d& v) {
  return fmt::format("[{:.10g}, {:.10g}, {:.10g}]", v.x(), v.y(), v.z());
}

void WriteSensor(std::ostream& out, const std::string& sensor, const ImuSensorNoise& n,
                 const std::string& density_unit, const std::string& walk_unit,
                 const std::string& rate_unit) {
  out << fmt::format("{}_noise_density: {:.10g}  # [ {} ] white noise N, largest axis\n", sensor,
                     n.noise_density.maxCoeff(), density_unit);
  out << fmt::format("{}_random_walk: {:.10g}  # [ {} ] bias random walk K, largest axis\n", sensor,
                     n.random_walk.maxCoeff(), walk_unit);
  out << fmt::format("apmap_{}_noise_density_xyz: {}  # [ {} ]\n", sensor, Xyz(n.noise_density),
                     density_unit);
  out << fmt::format("apmap_{}_random_walk_xyz: {}  # [ {} ]\n", sensor, Xyz(n.random_walk),
                     walk_unit);
  out << fmt::format("apmap_{}_bias_instability_xyz: {}  # [ {} ] IEEE: Allan minimum / 0.664\n",
                     sensor, Xyz(n.bias_instability), rate_unit);
  out << fmt::format("apmap_{}_allan_minimum_xyz: {}  # [ {} ] raw minimum (thesis §3.2.1)\n",
                     sensor, Xyz(n.allan_minimum), rate_unit);
  out << fmt::format("apmap_{}_tau_at_minimum_s_xyz: {}  # [ s ]\n", sensor,
                     Xyz(n.tau_at_minimum_s));
}

bool ParseVector(std::string_view text, Eigen::Vector3d& v) {
  text = Trim(text);
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return false;
  std::vector<std::string_view> fields;
  SplitFields(text.substr(1, text.size() - 2), ',', fields);
  if (fields.size() != 3) return false;
  for (int k = 0; k < 3; ++k) {
    if (!ParseDouble(Trim(fields[static_cast<std::size_t>(k)]), v[k])) return false;
  }
  return true;
}

}  // namespace

void WriteImuYaml(std::ostream& out, const ImuYaml& yaml) {
  out << "# IMU noise parameters written by apmap allan (Kalibr imu.yaml keys + apmap_* keys).\n"
         "# Continuous-time densities: per-sample white sigma = noise_density * "
         "sqrt(update_rate),\n"
         "# per-sample bias step = random_walk / sqrt(update_rate). See docs/imu.md.\n";
  out << "rostopic: " << yaml.rostopic << "\n";
  out << fmt::format("update_rate: {:.10g}  # [ Hz ]\n", yaml.update_rate_hz);
  if (yaml.accel.present) {
    WriteSensor(out, "accelerometer", yaml.accel, "m / s^2 / sqrt(Hz)", "m / s^3 / sqrt(Hz)",
                "m / s^2");
  }
  if (yaml.gyro.present) {
    WriteSensor(out, "gyroscope", yaml.gyro, "rad / s / sqrt(Hz)", "rad / s^2 / sqrt(Hz)",
                "rad / s");
  }
}

void WriteImuYaml(const std::filesystem::path& path, const ImuYaml& yaml) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteImuYaml(out, yaml); });
}

ImuYaml ParseImuYaml(std::istream& in, const std::string& name) {
  ImuYaml yaml;
  LineReader reader(in, name);
  std::string_view line;
  std::map<std::string, Eigen::Vector3d> values;
  while (reader.Next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty() || line == "---" || line == "%YAML") continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) reader.Fail("expected \"key: value\"");
    const std::string key(Trim(line.substr(0, colon)));
    const std::string_view value = Trim(line.substr(colon + 1));
    if (key == "rostopic") {
      yaml.rostopic = std::string(value);
      continue;
    }
    Eigen::Vector3d v;
    double scalar = 0.0;
    if (!value.empty() && value.front() == '[') {
      if (!ParseVector(value, v)) reader.Fail("key " + key + ": expected [x, y, z] numbers");
    } else if (ParseDouble(value, scalar)) {
      v.setConstant(scalar);
    } else {
      if (key.find("noise") != std::string::npos || key.find("walk") != std::string::npos ||
          key == "update_rate") {
        reader.Fail("key " + key + ": expected a number");
      }
      continue;  // unknown non-numeric key
    }
    values[key] = v;
  }
  auto take = [&](const std::string& key, Eigen::Vector3d& out, bool& present) {
    const auto it = values.find(key);
    if (it == values.end()) return;
    out = it->second;
    present = true;
  };
  for (auto [sensor, noise] :
       {std::pair<std::string, ImuSensorNoise*>{"accelerometer", &yaml.accel},
        std::pair<std::string, ImuSensorNoise*>{"gyroscope", &yaml.gyro}}) {
    take(sensor + "_noise_density", noise->noise_density, noise->present);
    take(sensor + "_random_walk", noise->random_walk, noise->present);
    take("apmap_" + sensor + "_noise_density_xyz", noise->noise_density, noise->present);
    take("apmap_" + sensor + "_random_walk_xyz", noise->random_walk, noise->present);
    take("apmap_" + sensor + "_bias_instability_xyz", noise->bias_instability, noise->present);
    take("apmap_" + sensor + "_allan_minimum_xyz", noise->allan_minimum, noise->present);
    take("apmap_" + sensor + "_tau_at_minimum_s_xyz", noise->tau_at_minimum_s, noise->present);
    for (int k = 0; k < 3; ++k) {
      if (!(noise->noise_density[k] >= 0.0) || !(noise->random_walk[k] >= 0.0)) {
        throw ParseError(name, 0, sensor + " noise density and random walk must be ≥ 0");
      }
    }
  }
  if (const auto it = values.find("update_rate"); it != values.end()) {
    yaml.update_rate_hz = it->second.x();
  }
  return yaml;
}

ImuYaml ReadImuYaml(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ParseImuYaml(in, path.string());
}

}  // namespace apmap::formats
