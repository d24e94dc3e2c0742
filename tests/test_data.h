// Where tests find data: committed fixtures (tests/data) and the optional real data sets in
// ../shared/data, which a user's clone does not have: tests that need them skip with a message.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace apmap::testing {

inline std::filesystem::path FixturePath(const std::string& relative) {
  return std::filesystem::path(APMAP_TEST_DATA_DIR) / relative;
}

inline std::filesystem::path SharedDataPath(const std::string& relative) {
  return std::filesystem::path(APMAP_SHARED_DATA_DIR) / relative;
}

}  // namespace apmap::testing

// Skips the current test when ../shared/data/<relative> is absent.
#define APMAP_REQUIRE_SHARED_DATA(relative)                                                    \
  do {                                                                                         \
    if (!std::filesystem::exists(::apmap::testing::SharedDataPath(relative))) {                \
      GTEST_SKIP() << "shared data set absent: " << ::apmap::testing::SharedDataPath(relative) \
                   << " (only in the development workspace)";                                  \
    }                                                                                          \
  } while (0)
