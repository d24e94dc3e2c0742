/* apmap navigation C API: the streaming phone-side navigator of apmap::nav::Navigator
 * (step detection, gyroscope heading, step-and-heading dead reckoning, error estimate e(t, d)
 * and WiFi measurements, thesis Hansson & Tufvesson 2011 §6–§8, §10.1.1) for C callers and
 * foreign-function interfaces.
 *
 * Conventions: SI units (s, m, rad, m/s², rad/s, µT, dBm, MHz). Sensor vectors are in the
 * phone's body frame (Android sensor frame: x right, y up the screen, z out of the screen).
 * Positions are in the local frame (x east-ish, y north-ish, m); the heading is measured
 * counter-clockwise from local north (y), in (−π, π].
 *
 * Errors: every function returns an apmap_status (or is void/const-safe for NULL); no C++
 * exception ever crosses this boundary. A NULL handle or output pointer gives
 * APMAP_ERROR_NULL_ARGUMENT. Each sensor stream must be in time order on its own; an older
 * sample is dropped (not an error) and counted in apmap_nav_state.dropped_samples, as is a
 * physically impossible one (non-finite, beyond ±32 g, ±80 rad/s or ±10 000 µT per axis) and
 * one more than an hour after the latest sample (a clock jump; see core/sensor_limits.h).
 *
 * Memory: pushing a sensor sample allocates nothing; each step and each measurement is
 * queued inside the handle until read (apmap_nav_read_*), so read them regularly.
 *
 * Threads: a handle is not thread-safe; distinct handles are independent.
 */
#ifndef APMAP_CAPI_APMAP_NAV_H_
#define APMAP_CAPI_APMAP_NAV_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A C header: typedef'd structs and snake_case names are the C convention, not C++ style.
 * NOLINTBEGIN(modernize-use-using, readability-identifier-naming) */

typedef enum apmap_status {
  APMAP_OK = 0,
  APMAP_ERROR_NULL_ARGUMENT = 1,    /* a required pointer was NULL */
  APMAP_ERROR_INVALID_OPTIONS = 2,  /* apmap_nav_create: an option is out of range */
  APMAP_ERROR_INVALID_ARGUMENT = 3, /* e.g. a non-finite time, a bssid longer than 31 chars */
  APMAP_ERROR_OUT_OF_MEMORY = 4,
  APMAP_ERROR_INTERNAL = 5 /* an unexpected failure inside the library */
} apmap_status;

/* Static English description of a status ("ok", "null argument", ...); takes an int so any
 * value is defined ("unknown status"). Never NULL. */
const char* apmap_status_string(int status);

typedef enum apmap_step_length_model {
  APMAP_STEP_LENGTH_CONSTANT = 0, /* constant step_length_m (thesis: 0.9 m) */
  APMAP_STEP_LENGTH_WEINBERG = 1  /* K·(a_max − a_min)^¼ with K = weinberg_k */
} apmap_step_length_model;

typedef enum apmap_heading_mode {
  APMAP_HEADING_QUATERNION_YAW = 0, /* thesis §7.1.3 */
  APMAP_HEADING_VERTICAL_RATE = 1   /* gyroscope component along the estimated vertical */
} apmap_heading_mode;

typedef enum apmap_heading_source {
  APMAP_HEADING_SOURCE_GYRO = 0,           /* integrated gyroscope (heading_mode), the default */
  APMAP_HEADING_SOURCE_AHRS = 1,           /* gyroscope + accelerometer + magnetometer, disturbance
                                              rejection (docs/navigation.md) */
  APMAP_HEADING_SOURCE_ROTATION_VECTOR = 2 /* apmap_nav_push_rotation_vector samples */
} apmap_heading_source;

typedef enum apmap_heading_reference {
  APMAP_HEADING_RELATIVE = 0,      /* offset from start_heading_rad (default) */
  APMAP_HEADING_ABSOLUTE = 1,      /* absolute yaw − local_rotation_rad throughout */
  APMAP_HEADING_ABSOLUTE_START = 2 /* absolute at the start, then the gyroscope */
} apmap_heading_reference;

typedef enum apmap_gyro_bias_mode {
  APMAP_GYRO_BIAS_OFF = 0,
  APMAP_GYRO_BIAS_AUTO = 1, /* still period at the start detected from variances */
  APMAP_GYRO_BIAS_FIXED = 2 /* the first gyro_bias_fixed_duration_s are declared still */
} apmap_gyro_bias_mode;

/* Options; fill with apmap_nav_options_default() or apmap_nav_options_thesis() first, then
 * change fields. Ranges are checked by apmap_nav_create. */
