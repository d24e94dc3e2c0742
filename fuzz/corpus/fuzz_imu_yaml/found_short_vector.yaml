apmap_gyroscope_noise_density_xyz: [1, 2]
