// WiFi radio bands by channel centre frequency (IEEE 802.11: 2.4 GHz channels 2412–2484 MHz,
// 5 GHz 5150–5895 MHz, 6 GHz 5925–7125 MHz). Path-loss constants differ per band (free-space
// loss grows 20·log10 f: ~6.4 dB more at 5.2 than at 2.44 GHz), so per-band priors use this.
#pragma once

namespace apmap::radio {

// 2 (2.4 GHz), 5 (5 GHz), 6 (6 GHz) or 0 (unknown frequency, e.g. BLE data sets).
inline int RadioBand(double freq_mhz) {
  if (!(freq_mhz > 0.0)) return 0;
  if (freq_mhz < 3000.0) return 2;
  if (freq_mhz < 5925.0) return 5;
  return 6;
}

}  // namespace apmap::radio
