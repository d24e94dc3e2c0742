# IMU noise parameters written by apmap allan (Kalibr imu.yaml keys + apmap_* keys).
# Continuous-time densities: per-sample white sigma = noise_density * sqrt(update_rate),
# per-sample bias step = random_walk / sqrt(update_rate). See docs/imu.md.
rostopic: /imu0
update_rate: 100  # [ Hz ]
gyroscope_noise_density: 0.001002688199  # [ rad / s / sqrt(Hz) ] white noise N, largest axis
gyroscope_random_walk: 2.186536714e-05  # [ rad / s^2 / sqrt(Hz) ] bias random walk K, largest axis
apmap_gyroscope_noise_density_xyz: [0.001002688199, 0, 0]  # [ rad / s / sqrt(Hz) ]
apmap_gyroscope_random_walk_xyz: [2.186536714e-05, 0, 0]  # [ rad / s^2 / sqrt(Hz) ]
apmap_gyroscope_bias_instability_xyz: [0.0002504370451, 0, 0]  # [ rad / s ] IEEE: Allan minimum / 0.664
apmap_gyroscope_allan_minimum_xyz: [0.0001663609389, 0, 0]  # [ rad / s ] raw minimum (thesis §3.2.1)
apmap_gyroscope_tau_at_minimum_s_xyz: [81.92, 0, 0]  # [ s ]
