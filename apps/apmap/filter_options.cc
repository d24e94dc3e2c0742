#include "filter_options.h"

#include "cli_limits.h"

namespace apmap::cli {

void FilterOptions::Add(CLI::App& cmd) {
  cmd.add_option("--particles", particles, "particle filter: number of particles")
      ->check(InRange(1, 1e6));
  cmd.add_option("--seed", seed, "particle filter: random seed (the same seed, the same output)");
  cmd.add_option("--scan-exponent", scan_exponent,
                 "particle filter: each scan's likelihood to this power, (0, 1]")
      ->check(InRange(1e-3, 1.0));
  cmd.add_option("--relocalisation", relocalisation_probability,
                 "particle filter, unknown start: prior probability per scan that the cloud is "
                 "wrong, [0, 0.5] (0: never relocalise)")
      ->check(InRange(0.0, 0.5));
  cmd.add_option("--map-error-length", map_error_length_m,
                 "particle filter: distance walked over which the map's error at the walker "
                 "decorrelates, m (0: drawn afresh at every scan)")
      ->check(InRange(0.0, 1e4));
  cmd.add_flag("--no-negative-info", no_negative_info,
               "do not use the map's unheard APs (negative information)");
  cmd.add_option("--shadowing-correlation", shadowing_correlation,
                 "fraction of the shadowing common to all readings of a scan (marginalised; 0: "
                 "readings independent)")
      ->check(InRange(0.0, 0.95));
}

position::ScanSettings FilterOptions::Scan() const {
  position::ScanSettings s;
  s.negative_information = !no_negative_info;
  s.likelihood.shadowing_correlation = shadowing_correlation;
  return s;
}

position::ParticleFilterSettings FilterOptions::Filter() const {
  position::ParticleFilterSettings s;
  s.particles = particles;
  s.seed = seed;
  s.scan_exponent = scan_exponent;
  s.relocalisation_probability = relocalisation_probability;
  s.map_error_length_m = map_error_length_m;
  s.scan = Scan();
  return s;
}

}  // namespace apmap::cli
