// The floor image beside a floor plan (formats/site/floor_plan_file.h, FindFloorImage): found
// with the floor's size from floor_info.json, and never an error when a file is missing or bad.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "apmap/formats/site/floor_plan_file.h"

namespace apmap::formats {
namespace {

void Write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(FindFloorImage, FoundBesideThePlanWithTheFloorsSize) {
  const auto dir = std::filesystem::temp_directory_path() / "apmap_floor_image_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto plan = dir / "geojson_map.json";
  Write(plan, R"({"type": "FeatureCollection", "features": []})");
  EXPECT_FALSE(FindFloorImage(plan)) << "no image, no info";

  Write(dir / "floor_image.png", "the image's bytes are not read here");
  EXPECT_FALSE(FindFloorImage(plan)) << "no floor_info.json: no extent";

  Write(dir / "floor_info.json", R"({"map_info": {"height": 219.75, "width": 236.71}})");
  const auto found = FindFloorImage(plan);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->png, dir / "floor_image.png");
  EXPECT_DOUBLE_EQ(found->size.width_m, 236.71);
  EXPECT_DOUBLE_EQ(found->size.height_m, 219.75);

  Write(dir / "floor_info.json", R"({"map_info": {"height": "tall"}})");
  EXPECT_FALSE(FindFloorImage(plan)) << "malformed info: no background, no exception";
  Write(dir / "floor_info.json", R"({"map_info": {"height": -1, "width": 10}})");
  EXPECT_FALSE(FindFloorImage(plan)) << "no positive extent";
  Write(dir / "floor_info.json", "{not json");
  EXPECT_FALSE(FindFloorImage(plan));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apmap::formats
