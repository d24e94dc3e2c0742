// Options of the WiFi positioning shared by `apmap position` and `apmap eval-position`: the
// single-scan likelihood's (docs/position.md "What LocateScan does") and the particle filter's.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>

#include "apmap/position/particle_filter.h"

namespace apmap::cli {

struct FilterOptions {
  std::size_t particles = position::ParticleFilterSettings{}.particles;
  std::uint64_t seed = 1;
  double scan_exponent = position::ParticleFilterSettings{}.scan_exponent;
  double relocalisation_probability = position::ParticleFilterSettings{}.relocalisation_probability;
  double map_error_length_m = position::ParticleFilterSettings{}.map_error_length_m;
  bool no_negative_info = false;
  double shadowing_correlation = position::LikelihoodSettings{}.shadowing_correlation;

  void Add(CLI::App& cmd);
  position::ScanSettings Scan() const;
  position::ParticleFilterSettings Filter() const;
};

}  // namespace apmap::cli
