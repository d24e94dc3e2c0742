// formats/text/geodetic_origin_text.h (`apmap locate --origin LAT,LON[,H]`).
#include "apmap/formats/text/geodetic_origin_text.h"

#include <gtest/gtest.h>

#include <string>

namespace apmap::formats {
namespace {

TEST(ParseGeodeticOrigin, LatLonAndOptionalHeight) {
  const GeodeticOriginParse two = ParseGeodeticOrigin("55.7,13.2");
  ASSERT_TRUE(two.origin) << two.error;
  EXPECT_EQ(two.origin->latitude_deg, 55.7);
  EXPECT_EQ(two.origin->longitude_deg, 13.2);
  EXPECT_EQ(two.origin->height_m, 0.0);
  const GeodeticOriginParse three = ParseGeodeticOrigin(" -33.9 ,\t151.2, 58.5 ");
  ASSERT_TRUE(three.origin) << three.error;
  EXPECT_EQ(three.origin->latitude_deg, -33.9);
  EXPECT_EQ(three.origin->height_m, 58.5);
  EXPECT_TRUE(ParseGeodeticOrigin("90,-180,-11000").origin);
  EXPECT_TRUE(ParseGeodeticOrigin("-90,180,100000").origin);
}

std::string ErrorOf(const char* text) {
  const GeodeticOriginParse p = ParseGeodeticOrigin(text);
  EXPECT_FALSE(p.origin) << text;
  return p.error;
}

TEST(ParseGeodeticOrigin, ShortMessages) {
  EXPECT_EQ(ErrorOf("55.7"), "expected LAT,LON[,H]");
  EXPECT_EQ(ErrorOf("1,2,3,4"), "expected LAT,LON[,H]");
  EXPECT_EQ(ErrorOf(""), "expected LAT,LON[,H]");
  EXPECT_EQ(ErrorOf("55.7,13.2,x"), "height x is not a number");  // was accepted as 0 m
  EXPECT_EQ(ErrorOf("55.7,13.2,10m"), "height 10m is not a number");
  EXPECT_EQ(ErrorOf("91,0"), "latitude 91 is not in [-90, 90]");
  EXPECT_EQ(ErrorOf("0,180.5"), "longitude 180.5 is not in [-180, 180]");
  EXPECT_EQ(ErrorOf("0,0,1e6"), "height 1e+06 is not in [-11000, 100000]");
  EXPECT_EQ(ErrorOf("nan,0"), "latitude nan is not a number");
  EXPECT_EQ(ErrorOf("1e999,0"), "latitude 1e999 is not a number");
  // 309 digits are cut to 40 and control bytes are not echoed.
  EXPECT_EQ(ErrorOf((std::string(309, '9') + ",0").c_str()),
            "latitude " + std::string(40, '9') + " is not a number");
  EXPECT_EQ(ErrorOf("\x1b[2J,0"), "latitude ?[2J is not a number");
}

}  // namespace
}  // namespace apmap::formats
