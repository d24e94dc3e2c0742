#!/usr/bin/env python3
"""Writes ipin_walk.txt: a small synthetic IPIN GetSensorData logfile (4 s, 50 Hz IMU, three
WiFi scans, three POSI landmarks, the other record types once or twice, and a few lines that
the reader must skip and count). Deterministic; rerun to regenerate. Values are made up."""
import math

lines = [
    "% LogFile data created by the \"GetSensorData\" App for Android (synthetic apmap fixture)",
    "% Record layouts (one record a line, ';' separated):",
    "% ACCE;AppTimestamp(s);SensorTimestamp(s);Acc_X(m/s^2);Acc_Y(m/s^2);Acc_Z(m/s^2);Accuracy(integer)",
    "% GYRO;AppTimestamp(s);SensorTimestamp(s);Gyr_X(rad/s);Gyr_Y(rad/s);Gyr_Z(rad/s);Accuracy(integer)",
    "% MAGN;AppTimestamp(s);SensorTimestamp(s);Mag_X(uT);Mag_Y(uT);Mag_Z(uT);Accuracy(integer)",
    "% WIFI;AppTimestamp(s);SensorTimeStamp(s);Name_SSID;MAC_BSSID;Frequency;RSS(dBm)",
    "% POSI;Timestamp(s);Counter;Latitude(degrees);Longitude(degrees);floor ID(0,1,2..4);Building ID(0,1,2..3)",
    "% PRES;AppTimestamp(s);SensorTimestamp(s);Pres(mbar);Accuracy(integer)",
    "%",
]
records = []  # (app_time, order, text)
t_sensor0 = 65093.5471
for i in range(200):
    app = 0.0542 + 0.02 * i + (0.0003 if i % 7 == 3 else 0.0)
    sensor = t_sensor0 + 0.02 * i
    phase = 2 * math.pi * 1.8 * 0.02 * i  # ~1.8 steps/s
    ax = -1.01514 + 0.4 * math.sin(phase)
    ay = 8.26000 + 0.9 * math.sin(2 * phase)
    az = 6.21535 + 0.6 * math.cos(phase)
    records.append((app, 0, f"ACCE;{app:.4f};{sensor:.4f};{ax:.5f};{ay:.5f};{az:.5f};3"))
    gx, gy, gz = 0.01 * math.sin(phase), -0.02 * math.cos(phase), 0.15 * math.sin(0.1 * i)
    records.append((app + 0.0011, 1, f"GYRO;{app + 0.0011:.4f};{sensor + 0.0011:.4f};{gx:.5f};{gy:.5f};{gz:.5f};3"))
    if i % 2 == 0:
        mx, my, mz = 21.3 + 0.5 * math.sin(0.05 * i), -4.8, -39.6 + 0.2 * math.cos(0.05 * i)
        records.append((app + 0.0023, 2, f"MAGN;{app + 0.0023:.4f};{sensor + 0.0023:.4f};{mx:.4f};{my:.4f};{mz:.4f};3"))
    if i % 25 == 10:
        records.append((app + 0.005, 3, f"PRES;{app + 0.005:.4f};{sensor + 0.005:.4f};980.{i:02d};3"))
        records.append((app + 0.006, 3, f"AHRS;{app + 0.006:.4f};{sensor + 0.006:.4f};2.1;-0.4;{i * 0.5:.1f};0.01;0.02;0.30;3"))

scans = [
    (0.651, [("SSID2023_0001", "20:23:00:00:00:01", 2437, -60),
             ("SSID2023_0002", "20:23:00:00:00:02", 5180, -71),
             ("", "20:23:00:00:00:03", 2412, -84)]),
    (2.652, [("SSID2023_0001", "20:23:00:00:00:01", 2437, -58),
             ("Cafe;Bar", "20:23:00:00:00:0A", 2462, -77),  # ';' inside the SSID, upper-case MAC
             ("SSID2023_0002", "20:23:00:00:00:02", 5180, -69),
             ("SSID2023_0002", "20:23:00:00:00:02", 5180, -70)]),  # duplicate BSSID: first kept
    (3.647, [("SSID2023_0001", "20:23:00:00:00:01", 2437, -55)]),
]
for app, aps in scans:
    for k, (ssid, mac, freq, rss) in enumerate(aps):
        records.append((app, 4 + k * 0.001, f"WIFI;{app:.3f};{65093.5 + app:.2f};{ssid};{mac};{freq};{rss}"))

posi = [(0.5, 49.461316433032, 11.110964442580), (2.0, 49.461325433032, 11.110984442580),
        (3.9, 49.461334433032, 11.111004442580)]
for k, (t, lat, lon) in enumerate(posi):
    records.append((t, 5, f"POSI;{t:.4f};{k + 1};{lat:.12f};{lon:.12f};0;100"))

records.append((1.1, 6, "GNSS;1.1000;65094.6;49.46132;11.11097;312.0;0.0;25.0;0.0;7;4"))
records.append((1.3, 6, "BLE4;1.3000;iBeacon;C9:34:18:AB:41:02;-81;-59;1;7;FDA50693-A4E2-4FB1-AFCF-C6EB07647825"))
records.append((1.5, 6, "LIGH;1.5000;65095.0;312.5;3"))
records.append((1.6, 6, "PROX;1.6000;65095.1;5.0;3"))
records.append((1.7, 6, "SOUN;1.7000;0.0021;0.042;46.4"))
records.append((1.8, 6, "XYZW;1.8000;1;2;3"))  # a tag this reader does not know: skipped
records.sort(key=lambda r: (r[0], r[1]))
body = [r[2] for r in records]

# Lines the reader must drop and count: an accelerometer sample older than the one before it
# (a late event), a gyroscope sample repeating the previous time, a blank line, a comment.
acce_idx = [i for i, l in enumerate(body) if l.startswith("ACCE;")]
body.insert(acce_idx[50] + 1, "ACCE;0.9000;65094.3929;-1.00000;8.00000;6.00000;3")
gyro_idx = [i for i, l in enumerate(body) if l.startswith("GYRO;")]
body.insert(gyro_idx[80] + 1, body[gyro_idx[80]])
body.insert(len(body) // 2, "")
body.insert(len(body) // 3, "% operator note: turned left at the stairs")
with open("ipin_walk.txt", "w") as f:
    f.write("\n".join(lines + body) + "\n")
