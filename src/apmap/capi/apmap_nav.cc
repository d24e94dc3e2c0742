// extern "C" implementation of apmap_nav.h over apmap::fusion::FusedNavigator (the navigator
// and, with a map, the PDR + WiFi particle filter). Every entry point catches everything: no
// exception crosses the C boundary.
#include "apmap/capi/apmap_nav.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <deque>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "apmap/fusion/fused_navigator.h"
#include "apmap/nav/navigator.h"
#include "apmap/position/particle_filter.h"

namespace {

apmap_fused_position ToFused(const apmap::position::FilterEstimate& e) {
  apmap_fused_position out{};
  out.t_s = e.t_s;
  out.x_m = e.x_m;
  out.y_m = e.y_m;
  out.floor = e.floor;
  out.has_floor = e.has_floor ? 1 : 0;
  out.r95_m = e.r95_m;
  out.heading_offset_rad = e.heading_offset_rad;
  out.step_scale = e.step_scale;
  out.initialised = e.initialised ? 1 : 0;
  return out;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

struct apmap_nav {
  explicit apmap_nav(const apmap::nav::NavigatorSettings& settings) : fused(settings) {
    fused.SetStepCallback([this](const apmap::nav::TrajectoryPoint& p) {
      apmap_track_point out;
      out.t_s = p.t_s;
      out.x_m = p.position_m.x();
      out.y_m = p.position_m.y();
      out.heading_rad = p.heading_rad;
      out.step_length_m = p.step_length_m;
      out.error_m = p.error_m;
      out.step_index = p.step_index;
      points.push_back(out);
    });
    // One fused position per step (apmap_nav.h); a scan only weights the cloud.
    fused.SetFusedCallback(
        [this](const apmap::position::FilterEstimate& e, apmap::fusion::FusedEvent event) {
          if (event == apmap::fusion::FusedEvent::kStep) fused_points.push_back(ToFused(e));
        });
  }
  const apmap::nav::Navigator& navigator() const { return fused.navigator(); }

  // The map is declared before the fused navigator whose filter refers to it.
  std::unique_ptr<apmap::position::ApMap> map;
  apmap::fusion::FusedNavigator fused;
  std::deque<apmap_measurement> measurements;
  std::deque<apmap_track_point> points;
  std::vector<apmap::Measurement> scratch;
  std::deque<apmap_fused_position> fused_points;
};

namespace {

using apmap::nav::GyroBiasSettings;
using apmap::nav::HeadingMode;
using apmap::nav::NavigatorSettings;
using apmap::nav::StepLengthSettings;

void Fill(apmap_nav_options* o, const NavigatorSettings& s) {
  o->start_x_m = s.tracker.start_position_m.x();
  o->start_y_m = s.tracker.start_position_m.y();
  o->start_heading_rad = s.tracker.start_heading_rad;
  o->step_length_model = s.tracker.step_length.model == StepLengthSettings::Model::kWeinberg
                             ? APMAP_STEP_LENGTH_WEINBERG
                             : APMAP_STEP_LENGTH_CONSTANT;
  o->step_length_m = s.tracker.step_length.constant_m;
  o->weinberg_k = s.tracker.step_length.weinberg_k;
  o->heading_mode = s.tracker.orientation.heading_mode == HeadingMode::kVerticalRate
                        ? APMAP_HEADING_VERTICAL_RATE
                        : APMAP_HEADING_QUATERNION_YAW;
  o->tilt_correction_gain_per_s = s.tracker.orientation.tilt_correction_gain_per_s;
  o->step_heading_mean = s.tracker.step_heading == apmap::nav::StepHeading::kStepMean ? 1 : 0;
  switch (s.tracker.gyro_bias.mode) {
    case GyroBiasSettings::Mode::kOff:
      o->gyro_bias_mode = APMAP_GYRO_BIAS_OFF;
      break;
    case GyroBiasSettings::Mode::kAutoDetect:
      o->gyro_bias_mode = APMAP_GYRO_BIAS_AUTO;
      break;
    case GyroBiasSettings::Mode::kFixedDuration:
      o->gyro_bias_mode = APMAP_GYRO_BIAS_FIXED;
      break;
  }
  o->gyro_bias_fixed_duration_s = s.tracker.gyro_bias.fixed_duration_s;
  o->error_c_m = s.tracker.error_model.c_m;
  o->error_k1_mps = s.tracker.error_model.k1_mps;
  o->error_k2 = s.tracker.error_model.k2;
  switch (s.tracker.orientation.heading_source) {
    case apmap::nav::HeadingSource::kGyro:
      o->heading_source = APMAP_HEADING_SOURCE_GYRO;
      break;
    case apmap::nav::HeadingSource::kAhrs:
      o->heading_source = APMAP_HEADING_SOURCE_AHRS;
      break;
    case apmap::nav::HeadingSource::kRotationVector:
      o->heading_source = APMAP_HEADING_SOURCE_ROTATION_VECTOR;
      break;
  }
  o->heading_reference = static_cast<int>(s.tracker.orientation.heading_reference);
  o->local_rotation_rad = s.tracker.orientation.local_rotation_rad;
}

// Throws std::invalid_argument for enum values outside their range.
NavigatorSettings ToSettings(const apmap_nav_options& o) {
  NavigatorSettings s;
  if (o.thesis_step_detector != 0) s.step_detector = NavigatorSettings::Thesis().step_detector;
  s.tracker.start_position_m = Eigen::Vector2d(o.start_x_m, o.start_y_m);
  s.tracker.start_heading_rad = o.start_heading_rad;
  switch (o.step_length_model) {
    case APMAP_STEP_LENGTH_CONSTANT:
      s.tracker.step_length.model = StepLengthSettings::Model::kConstant;
      break;
    case APMAP_STEP_LENGTH_WEINBERG:
      s.tracker.step_length.model = StepLengthSettings::Model::kWeinberg;
      break;
    default:
      throw std::invalid_argument("step_length_model");
  }
  s.tracker.step_length.constant_m = o.step_length_m;
  s.tracker.step_length.weinberg_k = o.weinberg_k;
  switch (o.heading_mode) {
    case APMAP_HEADING_QUATERNION_YAW:
      s.tracker.orientation.heading_mode = HeadingMode::kQuaternionYaw;
      break;
    case APMAP_HEADING_VERTICAL_RATE:
      s.tracker.orientation.heading_mode = HeadingMode::kVerticalRate;
      break;
    default:
      throw std::invalid_argument("heading_mode");
  }
  s.tracker.orientation.tilt_correction_gain_per_s = o.tilt_correction_gain_per_s;
  s.tracker.step_heading = o.step_heading_mean != 0 ? apmap::nav::StepHeading::kStepMean
                                                    : apmap::nav::StepHeading::kLatest;
  switch (o.gyro_bias_mode) {
    case APMAP_GYRO_BIAS_OFF:
      s.tracker.gyro_bias.mode = GyroBiasSettings::Mode::kOff;
      break;
    case APMAP_GYRO_BIAS_AUTO:
      s.tracker.gyro_bias.mode = GyroBiasSettings::Mode::kAutoDetect;
      break;
    case APMAP_GYRO_BIAS_FIXED:
      s.tracker.gyro_bias.mode = GyroBiasSettings::Mode::kFixedDuration;
      break;
    default:
      throw std::invalid_argument("gyro_bias_mode");
  }
  s.tracker.gyro_bias.fixed_duration_s = o.gyro_bias_fixed_duration_s;
  s.tracker.error_model.c_m = o.error_c_m;
  s.tracker.error_model.k1_mps = o.error_k1_mps;
  switch (o.heading_source) {
    case APMAP_HEADING_SOURCE_GYRO:
      s.tracker.orientation.heading_source = apmap::nav::HeadingSource::kGyro;
      break;
    case APMAP_HEADING_SOURCE_AHRS:
      s.tracker.orientation.heading_source = apmap::nav::HeadingSource::kAhrs;
      break;
    case APMAP_HEADING_SOURCE_ROTATION_VECTOR:
      s.tracker.orientation.heading_source = apmap::nav::HeadingSource::kRotationVector;
      break;
    default:
      throw std::invalid_argument("heading_source");
  }
  switch (o.heading_reference) {
    case APMAP_HEADING_RELATIVE:
      s.tracker.orientation.heading_reference = apmap::nav::HeadingReference::kRelative;
      break;
    case APMAP_HEADING_ABSOLUTE:
      s.tracker.orientation.heading_reference = apmap::nav::HeadingReference::kAbsolute;
      break;
    case APMAP_HEADING_ABSOLUTE_START:
      s.tracker.orientation.heading_reference = apmap::nav::HeadingReference::kAbsoluteStart;
      break;
    default:
      throw std::invalid_argument("heading_reference");
  }
  if (o.heading_reference != APMAP_HEADING_RELATIVE &&
      o.heading_source == APMAP_HEADING_SOURCE_GYRO) {
    throw std::invalid_argument("an absolute heading_reference needs an absolute heading source");
  }
  s.tracker.orientation.local_rotation_rad = o.local_rotation_rad;
  s.tracker.error_model.k2 = o.error_k2;
  s.Validate();
  return s;
}

template <typename F>
apmap_status Guard(F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return APMAP_ERROR_OUT_OF_MEMORY;
  } catch (const std::invalid_argument&) {
    return APMAP_ERROR_INVALID_ARGUMENT;
  } catch (...) {
    return APMAP_ERROR_INTERNAL;
  }
}

void CopyString(char* dst, std::size_t capacity, const std::string& src) {
  const std::size_t n = std::min(src.size(), capacity - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

template <typename T>
apmap_status Drain(std::deque<T>& queue, T* out, std::size_t capacity, std::size_t* written) {
  if (written == nullptr || (out == nullptr && capacity > 0)) return APMAP_ERROR_NULL_ARGUMENT;
  std::size_t n = 0;
  while (n < capacity && !queue.empty()) {
    out[n++] = queue.front();
    queue.pop_front();
  }
  *written = n;
  return APMAP_OK;
}

}  // namespace

extern "C" {

const char* apmap_status_string(int status) {
  switch (status) {
    case APMAP_OK:
      return "ok";
    case APMAP_ERROR_NULL_ARGUMENT:
      return "null argument";
    case APMAP_ERROR_INVALID_OPTIONS:
      return "invalid options";
    case APMAP_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case APMAP_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case APMAP_ERROR_INTERNAL:
      return "internal error";
  }
  return "unknown status";
}

void apmap_nav_options_default(apmap_nav_options* options) {
  if (options == nullptr) return;
  try {
    *options = apmap_nav_options{};
    Fill(options, NavigatorSettings{});
    options->thesis_step_detector = 0;
  } catch (...) {
  }
}

void apmap_nav_options_thesis(apmap_nav_options* options) {
  if (options == nullptr) return;
  try {
    *options = apmap_nav_options{};
    Fill(options, NavigatorSettings::Thesis());
    options->thesis_step_detector = 1;
  } catch (...) {
  }
}

apmap_status apmap_nav_create(const apmap_nav_options* options, apmap_nav** out) {
  if (out == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  *out = nullptr;
  if (options == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  const apmap_status status = Guard([&]() -> apmap_status {
    NavigatorSettings settings;
    try {
      settings = ToSettings(*options);
    } catch (const std::invalid_argument&) {
      return APMAP_ERROR_INVALID_OPTIONS;
    }
    *out = new apmap_nav(settings);
    return APMAP_OK;
  });
  return status;
}

void apmap_nav_destroy(apmap_nav* nav) { delete nav; }

apmap_status apmap_nav_push_accelerometer(apmap_nav* nav, double t_s, double x, double y,
                                          double z) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] {
    nav->fused.PushAccelerometer(t_s, Eigen::Vector3d(x, y, z));
    return APMAP_OK;
  });
}

apmap_status apmap_nav_push_gyroscope(apmap_nav* nav, double t_s, double x, double y, double z) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] {
    nav->fused.PushGyroscope(t_s, Eigen::Vector3d(x, y, z));
    return APMAP_OK;
  });
}

