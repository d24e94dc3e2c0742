/* A C program over an installed apmap (tests/consumer/run.sh): the navigation C API through
 * `pkg-config apmap-nav` or find_package(apmap) → apmap::capi. A phone lying flat stands still
 * for 1 s and walks 10 steps north (0.55 s each, 100 Hz); one impossible sample and one WiFi
 * scan of two APs are pushed on the way. Prints what the navigator reports; run.sh compares it
 * with expected_c.txt. Exit 1 on a failed call. */
#include <math.h>
#include <stdio.h>

#include "apmap/capi/apmap_nav.h"

static const double kPi = 3.14159265358979323846;
static const double kG = 9.80665;

/* v rounded to 0.1 for printing, so that -1e-17 prints as 0.0 in every build */
static double Tenths(double v) { return floor(v * 10.0 + 0.5) / 10.0 + 0.0; }

static int Check(apmap_status status, const char* what) {
  if (status != APMAP_OK) {
    fprintf(stderr, "c consumer: %s: %s\n", what, apmap_status_string((int)status));
    return 0;
  }
  return 1;
}

int main(void) {
  apmap_nav_options options;
  apmap_nav_options_default(&options);
  options.step_length_model = APMAP_STEP_LENGTH_CONSTANT;
  options.step_length_m = 0.7;

  apmap_nav_options bad = options;
  apmap_nav* nav = NULL;
  bad.step_length_m = -1.0; /* out of range: refused, an exception caught inside the library */
  printf("bad options: %s\n", apmap_status_string((int)apmap_nav_create(&bad, &nav)));

  if (!Check(apmap_nav_create(&options, &nav), "apmap_nav_create")) return 1;
  double t = 0.0;
  int ok = 1;
  for (int i = 0; i < 100 + 550 && ok; ++i, t += 0.01) {
    const double u = fmod((i - 100) * 0.01, 0.55) / 0.55;
    const double bounce = i < 100 ? 0.0 : 2.5 * sin(2.0 * kPi * u);
    ok = Check(apmap_nav_push_gyroscope(nav, t, 0.0, 0.0, 0.0), "gyroscope") &&
         Check(apmap_nav_push_accelerometer(nav, t, 0.0, 0.0, kG + bounce), "accelerometer");
    if (i == 300) {
      const char* bssids[] = {"aa:bb:cc:dd:ee:01", "aa:bb:cc:dd:ee:02"};
      const double rssi_dbm[] = {-48.0, -71.0};
      ok = ok && Check(apmap_nav_push_wifi_scan(nav, t, 2, bssids, NULL, rssi_dbm, NULL), "scan");
      /* 1e160 m/s² is impossible: dropped and counted, not an error */
      ok = ok && Check(apmap_nav_push_accelerometer(nav, t + 0.005, 1e160, 0.0, kG), "impossible");
    }
  }
  apmap_nav_state state;
  ok = ok && Check(apmap_nav_get_state(nav, &state), "apmap_nav_get_state");
  apmap_measurement measurements[4];
  size_t count = 0;
  ok = ok && Check(apmap_nav_read_measurements(nav, measurements, 4, &count), "read");
  if (ok) {
    printf("steps %lld, position %.1f %.1f m, dropped samples %lld\n", (long long)state.steps,
           Tenths(state.x_m), Tenths(state.y_m), (long long)state.dropped_samples);
    for (size_t k = 0; k < count; ++k) {
      printf("measurement %s %.0f dBm\n", measurements[k].bssid, measurements[k].rssi_dbm);
    }
  }
  apmap_nav_destroy(nav);
  return ok ? 0 : 1;
}
