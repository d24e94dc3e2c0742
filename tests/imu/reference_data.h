// Test helpers: the NBS14 data sets (facts from NIST SP 1065), readers for the shared
// allantools/Stable32 reference files (used in place, never copied), and the portable
// generator of ../shared/data/allan/generated/README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace apmap::imu::testing {

// NBS14 10-point frequency data (9 values as listed in NIST SP 1065 / the README).
std::vector<double> Nbs14TenPoint();

// NBS14 1000-point set: n0 = 1234567890, n[i+1] = 16807·n[i] mod (2³¹ − 1), y = n/(2³¹ − 1).
std::vector<double> Nbs14ThousandPoint();

// Numbers (one per line, '#' comments) from a text file, gzip-compressed when it ends in .gz.
std::vector<double> ReadNumberColumn(const std::filesystem::path& path);

// Raw little-endian float64 file.
std::vector<double> ReadF64le(const std::filesystem::path& path);

// A Stable32 result row: AF (m), tau, # (terms), alpha, min sigma, sigma, max sigma.
struct Stable32Row {
  std::int64_t m = 0;
  double tau_s = 0.0;
  std::int64_t terms = 0;
  int alpha = 0;
  double min_sigma = 0.0;
  double sigma = 0.0;
  double max_sigma = 0.0;
};
struct Stable32File {
  std::string sigma_type;  // "Allan", "Overlapping Allan", ...
  std::vector<Stable32Row> rows;
};
Stable32File ReadStable32(const std::filesystem::path& path);

// splitmix64 + Irwin–Hall(12) Gaussian, as specified in generated/README.md.
class ReadmeGenerator {
 public:
  explicit ReadmeGenerator(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next();
  double Gauss();

 private:
  std::uint64_t state_;
};

}  // namespace apmap::imu::testing
