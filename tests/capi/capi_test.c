/* Plain C test of the apmap navigation C API: a synthetic walk (20 steps north, a 90° left
 * turn in place, 10 steps west, phone flat in the hand, 100 Hz) through the navigator, and
 * the error paths (NULL handle and arguments, bad options). Exit 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "apmap/capi/apmap_nav.h"

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

static const double kPi = 3.14159265358979323846;
static const double kG = 9.80665;

/* Pushes one 100 Hz sample pair: vertical bounce b (m/s²) and yaw rate w (rad/s), phone flat. */
static void Push(apmap_nav* nav, double t, double bounce, double yaw_rate) {
  CHECK(apmap_nav_push_gyroscope(nav, t, 0.0, 0.0, yaw_rate) == APMAP_OK);
  CHECK(apmap_nav_push_accelerometer(nav, t, 0.0, 0.0, kG + bounce) == APMAP_OK);
}

/* Walks `steps` steps of period 0.55 s from time *t; returns nothing, advances *t. */
static void Walk(apmap_nav* nav, double* t, int steps) {
  const double period = 0.55;
  const int n = (int)(steps * period * 100.0 + 0.5);
  for (int i = 0; i < n; ++i) {
    const double u = fmod(i * 0.01, period) / period;
    Push(nav, *t, 2.5 * sin(2.0 * kPi * u), 0.0);
    *t += 0.01;
  }
}

static void Stand(apmap_nav* nav, double* t, double duration_s, double turn_rad) {
  const int n = (int)(duration_s * 100.0 + 0.5);
  for (int i = 0; i < n; ++i) {
    const double u = (double)i / n;
    Push(nav, *t, 0.0, turn_rad / duration_s * (1.0 - cos(2.0 * kPi * u)));
    *t += 0.01;
  }
}

static void TestWalk(void) {
  apmap_nav_options options;
  apmap_nav_options_default(&options);
  options.start_x_m = 100.0;
  options.start_y_m = 200.0;
  options.start_heading_rad = 0.0;
  options.step_length_model = APMAP_STEP_LENGTH_CONSTANT;
  options.step_length_m = 0.9;
  apmap_nav* nav = NULL;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_OK);
  if (nav == NULL) return;

  double t = 0.0;
  Stand(nav, &t, 2.0, 0.0);
  Walk(nav, &t, 20);
  Stand(nav, &t, 1.5, 0.5 * kPi);
  Walk(nav, &t, 10);
  Stand(nav, &t, 2.0, 0.0);

  apmap_nav_state state;
  CHECK(apmap_nav_get_state(nav, &state) == APMAP_OK);
  printf("steps %lld  position (%.2f, %.2f)  heading %.2f deg  error %.2f m\n",
         (long long)state.steps, state.x_m, state.y_m, state.heading_rad * 180.0 / kPi,
         state.error_m);
  /* Truth: (100 − 9, 200 + 18). The detector may miss or add one step at each end of a
   * segment: allow ±2 steps per segment (1.8 m). */
  CHECK(state.steps >= 26 && state.steps <= 34);
  CHECK(fabs(state.x_m - 91.0) < 1.9);
  CHECK(fabs(state.y_m - 218.0) < 1.9);
  CHECK(fabs(state.heading_rad - 0.5 * kPi) < 1.0 * kPi / 180.0);
  CHECK(state.gyro_bias_found == 1); /* 2 s still at the start */
  CHECK(state.error_m > 0.0);

  /* Track points: one per step, the last one at the final position. */
  CHECK(apmap_nav_track_point_count(nav) == (size_t)state.steps);
  apmap_track_point points[64];
  size_t got = 0;
  CHECK(apmap_nav_read_track_points(nav, points, 64, &got) == APMAP_OK);
  CHECK(got == (size_t)state.steps);
  if (got > 0) {
    CHECK(fabs(points[got - 1].x_m - state.x_m) < 1e-9);
    CHECK(points[0].step_index == 1);
    CHECK(fabs(points[0].step_length_m - 0.9) < 1e-12);
  }
  CHECK(apmap_nav_track_point_count(nav) == 0);

  /* A WiFi scan: two measurements at the current position. */
  const char* bssids[2] = {"aa:bb:cc:dd:ee:01", "aa:bb:cc:dd:ee:02"};
  const char* ssids[2] = {"lab", NULL};
  const double rssi[2] = {-60.0, -71.0};
  CHECK(apmap_nav_push_wifi_scan(nav, state.t_s, 2, bssids, ssids, rssi, NULL) == APMAP_OK);
  CHECK(apmap_nav_measurement_count(nav) == 2);
  apmap_measurement m[4];
  CHECK(apmap_nav_read_measurements(nav, m, 1, &got) == APMAP_OK && got == 1);
  CHECK(strcmp(m[0].bssid, "aa:bb:cc:dd:ee:01") == 0 && strcmp(m[0].ssid, "lab") == 0);
  CHECK(fabs(m[0].x_m - state.x_m) < 1e-9 && fabs(m[0].y_m - state.y_m) < 1e-9);
  CHECK(fabs(m[0].e_m - state.error_m) < 1e-9);
  CHECK(apmap_nav_read_measurements(nav, m, 4, &got) == APMAP_OK && got == 1);
  CHECK(m[0].rssi_dbm == -71.0 && m[0].ssid[0] == '\0' && m[0].freq_mhz == 0.0);

  /* Aged scans: a cached repeat of ee:01's sighting (same t − age) is skipped; ee:03, seen
   * 0.5 s before this scan completed, is placed at that time. */
  const char* aged_bssids[2] = {"aa:bb:cc:dd:ee:01", "aa:bb:cc:dd:ee:03"};
  const double aged_rssi[2] = {-60.0, -75.0};
  const double ages[2] = {1.0, 0.5};
  CHECK(apmap_nav_push_wifi_scan_aged(nav, state.t_s + 1.0, 2, aged_bssids, NULL, aged_rssi, NULL,
                                      ages) == APMAP_OK);
  CHECK(apmap_nav_read_measurements(nav, m, 4, &got) == APMAP_OK && got == 1);
  CHECK(strcmp(m[0].bssid, "aa:bb:cc:dd:ee:03") == 0);
  CHECK(fabs(m[0].t_s - (state.t_s + 0.5)) < 1e-9);
  const double negative_age[1] = {-1.0};
  CHECK(apmap_nav_push_wifi_scan_aged(nav, state.t_s + 2.0, 1, aged_bssids, NULL, aged_rssi, NULL,
                                      negative_age) == APMAP_ERROR_INVALID_ARGUMENT);

  /* Out-of-order samples are dropped, not errors. */
  CHECK(apmap_nav_push_gyroscope(nav, 0.0, 0.0, 0.0, 1.0) == APMAP_OK);
  apmap_nav_state after;
  CHECK(apmap_nav_get_state(nav, &after) == APMAP_OK);
  CHECK(after.dropped_samples == state.dropped_samples + 1);
  CHECK(after.heading_rad == state.heading_rad);
  apmap_nav_destroy(nav);
}

