// Which BSSIDs are radios of one physical AP: the two radios of a dual-band AP (one 2.4 GHz and
// one 5 GHz BSSID) and the virtual BSSIDs of one radio (one BSSID per SSID), so that the locator
// can give them one position. Pure function of per-BSSID summaries; no I/O.
//
// What the rule relies on (facts, with their source):
//   F1 A MAC address is 48 bits; bit 0 of the first octet is the individual/group bit, bit 1 the
//      universal/local bit (IEEE Std 802-2014 §8.2). A BSSID of an infrastructure BSS is the
//      AP's own, individual MAC address (IEEE 802.11), so a BSSID with the group bit set is not
//      one a vendor derived from a base address.
//   F2 The BSSIDs of one device lie in one aligned block of addresses: the Multiple BSSID
//      element of IEEE 802.11-2016 has all BSSIDs of a set share every bit but the n least
//      significant ones; Aruba derives 16 BSSIDs per Ethernet MAC with the BSSID index in the
//      last nibble ("How is the BSSID derived from the Access Point ethernet MAC address?", Aruba
//      community, 2014); Juniper/Trapeze MP-372: 2.4 GHz radio = base, 5 GHz radio = base + 1,
//      further SSIDs + 2, + 4, … in a 64-address block per AP (MP-372 manual, table 10);
//      OpenWrt XORs the interface index into the last octet (mac80211.sh,
//      mac80211_generate_mac).
//   F3 OpenWrt derives the second BSS of a radio by toggling only the universal/local bit of the
//      first octet (mac80211_generate_mac: b1 ^ ((id − 1) << 2 | 0x2) for id = 1; later BSSes
//      change bits 2… of that octet too); the Ubiquiti twins fc:/fe:ec:da:a8:9e:4b in
//      msilc-site2-f4 show it: one channel, one named and one hidden SSID.
//   F4 All BSSes of one radio share its operating channel; a radio has one channel at a time.
//   F5 Two different devices of one vendor look MAC-near too: consecutive serials get
//      consecutive blocks, and BLE beacons of one batch have consecutive addresses and are
//      installed metres apart. Only the block boundary, the frequency (F4) and the place can
//      tell them apart.
//   F6 In msilc-site2-f4 (a mall, 1688 BSSIDs on the waypoint track) the H3C APs 04:40:a9:a1,
//      …:fa, …:fb put the 5 GHz BSSIDs at an even and the 2.4 GHz ones at the following odd
//      high nibble of the last octet (1010 of 1010 BSSIDs): one aligned 32-address block per
//      AP, consecutive APs in consecutive blocks; the tri-radio family 04:40:a9:52 uses
//      48-address blocks (5, 5 and 2.4 GHz radios 0x10 apart), which an aligned block covers
//      only in part.
// Why an aligned block and not "last octets at most 16 apart": with the latter, 3 of the 386
// groups in msilc-site2-f4 joined AP k's 2.4 GHz radio ((x+1)0…) with AP k+1's 5 GHz radio
// ((x+2)0…, 16 apart or less; 8 of 406 with scans placed at their completion time); with
// 32-address blocks none do, and 76 % instead of 72 % of same-AP BSSID pairs are joined
// (tests/locate/dual_band_real_data_test.cc).
// Not covered, on purpose (missed merges, never false ones): Meraki changes the third octet
// between bands and the first octet per SSID (Meraki "BSSIDs on MR Access Points"); OpenWrt's
// third and later BSSes (F3); "+1" addresses across a block boundary; one differing nibble of
// the fifth octet (that is also two devices 256·k or 4096·k serials apart).
//
// The rule. A BSSID is a candidate when its MAC parses (ParseMac), has the group bit clear, is
// not given twice, its strongest position is finite and n_meas ≥ 1. Two candidates a, b form a
// pair when all of these hold:
//   MAC relation, one of
//     near      different, but equal except the block_bits lowest bits (one aligned block of
//               2^block_bits addresses, F2);
//     derived   equal except the universal/local bit of the first octet (F3).
//   frequency relation (freq_mhz ≤ 0 or not finite is unknown; bands: < 3000 MHz 2.4 GHz,
//     4900 … 5925 MHz 5 GHz, 5925 … 7125 MHz 6 GHz, anything else one "other" band; one channel:
//     |Δf| < 2.5 MHz, half the 5 MHz channel raster, so a median between two readings still
//     matches)
//     same channel                  near or derived, any SSIDs: one radio's virtual BSSIDs (F4);
//     different bands               near or derived; a near pair needs equal SSIDs (both hidden
//                                   counts as equal), as dual-band APs broadcast one network on
//                                   both radios; "Home"/"Home-5G" is missed on purpose;
//     same band, other channel      never: two radios on one band are a tri-band AP or, far more
//                                   often, two neighbouring APs (F5); missed merge accepted;
//     unknown (either f is 0)       derived only, any SSIDs: near MACs without a frequency are
//                                   what a batch of BLE beacons looks like (F5).
//   floors equal when both are known;
//   strongest positions at most max_distance_m apart (neighbouring serials are usually
//   installed far apart, F5).
// Grouping: pairs are taken in order of increasing distance (ties: by the MAC values) and each
// joins two groups (union-find) only when the joined group still has all strongest positions
// within max_distance_m of each other, no two known floors that differ, and at most one
// channel per band (F4); otherwise that pair is skipped. A chain a~b~c with a and c too far
// apart thus becomes {a, b} (the closer pair) and c alone, never one group.
// Output: groups of ≥ 2 indices into the input, members in MAC order, groups in order of their
// smallest MAC. The result depends on the summaries only, not on their order (BSSIDs are
// unique because repeated ones are left alone).
//
// Residual risk, stated: devices with blocks smaller than 2^block_bits (Aruba's 16, consumer
// routers) share a block with a neighbour; two such near BSSIDs on one channel, or on two bands
// with one SSID, whose strongest positions are within max_distance_m are merged unless a third
// BSSID shows a channel conflict.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace apmap::locate {