apmap_status apmap_nav_push_magnetometer(apmap_nav* nav, double t_s, double x, double y, double z) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] {
    nav->fused.PushMagnetometer(t_s, Eigen::Vector3d(x, y, z));
    return APMAP_OK;
  });
}

apmap_status apmap_nav_push_rotation_vector(apmap_nav* nav, double t_s, double x, double y,
                                            double z) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] {
    nav->fused.PushRotationVector(t_s, Eigen::Vector3d(x, y, z));
    return APMAP_OK;
  });
}

apmap_status apmap_nav_push_wifi_scan(apmap_nav* nav, double t_s, size_t count,
                                      const char* const* bssids, const char* const* ssids,
                                      const double* rssi_dbm, const double* freq_mhz) {
  return apmap_nav_push_wifi_scan_aged(nav, t_s, count, bssids, ssids, rssi_dbm, freq_mhz, nullptr);
}

apmap_status apmap_nav_push_wifi_scan_aged(apmap_nav* nav, double t_s, size_t count,
                                           const char* const* bssids, const char* const* ssids,
                                           const double* rssi_dbm, const double* freq_mhz,
                                           const double* age_s) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  if (count > 0 && (bssids == nullptr || rssi_dbm == nullptr)) return APMAP_ERROR_NULL_ARGUMENT;
  if (!std::isfinite(t_s)) return APMAP_ERROR_INVALID_ARGUMENT;
  return Guard([&] {
    apmap::WifiScan scan;
    scan.t_s = t_s;
    scan.observations.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      if (bssids[i] == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
      apmap::WifiObservation obs;
      obs.bssid = Lower(bssids[i]);  // the map's form (ApMap keys are lower-case)
      if (obs.bssid.size() > 31) return APMAP_ERROR_INVALID_ARGUMENT;
      if (ssids != nullptr && ssids[i] != nullptr) obs.ssid = ssids[i];
      obs.rssi_dbm = rssi_dbm[i];
      obs.freq_mhz = freq_mhz != nullptr ? freq_mhz[i] : 0.0;
      if (age_s != nullptr && std::isfinite(age_s[i])) {
        if (age_s[i] < 0.0) return APMAP_ERROR_INVALID_ARGUMENT;
        obs.age_s = age_s[i];
      }
      scan.observations.push_back(std::move(obs));
    }
    nav->scratch.clear();
    nav->fused.PushWifiScan(scan, &nav->scratch);
    for (const apmap::Measurement& m : nav->scratch) {
      apmap_measurement out{};
      out.t_s = m.t_s;
      CopyString(out.bssid, sizeof out.bssid, m.bssid);
      CopyString(out.ssid, sizeof out.ssid, m.ssid);
      out.rssi_dbm = m.rssi_dbm;
      out.freq_mhz = m.freq_mhz;
      out.x_m = m.x_m;
      out.y_m = m.y_m;
      out.e_m = m.e_m;
      nav->measurements.push_back(out);
    }
    return APMAP_OK;
  });
}

