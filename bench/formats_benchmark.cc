// Log parsing throughput (bytes/s of input text): the MS ILC walk fixture, the IPIN and Oxford
// fixtures, and a measurement file generated in memory. Inputs are read into memory first, so
// these measure parsing, not the disk. Results: docs/performance.md, "## Log parsing".
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "apmap/formats/logs/ipin.h"
#include "apmap/formats/logs/ms_ilc.h"
#include "apmap/formats/logs/native_csv.h"
#include "apmap/formats/logs/oxford_steps.h"
#include "apmap/formats/track/measurement_file.h"

namespace {

std::string Slurp(const std::string& relative) {
  std::ifstream in(std::filesystem::path(APMAP_TEST_DATA_DIR) / relative, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

template <typename Read>
void ParseText(benchmark::State& state, const std::string& text, Read read) {
  if (text.empty()) {
    state.SkipWithError("fixture missing");
    return;
  }
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(read(in));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_ReadMsIlc(benchmark::State& state) {
  static const std::string text = Slurp("msilc/5dd3bbcc44333f00067aa7fc.txt");
  ParseText(state, text, [](std::istream& in) { return apmap::formats::ReadMsIlc(in, "walk"); });
}
BENCHMARK(BM_ReadMsIlc);

void BM_ReadIpin(benchmark::State& state) {
  static const std::string text = Slurp("ipin/ipin_walk.txt");
  ParseText(state, text, [](std::istream& in) { return apmap::formats::ReadIpin(in, "walk"); });
}
BENCHMARK(BM_ReadIpin);

void BM_ReadOxfordSteps(benchmark::State& state) {
  static const std::string text = Slurp("oxford/user1_hand_1506421989895_first600.csv");
  ParseText(state, text,
            [](std::istream& in) { return apmap::formats::ReadOxfordSteps(in, "walk"); });
}
BENCHMARK(BM_ReadOxfordSteps);

// 50 000 rows like a real survey: ~60 APs per scan, Unix times, 12-character SSIDs (a tenth
// empty, a few needing quotes), positions with centimetre detail.
std::vector<apmap::Measurement> MakeMeasurements(std::size_t count) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> position(0.0, 200.0), rssi(-95.0, -40.0);
  std::vector<apmap::Measurement> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    apmap::Measurement& m = out[i];
    m.t_s = 1574155838.741 + 2.0 * static_cast<double>(i / 60);
    char bssid[18];
    std::snprintf(bssid, sizeof bssid, "04:40:a9:%02x:%02x:%02x", static_cast<unsigned>(i % 7),
                  static_cast<unsigned>((i / 7) % 256), static_cast<unsigned>(i % 60));
    m.bssid = bssid;
    m.ssid = i % 10 == 0   ? ""
             : i % 97 == 0 ? "Cafe, \"Hafen\""
                           : "ChinaNet-" + std::to_string(i % 60);
    m.freq_mhz = i % 3 == 0 ? 5745 : 2412;
    m.rssi_dbm = std::round(rssi(rng));
    m.x_m = std::round(position(rng) * 100.0) / 100.0;
    m.y_m = std::round(position(rng) * 100.0) / 100.0;
    m.e_m = std::round(position(rng)) / 100.0;
    m.floor = 4;
    m.has_floor = true;
    m.device = "OPPO PBCM10";
  }
  return out;
}

void BM_ReadMeasurements(benchmark::State& state) {
  static const std::string text = [] {
    std::ostringstream out;
    apmap::formats::WriteMeasurements(out, MakeMeasurements(50000));
    return out.str();
  }();
  ParseText(state, text,
            [](std::istream& in) { return apmap::formats::ReadMeasurements(in, "m.csv"); });
}
BENCHMARK(BM_ReadMeasurements);

void BM_WriteMeasurements(benchmark::State& state) {
  static const std::vector<apmap::Measurement> measurements = MakeMeasurements(50000);
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream out;
    apmap::formats::WriteMeasurements(out, measurements);
    bytes = out.str().size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_WriteMeasurements);

}  // namespace

BENCHMARK_MAIN();