typedef struct apmap_nav_options {
  double start_x_m; /* known start position (thesis §8.2), finite */
  double start_y_m;
  double start_heading_rad; /* known start heading, counter-clockwise from north, finite */
  int thesis_step_detector; /* 1: the thesis' step detector exactly (§6.4); 0: apmap's */
  int step_length_model;    /* an apmap_step_length_model (int: any value is checked) */
  double step_length_m;     /* constant model, (0, 3] */
  double weinberg_k;        /* Weinberg K, (0, 5] */
  int heading_mode;         /* an apmap_heading_mode */
  int step_heading_mean;    /* 1: mean heading over each step (default); 0: latest (thesis) */
  double tilt_correction_gain_per_s; /* [0, 10]; 0 = gyroscope only (thesis) */
  int gyro_bias_mode;                /* an apmap_gyro_bias_mode */
  double gyro_bias_fixed_duration_s; /* > 0, for APMAP_GYRO_BIAS_FIXED */
  double error_c_m;                  /* error model e = max(0, c + k1·t + k2·d), thesis §8.4 */
  double error_k1_mps;
  double error_k2;
  /* Appended (issue 10); the fields above keep their offsets. */
  int heading_source;        /* an apmap_heading_source */
  int heading_reference;     /* an apmap_heading_reference; absolute ones need the AHRS or the
                                rotation vector (start_heading_rad is then unused) */
  double local_rotation_rad; /* map north counter-clockwise from magnetic north, finite */
} apmap_nav_options;

/* apmap's recommended defaults (docs/navigation.md). NULL is ignored. */
void apmap_nav_options_default(apmap_nav_options* options);
/* The thesis design: quaternion yaw, no tilt correction, 0.9 m steps, thesis detector. */
void apmap_nav_options_thesis(apmap_nav_options* options);

typedef struct apmap_nav apmap_nav; /* opaque */

/* Creates a navigator. *out is set to NULL on failure. */
apmap_status apmap_nav_create(const apmap_nav_options* options, apmap_nav** out);
/* Destroys a navigator; NULL is ignored. */
void apmap_nav_destroy(apmap_nav* nav);

apmap_status apmap_nav_push_accelerometer(apmap_nav* nav, double t_s, double x_mps2, double y_mps2,
                                          double z_mps2);
apmap_status apmap_nav_push_gyroscope(apmap_nav* nav, double t_s, double x_radps, double y_radps,
                                      double z_radps);
apmap_status apmap_nav_push_magnetometer(apmap_nav* nav, double t_s, double x_ut, double y_ut,
                                         double z_ut);
/* Android TYPE_ROTATION_VECTOR values[0..2] (axis·sin(θ/2), body → east-north-up); used with
 * APMAP_HEADING_SOURCE_ROTATION_VECTOR, otherwise ignored. |v| > 1.001 is dropped and counted. */
apmap_status apmap_nav_push_rotation_vector(apmap_nav* nav, double t_s, double x, double y,
                                            double z);

/* One completed WiFi scan of `count` access points: bssids[i] (required, ≤ 31 chars; ASCII
 * lower-cased, the form of the AP map and of the queued measurements), ssids (may be NULL, or
 * entries NULL: empty), rssi_dbm[i] (required), freq_mhz (may be NULL: 0 = unknown). Each AP
 * becomes one measurement, queued for apmap_nav_read_measurements. count = 0 is allowed (the arrays
 * may then be NULL). */
apmap_status apmap_nav_push_wifi_scan(apmap_nav* nav, double t_s, size_t count,
                                      const char* const* bssids, const char* const* ssids,
                                      const double* rssi_dbm, const double* freq_mhz);

/* The same with each AP's age: age_s[i] ≥ 0 s since the AP was last seen when the scan
 * completed (Android: now − ScanResult.timestamp; may be NULL: all 0; NaN: unknown = 0). With
 * apmap_nav_options_default each is placed where the phone was at t_s − age_s[i] and a repeat
 * of an earlier sighting (a cached scan result) is skipped; apmap_nav_options_thesis places
 * every one at t_s (thesis §10.1.1). A negative age is APMAP_ERROR_INVALID_ARGUMENT. */
apmap_status apmap_nav_push_wifi_scan_aged(apmap_nav* nav, double t_s, size_t count,
                                           const char* const* bssids, const char* const* ssids,
                                           const double* rssi_dbm, const double* freq_mhz,
                                           const double* age_s);

typedef struct apmap_nav_state {
  double t_s; /* latest sample time */
  double x_m; /* dead-reckoned position, local frame */
  double y_m;
  double heading_rad; /* counter-clockwise from north */
  double error_m;     /* e(t − t0, |p − p0|) */
  int64_t steps;
  int gyro_bias_found; /* 1 when a still period at the start gave a gyroscope bias */
  int64_t dropped_samples;
} apmap_nav_state;

apmap_status apmap_nav_get_state(const apmap_nav* nav, apmap_nav_state* out);