apmap_status apmap_nav_get_state(const apmap_nav* nav, apmap_nav_state* out) {
  if (nav == nullptr || out == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] {
    const apmap::nav::TrackerStatus st = nav->navigator().status();
    out->t_s = nav->navigator().tracker().t_latest_s();
    out->x_m = nav->navigator().position_m().x();
    out->y_m = nav->navigator().position_m().y();
    out->heading_rad = nav->navigator().heading_rad();
    out->error_m = nav->navigator().ErrorM();
    out->steps = st.steps;
    out->gyro_bias_found = st.gyro_bias_found ? 1 : 0;
    out->dropped_samples = st.dropped_samples;
    return APMAP_OK;
  });
}

size_t apmap_nav_measurement_count(const apmap_nav* nav) {
  return nav == nullptr ? 0 : nav->measurements.size();
}

apmap_status apmap_nav_read_measurements(apmap_nav* nav, apmap_measurement* out, size_t capacity,
                                         size_t* written) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] { return Drain(nav->measurements, out, capacity, written); });
}

size_t apmap_nav_track_point_count(const apmap_nav* nav) {
  return nav == nullptr ? 0 : nav->points.size();
}

apmap_status apmap_nav_read_track_points(apmap_nav* nav, apmap_track_point* out, size_t capacity,
                                         size_t* written) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] { return Drain(nav->points, out, capacity, written); });
}