static void TestErrors(void) {
  apmap_nav_options options;
  apmap_nav_options_default(&options);
  apmap_nav* nav = (apmap_nav*)&options; /* must be overwritten with NULL on failure */
  CHECK(apmap_nav_create(NULL, &nav) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(nav == NULL);
  CHECK(apmap_nav_create(&options, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  options.step_length_m = -1.0;
  nav = (apmap_nav*)&options;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  CHECK(nav == NULL);
  apmap_nav_options_default(&options);
  options.heading_mode = 7;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  apmap_nav_options_default(&options);
  options.start_heading_rad = NAN;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  apmap_nav_options_default(&options);
  CHECK(options.heading_source == APMAP_HEADING_SOURCE_GYRO &&
        options.heading_reference == APMAP_HEADING_RELATIVE);
  options.heading_source = 9;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  apmap_nav_options_default(&options);
  options.heading_reference = APMAP_HEADING_ABSOLUTE; /* needs an absolute source */
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  options.heading_source = APMAP_HEADING_SOURCE_ROTATION_VECTOR;
  options.local_rotation_rad = NAN;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  options.heading_reference = 3;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_ERROR_INVALID_OPTIONS);
  options.heading_reference = APMAP_HEADING_ABSOLUTE;
  CHECK(apmap_nav_push_rotation_vector(NULL, 0.0, 0.0, 0.0, 0.0) == APMAP_ERROR_NULL_ARGUMENT);
  {
    /* Absolute rotation-vector heading: phone flat, turned 0.5 rad from magnetic north, map
     * north 0.1 rad from magnetic north: heading 0.4 rad. */
    options.local_rotation_rad = 0.1;
    apmap_nav* rv = NULL;
    CHECK(apmap_nav_create(&options, &rv) == APMAP_OK);
    CHECK(apmap_nav_push_rotation_vector(rv, 0.0, 0.0, 0.0, sin(0.25)) == APMAP_OK);
    apmap_nav_state st;
    CHECK(apmap_nav_get_state(rv, &st) == APMAP_OK);
    CHECK(fabs(st.heading_rad - 0.4) < 1e-9);
    apmap_nav_destroy(rv);
  }

  CHECK(apmap_nav_push_accelerometer(NULL, 0.0, 0.0, 0.0, 9.8) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_push_gyroscope(NULL, 0.0, 0.0, 0.0, 0.0) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_push_magnetometer(NULL, 0.0, 0.0, 0.0, 0.0) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_push_wifi_scan(NULL, 0.0, 0, NULL, NULL, NULL, NULL) ==
        APMAP_ERROR_NULL_ARGUMENT);
  apmap_nav_state state;
  CHECK(apmap_nav_get_state(NULL, &state) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_measurement_count(NULL) == 0);
  size_t got = 0;
  CHECK(apmap_nav_read_measurements(NULL, NULL, 0, &got) == APMAP_ERROR_NULL_ARGUMENT);
  apmap_nav_destroy(NULL);
  CHECK(strcmp(apmap_status_string(APMAP_OK), "ok") == 0);
  CHECK(apmap_status_string(99) != NULL);

  apmap_nav_options_thesis(&options);
  CHECK(options.heading_mode == APMAP_HEADING_QUATERNION_YAW);
  CHECK(options.tilt_correction_gain_per_s == 0.0 && options.step_length_m == 0.9);
  CHECK(options.step_heading_mean == 0 && options.thesis_step_detector == 1);
  CHECK(apmap_nav_create(&options, &nav) == APMAP_OK && nav != NULL);
  CHECK(apmap_nav_get_state(nav, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  const char* too_long[1] = {"0123456789012345678901234567890123"};
  const double rssi[1] = {-50.0};
  CHECK(apmap_nav_push_wifi_scan(nav, 1.0, 1, too_long, NULL, rssi, NULL) ==
        APMAP_ERROR_INVALID_ARGUMENT);
  CHECK(apmap_nav_push_wifi_scan(nav, 1.0, 1, NULL, NULL, rssi, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_push_wifi_scan(nav, NAN, 0, NULL, NULL, NULL, NULL) ==
        APMAP_ERROR_INVALID_ARGUMENT);
  CHECK(apmap_nav_read_measurements(nav, NULL, 3, &got) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_read_measurements(nav, NULL, 0, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  CHECK(apmap_nav_read_measurements(nav, NULL, 0, &got) == APMAP_OK && got == 0);
  apmap_nav_destroy(nav);
}

/* Fusion: a 3 × 3 grid of APs (15 m apart) around a walk 24 steps north from (100, 200);
 * scans every 2 steps with the log-distance model at the true position (C = −35 dBm, n = 3).
 * The navigator is started 0.3 rad (17°) off, so dead reckoning ends ~6 m west of the truth;
 * the fused position must not. */
static double FusionWalk(int known_start, double* pdr_error_m, size_t* fused_points,
                         apmap_fused_position* final_fix) {
  static const char* kBssids[9] = {"02:00:00:00:00:01", "02:00:00:00:00:02", "02:00:00:00:00:03",
                                   "02:00:00:00:00:04", "02:00:00:00:00:05", "02:00:00:00:00:06",
                                   "02:00:00:00:00:07", "02:00:00:00:00:08", "02:00:00:00:00:09"};
  apmap_map_ap aps[9];
  for (int k = 0; k < 9; ++k) {
    aps[k].bssid = kBssids[k];
    aps[k].x_m = 85.0 + 15.0 * (k % 3);
    aps[k].y_m = 195.0 + 15.0 * (k / 3);
    aps[k].floor = 0;
    aps[k].has_floor = 0;
    aps[k].r95_m = 2.0;
    aps[k].c_dbm = -35.0;
    aps[k].n = 3.0;
  }
  apmap_nav_options options;
  apmap_nav_options_default(&options);
  options.start_x_m = 100.0;
  options.start_y_m = 200.0;
  options.start_heading_rad = 0.3;
  options.step_length_model = APMAP_STEP_LENGTH_CONSTANT;
  options.step_length_m = 0.9;
  apmap_nav* nav = NULL;
  CHECK(apmap_nav_create(&options, &nav) == APMAP_OK);
  if (nav == NULL) return 1e9;
  apmap_fusion_options fusion;
  apmap_fusion_options_default(&fusion);
  fusion.known_start = known_start;
  fusion.particles = 3000;
  CHECK(apmap_nav_set_ap_map(nav, aps, 9, &fusion) == APMAP_OK);
  double t = 0.0;
  Stand(nav, &t, 2.0, 0.0);
  apmap_nav_state state;
  for (int chunk = 0; chunk < 12; ++chunk) {
    Walk(nav, &t, 2);
    CHECK(apmap_nav_get_state(nav, &state) == APMAP_OK);
    const double true_y = 200.0 + 0.9 * (double)state.steps;
    double rssi[9];
    for (int k = 0; k < 9; ++k) {
      const double dx = 100.0 - aps[k].x_m, dy = true_y - aps[k].y_m;
      rssi[k] = floor(-35.0 - 15.0 * log10(dx * dx + dy * dy + 1.0) + 0.5);
    }
    CHECK(apmap_nav_push_wifi_scan(nav, t, 9, kBssids, NULL, rssi, NULL) == APMAP_OK);
  }
  CHECK(apmap_nav_get_state(nav, &state) == APMAP_OK);
  const double true_y = 200.0 + 0.9 * (double)state.steps;
  *pdr_error_m = hypot(state.x_m - 100.0, state.y_m - true_y);
  CHECK(apmap_nav_get_fused_position(nav, final_fix) == APMAP_OK);
  *fused_points = apmap_nav_fused_count(nav);
  apmap_fused_position queued[64];
  size_t got = 0;
  CHECK(apmap_nav_read_fused(nav, queued, 64, &got) == APMAP_OK && got == *fused_points);
  CHECK(apmap_nav_fused_count(nav) == 0);
  if (got > 0) CHECK(queued[got - 1].x_m == final_fix->x_m || queued[got - 1].t_s < final_fix->t_s);
  /* Removing the map stops the fusion. */
  CHECK(apmap_nav_set_ap_map(nav, NULL, 0, NULL) == APMAP_OK);
  apmap_fused_position none;
  CHECK(apmap_nav_get_fused_position(nav, &none) == APMAP_ERROR_INVALID_ARGUMENT);
  const double error = hypot(final_fix->x_m - 100.0, final_fix->y_m - true_y);
  apmap_nav_destroy(nav);
  return error;
}

static void TestFusion(void) {
  double pdr_error = 0.0;
  size_t points = 0;
  apmap_fused_position fix;
  const double known = FusionWalk(1, &pdr_error, &points, &fix);
  printf("fusion, known start: error %.2f m (dead reckoning %.2f m), r95 %.2f m, %zu points\n",
         known, pdr_error, fix.r95_m, points);
  CHECK(pdr_error > 5.0);
  CHECK(known < 0.5 * pdr_error); /* 12 scans at β = 0.2 against a 17° heading error */
  CHECK(fix.initialised == 1 && fix.r95_m > 0.0 && fix.r95_m < 10.0);
  CHECK(points >= 20 && points <= 28); /* one per step */
  CHECK(fabs(fix.heading_offset_rad + 0.3) < 0.15);
  const double unknown = FusionWalk(0, &pdr_error, &points, &fix);
  printf("fusion, unknown start: error %.2f m, r95 %.2f m, %zu points\n", unknown, fix.r95_m,
         points);
  CHECK(unknown < 3.0);
  CHECK(fix.initialised == 1);

  apmap_nav* nav = NULL;
  CHECK(apmap_nav_create(NULL, &nav) == APMAP_ERROR_NULL_ARGUMENT);
  apmap_nav_options options;
  apmap_nav_options_default(&options);
  CHECK(apmap_nav_create(&options, &nav) == APMAP_OK);
  apmap_map_ap bad = {NULL, 0.0, 0.0, 0, 0, NAN, NAN, NAN};
  CHECK(apmap_nav_set_ap_map(nav, &bad, 1, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  bad.bssid = "02:00:00:00:00:01";
  bad.x_m = 1e9;
  CHECK(apmap_nav_set_ap_map(nav, &bad, 1, NULL) == APMAP_ERROR_INVALID_ARGUMENT);
  bad.x_m = 0.0;
  apmap_fusion_options fusion;
  apmap_fusion_options_default(&fusion);
  fusion.particles = 0;
  CHECK(apmap_nav_set_ap_map(nav, &bad, 1, &fusion) == APMAP_ERROR_INVALID_OPTIONS);
  CHECK(apmap_nav_set_ap_map(NULL, &bad, 1, NULL) == APMAP_ERROR_NULL_ARGUMENT);
  apmap_fused_position none;
  CHECK(apmap_nav_get_fused_position(nav, &none) == APMAP_ERROR_INVALID_ARGUMENT);
  CHECK(apmap_nav_set_ap_map(nav, &bad, 1, NULL) == APMAP_OK);
  CHECK(apmap_nav_get_fused_position(nav, &none) == APMAP_OK && none.initialised == 0);
  apmap_nav_destroy(nav);
}

int main(void) {
  TestWalk();
  TestErrors();
  TestFusion();
  if (failures != 0) fprintf(stderr, "%d checks failed\n", failures);
  return failures == 0 ? 0 : 1;
}
