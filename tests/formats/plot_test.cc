#include "apmap/formats/plots/plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace apmap::formats
