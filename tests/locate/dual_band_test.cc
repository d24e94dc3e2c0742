#include "apmap/locate/dual_band.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace apmap::locate {
namespace {

using Groups = std::vector<std::vector<std::size_t>>;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

BssidSummary S(std::string bssid, std::string ssid, double freq_mhz, double x_m, double y_m) {
  BssidSummary s;
  s.bssid = std::move(bssid);
  s.ssid = std::move(ssid);
  s.freq_mhz = freq_mhz;
  s.x_m = x_m;
  s.y_m = y_m;
  s.max_rssi_dbm = -45.0;
  s.n_meas = 20;
  return s;
}

BssidSummary OnFloor(BssidSummary s, int floor) {
  s.floor = floor;
  s.has_floor = true;
  return s;
}

Groups Group(const std::vector<BssidSummary>& v) { return GroupDualBand(v, DualBandSettings{}); }

// The groups as BSSID strings (for comparing runs on permuted input).
std::vector<std::vector<std::string>> Named(const Groups& groups,
                                            const std::vector<BssidSummary>& v) {
  std::vector<std::vector<std::string>> out;
  for (const auto& g : groups) {
    out.emplace_back();
    for (const std::size_t i : g) out.back().push_back(v[i].bssid);
  }
  return out;
}

TEST(DualBand, ParseMac) {
  using Octets = std::array<std::uint8_t, 6>;
  EXPECT_EQ(ParseMac("04:40:a9:a1:6b:60"), (Octets{0x04, 0x40, 0xa9, 0xa1, 0x6b, 0x60}));
  EXPECT_EQ(ParseMac("DA:A1:19:00:0F:FF"), (Octets{0xda, 0xa1, 0x19, 0x00, 0x0f, 0xff}));
  EXPECT_EQ(ParseMac("da-a1-19-00-0f-ff"), (Octets{0xda, 0xa1, 0x19, 0x00, 0x0f, 0xff}));
  EXPECT_FALSE(ParseMac("da-a1:19:00:0f:ff"));   // mixed separators
  EXPECT_FALSE(ParseMac("da:a1:19:00:0f:fg"));   // not hex
  EXPECT_FALSE(ParseMac("da:a1:19:00:0f"));      // five octets
  EXPECT_FALSE(ParseMac(" da:a1:19:00:0f:ff"));  // blanks are the reader's business
  EXPECT_FALSE(ParseMac("daa1.1900.0fff"));
  EXPECT_FALSE(ParseMac(""));
}

TEST(DualBand, MergesDualBandPair) {
  // Same SSID on 2.4 and 5 GHz, last octets one apart, strongest samples 2.2 m apart.
  const std::vector<BssidSummary> v{S("00:1a:1e:00:10:31", "lab", 5180, 12, 6),
                                    S("00:1a:1e:00:10:30", "lab", 2437, 10, 5)};
  EXPECT_EQ(Group(v), (Groups{{1, 0}}));  // members in MAC order: ..:30 (index 1) first
}

TEST(DualBand, MergesRealH3cAccessPoint) {
  // One AP of the msilc-site2-f4 walks (H3C): 5 GHz BSSIDs ..:60–62 on 5300 MHz, 2.4 GHz
  // BSSIDs ..:70, 72, 73 on 2437 MHz; "JOY CITY" on ..:60 and ..:72, the others hidden.
  const std::vector<BssidSummary> v{
      S("04:40:a9:a1:6b:72", "JOY CITY", 2437, 41.0, 80.5),
      S("04:40:a9:a1:6b:60", "JOY CITY", 5300, 40.0, 82.0),
      S("04:40:a9:a1:6b:61", "", 5300, 40.5, 81.0),
      S("04:40:a9:a1:6b:62", "", 5300, 39.0, 82.5),
      S("04:40:a9:a1:6b:70", "", 2437, 42.0, 80.0),
      S("04:40:a9:a1:6b:73", "", 2437, 41.5, 79.0),
  };
  EXPECT_EQ(Group(v), (Groups{{1, 2, 3, 4, 0, 5}}));
  // The two "JOY CITY" BSSIDs alone: one 32-address block (0x60–0x7f), two bands, one SSID.
  EXPECT_EQ(Group({v[0], v[1]}), (Groups{{1, 0}}));
}

TEST(DualBand, NeighbouringBlocksNotMerged) {
  // The next H3C AP starts at ..:80: its 5 GHz BSSID is 13 from this AP's 2.4 GHz ..:73, both
  // hidden, 1 m apart (walks pass both at one spot) — but in another 32-address block. With
  // "last octets at most 16 apart" this pair was merged (3 such groups in msilc-site2-f4).
  const std::vector<BssidSummary> v{S("04:40:a9:a1:6b:73", "", 2437, 41.5, 79.0),
                                    S("04:40:a9:a1:6b:80", "", 5180, 42.5, 79.0)};
  EXPECT_EQ(Group(v), Groups{});
}

TEST(DualBand, NearMacsSixtyMetresApartNotMerged) {
  const std::vector<BssidSummary> v{S("00:1a:1e:00:10:30", "lab", 2437, 0, 0),
                                    S("00:1a:1e:00:10:31", "lab", 5180, 60, 0)};
  EXPECT_EQ(Group(v), Groups{});
  // The limit itself: 19.9 m is one AP, 20.1 m is not.
  EXPECT_EQ(Group({v[0], S("00:1a:1e:00:10:31", "lab", 5180, 19.9, 0)}), (Groups{{0, 1}}));
  EXPECT_EQ(Group({v[0], S("00:1a:1e:00:10:31", "lab", 5180, 0, 20.1)}), Groups{});
}

TEST(DualBand, DifferentOuiNotMerged) {
  // Identical NIC-specific halves, different vendors.
  const std::vector<BssidSummary> v{S("04:40:a9:a1:6b:60", "x", 5180, 0, 0),
                                    S("54:e0:61:a1:6b:61", "x", 2437, 1, 0),
                                    S("04:40:a8:a1:6b:61", "x", 2437, 1, 0)};
  EXPECT_EQ(Group(v), Groups{});
}

TEST(DualBand, DifferentFloorsNotMerged) {
  const BssidSummary a = S("00:1a:1e:00:10:30", "lab", 2437, 0, 0);
  const BssidSummary b = S("00:1a:1e:00:10:31", "lab", 5180, 1, 0);
  EXPECT_EQ(Group({OnFloor(a, 2), OnFloor(b, 3)}), Groups{});
  EXPECT_EQ(Group({OnFloor(a, 2), OnFloor(b, 2)}), (Groups{{0, 1}}));
  EXPECT_EQ(Group({OnFloor(a, 2), b}), (Groups{{0, 1}}));  // an unknown floor is no conflict
  // …but one group never holds two known floors: c (floor 3, 0.5 m from b) joins b, and a
  // (floor 2, 1 m from b) then stays alone.
  const BssidSummary c = OnFloor(S("00:1a:1e:00:10:32", "lab", 2437, 1, 0.5), 3);
  EXPECT_EQ(Group({OnFloor(a, 2), b, c}), (Groups{{1, 2}}));
}

TEST(DualBand, ChainWithFarEndsIsSplitAtTheCloserPair) {
  // a ~ b ~ c on one channel, a–c 24 m apart: never one group; the closer pair wins.
  const auto chain = [](double b_x_m) {
    return std::vector<BssidSummary>{S("00:1a:1e:00:10:30", "", 2437, 0, 0),
                                     S("00:1a:1e:00:10:31", "", 2437, b_x_m, 0),
                                     S("00:1a:1e:00:10:32", "", 2437, 24, 0)};
  };
  EXPECT_EQ(Group(chain(11.0)), (Groups{{0, 1}}));
  EXPECT_EQ(Group(chain(13.0)), (Groups{{1, 2}}));
  EXPECT_EQ(Group(chain(12.0)), (Groups{{0, 1}}));  // tie: the smaller MACs first
}

TEST(DualBand, InvalidMacsLeftAlone) {
  const std::vector<BssidSummary> v{
      S("zz:1a:1e:00:10:31", "lab", 5180, 0, 0),    S("", "lab", 5180, 0, 0),
      S("00:1a:1e:00:10", "lab", 5180, 0, 0),       S("00:1a:1e:00:10:31 ", "lab", 5180, 0, 0),
      S("00:1a:1e:00:10:30", "lab", 2437, 0, 0),    S("00:1a:1e:00:10:31", "lab", 5180, 0, 0),
      S("01:00:5e:00:00:01", "", 2437, 0, 0),       S("01:00:5e:00:00:02", "", 2437, 0, 0),
      S("00:1a:1e:00:20:30", "lab", 2437, kNan, 0), S("00:1a:1e:00:20:31", "lab", 5180, 0, 0),
  };
  // Only the valid pair; group-bit (multicast) addresses and a NaN position are not candidates.
  EXPECT_EQ(Group(v), (Groups{{4, 5}}));
}

TEST(DualBand, RepeatedBssidsLeftAlone) {
  const std::vector<BssidSummary> v{S("00:1a:1e:00:10:30", "lab", 2437, 0, 0),
                                    S("00:1a:1e:00:10:31", "lab", 5180, 1, 0),
                                    S("00:1A:1E:00:10:31", "lab", 5180, 2, 0)};
  EXPECT_EQ(Group(v), Groups{});
}

TEST(DualBand, EmptyAndTrivialInput) {
  EXPECT_EQ(Group({}), Groups{});
  EXPECT_EQ(Group({S("00:1a:1e:00:10:30", "lab", 2437, 0, 0)}), Groups{});
  DualBandSettings off;
  off.enabled = false;
  const std::vector<BssidSummary> v{S("00:1a:1e:00:10:30", "lab", 2437, 0, 0),
                                    S("00:1a:1e:00:10:31", "lab", 5180, 1, 0)};
  EXPECT_EQ(GroupDualBand(v, off), Groups{});
}

TEST(DualBand, AlignedBlockLimit) {
  const BssidSummary a = S("00:1a:1e:00:10:20", "lab", 5180, 0, 0);
  // 0x20 and 0x3f: 31 apart, one 32-address block.
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:3f", "lab", 2437, 1, 0)}), (Groups{{0, 1}}));
  // 0x1f and 0x20: 1 apart, two blocks ("+1" across a block boundary is missed on purpose).
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:1f", "lab", 2437, 1, 0)}), Groups{});
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:40", "lab", 2437, 1, 0)}), Groups{});
  EXPECT_EQ(Group({a, S("00:1a:1e:00:11:20", "lab", 2437, 1, 0)}), Groups{});  // 5th octet
  const std::vector<BssidSummary> sixteen_apart{a, S("00:1a:1e:00:10:30", "lab", 2437, 1, 0)};
  EXPECT_EQ(Group(sixteen_apart), (Groups{{0, 1}}));
  DualBandSettings s;
  s.block_bits = 4;  // 16-address blocks: 0x20 and 0x30 are two
  EXPECT_EQ(GroupDualBand(sixteen_apart, s), Groups{});
  s.block_bits = 0;  // no near relation at all
  const std::vector<BssidSummary> one_apart{a, S("00:1a:1e:00:10:21", "lab", 2437, 1, 0)};
  EXPECT_EQ(Group(one_apart), (Groups{{0, 1}}));
  EXPECT_EQ(GroupDualBand(one_apart, s), Groups{});
  s.block_bits = 8;  // the whole last octet
  EXPECT_EQ(
      GroupDualBand(std::vector<BssidSummary>{a, S("00:1a:1e:00:10:ff", "lab", 2437, 1, 0)}, s),
      (Groups{{0, 1}}));
}

TEST(DualBand, FrequencyRelations) {
  const BssidSummary a = S("00:1a:1e:00:10:30", "corp", 5180, 0, 0);
  // Same channel: virtual BSSIDs of one radio, any SSIDs.
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:31", "guest", 5180, 1, 0)}), (Groups{{0, 1}}));
  // Same band, other channel: a second 5 GHz radio or a neighbour; not merged.
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:31", "corp", 5200, 1, 0)}), Groups{});
  // 5 GHz and 6 GHz are different bands.
  EXPECT_EQ(Group({a, S("00:1a:1e:00:10:31", "corp", 5975, 1, 0)}), (Groups{{0, 1}}));
  // Cross-band near MACs need one SSID: "Home"/"Home-5G" is missed on purpose.
  EXPECT_EQ(Group({S("00:1a:1e:00:10:30", "Home", 2437, 0, 0),
                   S("00:1a:1e:00:10:31", "Home-5G", 5180, 1, 0)}),
            Groups{});
}

TEST(DualBand, GroupHasOneChannelPerBand) {
  // b (5 GHz) pairs with a (2.4 GHz, ch 6, 1 m) and c (2.4 GHz, ch 1, 2 m), but a and c are two
  // 2.4 GHz radios: only the closer pair is kept.
  const std::vector<BssidSummary> v{S("00:1a:1e:00:10:30", "lab", 2437, 0, 0),
                                    S("00:1a:1e:00:10:31", "lab", 5180, 1, 0),
                                    S("00:1a:1e:00:10:32", "lab", 2412, 3, 0)};
  EXPECT_EQ(Group(v), (Groups{{0, 1}}));
}

TEST(DualBand, UnknownFrequencyNeedsDerivedMac) {
  // Six BLE anchors of one batch (consecutive addresses, as the Kołakowski set is stored),
  // no frequency, 3 m apart: six devices, no groups.
  std::vector<BssidSummary> ble;
  ble.reserve(6);
  for (int k = 0; k < 6; ++k) {
    ble.push_back(S("00:0b:1e:02:01:0" + std::to_string(k + 1), "", 0.0, 3.0 * k, 0));
  }
  EXPECT_EQ(Group(ble), Groups{});
  // A universal/local twin is one device, whatever the SSIDs (guest network on a base MAC).
  const std::vector<BssidSummary> twin{S("00:1a:1e:00:10:31", "corp", 0.0, 0, 0),
                                       S("02:1a:1e:00:10:31", "corp-guest", 0.0, 2, 0)};
  EXPECT_EQ(Group(twin), (Groups{{0, 1}}));
  // The twin rule is the local bit only: bit 2 changed as well is not derived.
  EXPECT_EQ(Group({twin[0], S("06:1a:1e:00:10:31", "corp", 0.0, 2, 0)}), Groups{});
  // …and it still respects the place.
  EXPECT_EQ(Group({twin[0], S("02:1a:1e:00:10:31", "corp", 0.0, 30, 0)}), Groups{});
}

TEST(DualBand, SettingsValidated) {
  DualBandSettings s;
  EXPECT_NO_THROW(s.Validate());
  s.block_bits = -1;
  EXPECT_THROW(GroupDualBand({}, s), std::invalid_argument);
  s = DualBandSettings{};
  s.block_bits = 9;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = DualBandSettings{};
  s.max_distance_m = 0.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.max_distance_m = kNan;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

TEST(DualBand, IndependentOfInputOrder) {
  // Two APs, a chain, a far pair, a BLE pair, a floor conflict and an invalid MAC.
  std::vector<BssidSummary> v{
      S("04:40:a9:a1:6b:60", "JOY CITY", 5300, 40.0, 82.0),
      S("04:40:a9:a1:6b:61", "", 5300, 40.5, 81.0),
      S("04:40:a9:a1:6b:70", "", 2437, 42.0, 80.0),
      S("04:40:a9:a1:6b:72", "JOY CITY", 2437, 41.0, 80.5),
      S("00:1a:1e:00:10:30", "", 2437, 0, 0),
      S("00:1a:1e:00:10:31", "", 2437, 12, 0),
      S("00:1a:1e:00:10:32", "", 2437, 24, 0),
      S("00:1a:1e:00:20:30", "lab", 2437, 100, 0),
      S("00:1a:1e:00:20:31", "lab", 5180, 160, 0),
      S("00:0b:1e:02:01:01", "", 0.0, 0, 50),
      S("00:0b:1e:02:01:02", "", 0.0, 3, 50),
      OnFloor(S("00:1a:1e:00:30:30", "f", 2437, 0, 90), 1),
      OnFloor(S("00:1a:1e:00:30:31", "f", 5180, 0, 90), 2),
      S("not a mac", "", 2437, 40, 82),
  };
  const std::vector<std::vector<std::string>> expected{
      {"00:1a:1e:00:10:30", "00:1a:1e:00:10:31"},
      {"04:40:a9:a1:6b:60", "04:40:a9:a1:6b:61", "04:40:a9:a1:6b:70", "04:40:a9:a1:6b:72"}};
  EXPECT_EQ(Named(Group(v), v), expected);
  std::mt19937 rng(2011);
  for (int trial = 0; trial < 200; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    ASSERT_EQ(Named(Group(v), v), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace apmap::locate
