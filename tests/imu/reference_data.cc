#include "reference_data.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace apmap::imu::testing {

std::vector<double> Nbs14TenPoint() { return {892, 809, 823, 798, 671, 644, 883, 903, 677}; }

std::vector<double> Nbs14ThousandPoint() {
  std::vector<double> y;
  std::uint64_t n = 1234567890;
  constexpr std::uint64_t kModulus = 2147483647;
  for (int i = 0; i < 1000; ++i) {
    y.push_back(static_cast<double>(n) / static_cast<double>(kModulus));
    n = (16807 * n) % kModulus;
  }
  return y;
}

std::vector<double> ReadNumberColumn(const std::filesystem::path& path) {
  std::string text;
  if (path.extension() == ".gz") {
    const std::string command = "gzip -dc '" + path.string() + "'";
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) throw std::runtime_error("cannot run gzip");
    char buffer[65536];
    std::size_t got = 0;
    while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, got);
    pclose(pipe);
  } else {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::vector<double> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double v = 0.0;
    if (fields >> v) values.push_back(v);
  }
  return values;
}

std::vector<double> ReadF64le(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> values(bytes.size() / sizeof(double));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(double));
  return values;
}

Stable32File ReadStable32(const std::filesystem::path& path) {
  std::ifstream in(path);
  Stable32File file;
  std::string line;
  const std::string key = "# Sigma Type: ";
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind(key, 0) == 0) file.sigma_type = line.substr(key.size());
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Stable32Row row;
    double af = 0.0;
    if (fields >> af >> row.tau_s >> row.terms >> row.alpha >> row.min_sigma >> row.sigma >>
        row.max_sigma) {
      row.m = static_cast<std::int64_t>(af + 0.5);
      file.rows.push_back(row);
    }
  }
  return file;
}

std::uint64_t ReadmeGenerator::Next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double ReadmeGenerator::Gauss() {
  double sum = 0.0;
  for (int k = 0; k < 12; ++k) sum += static_cast<double>(Next() >> 11) * 0x1.0p-53;
  return sum - 6.0;
}

}  // namespace apmap::imu::testing