/* One measurement m_k = (I_k, R_k, x_k, y_k, e_k) of thesis §10.1.1. */
typedef struct apmap_measurement {
  double t_s;
  char bssid[32];
  char ssid[33];
  double rssi_dbm;
  double freq_mhz;
  double x_m;
  double y_m;
  double e_m;
} apmap_measurement;

/* Number of queued measurements not yet read. 0 for NULL. */
size_t apmap_nav_measurement_count(const apmap_nav* nav);
/* Copies up to `capacity` of the oldest queued measurements to out[] and removes them from
 * the queue; *written receives the number copied. out may be NULL when capacity is 0. */
apmap_status apmap_nav_read_measurements(apmap_nav* nav, apmap_measurement* out, size_t capacity,
                                         size_t* written);

/* One dead-reckoned step (thesis §8.1): the position after it. */
typedef struct apmap_track_point {
  double t_s;
  double x_m;
  double y_m;
  double heading_rad;
  double step_length_m;
  double error_m;
  int64_t step_index; /* 1 for the first step */
} apmap_track_point;

size_t apmap_nav_track_point_count(const apmap_nav* nav);
/* As apmap_nav_read_measurements, for the queued steps. */
apmap_status apmap_nav_read_track_points(apmap_nav* nav, apmap_track_point* out, size_t capacity,
                                         size_t* written);

/* ---- PDR + WiFi fusion with an AP map (issue 10; apmap::position::ParticleFilter) --------
 * After apmap_nav_set_ap_map the handle runs a particle filter (docs/position.md): every step
 * of the navigator moves it, every WiFi scan pushed weights it by the scan's likelihood
 * against the map, and one fused position per step is queued for apmap_nav_read_fused. */

/* One AP of the map, as `apmap locate` writes it (aps.csv). */
typedef struct apmap_map_ap {
  const char* bssid; /* required, ≤ 31 chars, the form the scans use (ASCII case ignored) */
  double x_m;        /* local frame, m, |x|, |y| ≤ 1e5 */
  double y_m;
  int floor;
  int has_floor; /* 0: the AP is on every floor (a map without floor numbers) */
  double r95_m;  /* 95 % position radius, m, > 0; NaN: unknown (15 m) */
  double c_dbm;  /* fitted RSSI at 1 m, dBm; NaN: not fitted (the map's median) */
  double n;      /* fitted path-loss exponent; NaN: not fitted */
} apmap_map_ap;

typedef struct apmap_fusion_options {
  size_t particles;         /* [1, 1e6]; default 2000 */
  uint64_t seed;            /* the same seed and inputs give the same output */
  int known_start;          /* 1: start at the navigator's current position and heading (before the
                               first step: the start of apmap_nav_create's options) with a small
                               spread; 0: unknown start, localised from the first scan with a map
                               AP */
  int start_floor;          /* floor of a known start (maps with floor numbers) */
  int negative_information; /* 1: unheard map APs count as evidence (default 1) */
  double scan_exponent;     /* each scan's likelihood to this power, (0, 1]; default 0.2 */
} apmap_fusion_options;

/* Defaults (unknown start). NULL is ignored. */
void apmap_fusion_options_default(apmap_fusion_options* options);

/* Hands the map to the handle (copied) and (re)starts the filter; steps and scans from now on
 * are fused. options NULL: defaults. APMAP_ERROR_INVALID_ARGUMENT for a NULL/long/duplicate
 * bssid or a position out of range, APMAP_ERROR_INVALID_OPTIONS for options out of range; the
 * handle then keeps its previous map (or none). count = 0 removes the map (no fusion). */
apmap_status apmap_nav_set_ap_map(apmap_nav* nav, const apmap_map_ap* aps, size_t count,
                                  const apmap_fusion_options* options);

typedef struct apmap_fused_position {
  double t_s;
  double x_m; /* weighted mean of the particles, local frame */
  double y_m;
  int floor;
  int has_floor;
  double r95_m;              /* 95 % quantile of the particles' distances from (x, y) */
  double heading_offset_rad; /* estimated error of the navigator's heading (added to it) */
  double step_scale;         /* estimated step-length scale */
  int initialised;           /* 0: unknown start, no scan with a map AP yet (x, y meaningless) */
} apmap_fused_position;

/* The filter's current estimate. APMAP_ERROR_INVALID_ARGUMENT when no map is set. */
apmap_status apmap_nav_get_fused_position(const apmap_nav* nav, apmap_fused_position* out);
/* Queued fused positions, one per step once the filter is initialised. */
size_t apmap_nav_fused_count(const apmap_nav* nav);
apmap_status apmap_nav_read_fused(apmap_nav* nav, apmap_fused_position* out, size_t capacity,
                                  size_t* written);

/* NOLINTEND(modernize-use-using, readability-identifier-naming) */

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* APMAP_CAPI_APMAP_NAV_H_ */
