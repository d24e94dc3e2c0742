#include "apmap/formats/plots/plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace apmap::formats {
namespace {

TEST(Plot, WritesDataAndScriptAndImageWhenGnuplotPresent) {
  const auto dir = std::filesystem::temp_directory_path() / "apmap_plot_test";
  std::filesystem::create_directories(dir);
  const auto png = dir / "line.png";
  std::filesystem::remove(png);
  PlotSpec spec;
  spec.title = "a \"quoted\" title";
  spec.series.push_back({"y = 2x", {0, 1, 2}, {0, 2, 4}, "linespoints"});
  spec.series.push_back({"points", {1}, {1}, "points"});
  const PlotResult result = WritePlot(spec, png);

  std::ifstream data(png.string() + ".dat");
  std::stringstream text;
  text << data.rdbuf();
  EXPECT_EQ(text.str(), "# y = 2x\n0 0\n1 2\n2 4\n\n\n# points\n1 1\n\n\n");
  EXPECT_TRUE(std::filesystem::exists(png.string() + ".gp"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    EXPECT_FALSE(result.written);
    GTEST_SKIP() << "gnuplot absent: " << result.message;
  }
  EXPECT_TRUE(result.written) << result.message;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

// A 4 × 2 RGBA PNG (one red colour), written byte for byte.
void WriteTinyPng(const std::filesystem::path& path) {
  static constexpr unsigned char kPng[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
      0x52, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x7f,
      0xa8, 0x7d, 0x63, 0x00, 0x00, 0x00, 0x12, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8,
      0xcf, 0xc0, 0xf0, 0x1f, 0x19, 0x33, 0xa0, 0x0b, 0x00, 0x00, 0x0f, 0x21, 0x0f, 0xf1, 0x04,
      0x37, 0xc6, 0x9f, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(kPng), sizeof kPng);
}

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A floor image under a trajectory: its pixels scaled onto the extent (4 px over 8 m, 2 px over
// 3 m), drawn first; a file that is not a PNG is left out with a message, the plot still made.
TEST(Plot, DrawsABackgroundImageOverItsExtent) {
  const auto dir = std::filesystem::temp_directory_path() / "apmap_plot_background_test";
  std::filesystem::create_directories(dir);
  const auto image = dir / "floor.png", png = dir / "track.png";
  WriteTinyPng(image);
  EXPECT_EQ(PngSize(image), (std::pair<int, int>{4, 2}));
  PlotSpec spec;
  spec.series.push_back({"track", {1, 2}, {1, 2}, "lines"});
  spec.background = PlotBackground{image, 2.0, -1.0, 10.0, 2.0};
  const PlotResult with = WritePlot(spec, png);
  const std::string script = ReadAll(png.string() + ".gp");
  EXPECT_NE(script.find("binary filetype=png dx=2 dy=1.5 origin=(2,-1) with rgbalpha notitle"),
            std::string::npos)
      << script;
  EXPECT_LT(script.find("rgbalpha"), script.find("index 0"));
  EXPECT_EQ(with.message.find("left out"), std::string::npos);

  const auto not_png = dir / "floor.txt";
  std::ofstream(not_png) << "not an image\n";
  EXPECT_FALSE(PngSize(not_png));
  spec.background->png = not_png;
  const PlotResult without = WritePlot(spec, png);
  EXPECT_EQ(ReadAll(png.string() + ".gp").find("rgbalpha"), std::string::npos);
  EXPECT_NE(without.message.find("left out"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(with.written) << with.message;
    EXPECT_TRUE(without.written) << without.message;
  }
}

}  // namespace
}  // namespace apmap::formats