void apmap_fusion_options_default(apmap_fusion_options* options) {
  if (options == nullptr) return;
  const apmap::position::ParticleFilterSettings s;
  *options = apmap_fusion_options{};
  options->particles = s.particles;
  options->seed = s.seed;
  options->known_start = 0;
  options->start_floor = 0;
  options->negative_information = s.scan.negative_information ? 1 : 0;
  options->scan_exponent = s.scan_exponent;
}

apmap_status apmap_nav_set_ap_map(apmap_nav* nav, const apmap_map_ap* aps, size_t count,
                                  const apmap_fusion_options* options) {
  if (nav == nullptr || (count > 0 && aps == nullptr)) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&]() -> apmap_status {
    apmap_fusion_options o;
    apmap_fusion_options_default(&o);
    if (options != nullptr) o = *options;
    apmap::position::ParticleFilterSettings settings;
    settings.particles = o.particles;
    settings.seed = o.seed;
    settings.scan_exponent = o.scan_exponent;
    settings.scan.negative_information = o.negative_information != 0;
    try {
      settings.Validate();
    } catch (const std::invalid_argument&) {
      return APMAP_ERROR_INVALID_OPTIONS;
    }
    if (count == 0) {
      nav->fused.StopFusion();
      nav->map.reset();
      nav->fused_points.clear();
      return APMAP_OK;
    }
    std::vector<apmap::position::MapAp> rows;
    rows.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      if (aps[i].bssid == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
      apmap::position::MapAp a;
      a.bssid = Lower(aps[i].bssid);
      if (a.bssid.size() > 31) return APMAP_ERROR_INVALID_ARGUMENT;
      a.x_m = aps[i].x_m;
      a.y_m = aps[i].y_m;
      a.floor = aps[i].floor;
      a.has_floor = aps[i].has_floor != 0;
      a.r95_m = aps[i].r95_m;
      a.c_dbm = aps[i].c_dbm;
      a.n = aps[i].n;
      rows.push_back(std::move(a));
    }
    auto map = std::make_unique<apmap::position::ApMap>(std::move(rows));  // invalid: throws
    // The old filter (referring to the old map) goes first; settings were validated above.
    nav->fused.StopFusion();
    nav->map = std::move(map);
    nav->fused.StartFusion(*nav->map, settings, nullptr, o.known_start != 0, o.start_floor);
    nav->fused_points.clear();
    return APMAP_OK;
  });
}

apmap_status apmap_nav_get_fused_position(const apmap_nav* nav, apmap_fused_position* out) {
  if (nav == nullptr || out == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  if (nav->fused.filter() == nullptr) return APMAP_ERROR_INVALID_ARGUMENT;
  *out = ToFused(nav->fused.filter()->estimate());
  return APMAP_OK;
}

size_t apmap_nav_fused_count(const apmap_nav* nav) {
  return nav == nullptr ? 0 : nav->fused_points.size();
}

apmap_status apmap_nav_read_fused(apmap_nav* nav, apmap_fused_position* out, size_t capacity,
                                  size_t* written) {
  if (nav == nullptr) return APMAP_ERROR_NULL_ARGUMENT;
  return Guard([&] { return Drain(nav->fused_points, out, capacity, written); });
}

}  // extern "C"
