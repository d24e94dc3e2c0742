# test parameters (the README's generator values)
update_rate: 100  # [ Hz ]
accelerometer_noise_density: 2.0e-3  # [ m / s^2 / sqrt(Hz) ]
accelerometer_random_walk: 3.0e-5    # [ m / s^3 / sqrt(Hz) ]
gyroscope_noise_density: 1.0e-3      # [ rad / s / sqrt(Hz) ]
gyroscope_random_walk: 2.0e-5        # [ rad / s^2 / sqrt(Hz) ]