// One BSSID as seen in the measurements (the locator builds it from that BSSID's usable
// measurements).
struct BssidSummary {
  std::string bssid;            // "aa:bb:cc:dd:ee:ff" (ParseMac grammar)
  std::string ssid;             // may be empty (hidden network)
  double freq_mhz = 0.0;        // representative (median) frequency, MHz; ≤ 0: unknown
  double x_m = 0.0, y_m = 0.0;  // position of its strongest (max RSSI) measurement, local frame, m
  // dBm; carried for the caller, not used: the two radios of one AP differ by band-dependent
  // path loss as much as two neighbouring APs do.
  double max_rssi_dbm = 0.0;
  std::size_t n_meas = 0;  // usable measurements; 0: not a candidate
  int floor = 0;
  bool has_floor = false;
};

struct DualBandSettings {
  bool enabled = true;  // false: no groups at all
  // 0 … 8: near MACs differ only in these lowest bits (an aligned block of 2^block_bits
  // addresses); 0 disables the near relation. 5 (32 addresses) holds an H3C AP's two radios
  // (F6), Aruba's 16-address blocks and the first 16 BSSIDs per radio of a Trapeze AP (F2).
  int block_bits = 5;
  // m, > 0: largest distance between strongest positions inside one group. 20 m is about the
  // spacing of enterprise APs, larger than the few metres between the strongest samples of two
  // radios of one AP heard in the same scans. Sparse walks spread those samples more: in
  // msilc-site2-f4 40 m would join 86 % instead of 76 % of same-AP pairs, still with no group
  // across two APs; 20 m stays the conservative default.
  double max_distance_m = 20.0;

  void Validate() const;  // throws std::invalid_argument
};

// Groups (size ≥ 2) of indices into `bssids` that are one physical AP, by the rule above;
// BSSIDs in no group are alone. Calls settings.Validate().
std::vector<std::vector<std::size_t>> GroupDualBand(std::span<const BssidSummary> bssids,
                                                    const DualBandSettings& settings);

// Six hex pairs separated by ':' or '-' (one separator throughout), either case, nothing around
// them: "04:40:a9:a1:6b:60" → {0x04, 0x40, 0xa9, 0xa1, 0x6b, 0x60}; anything else: nullopt.
std::optional<std::array<std::uint8_t, 6>> ParseMac(std::string_view text);

}  // namespace apmap::locate
