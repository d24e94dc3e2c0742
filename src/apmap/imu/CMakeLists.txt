apmap_add_library(imu
  SOURCES
    allan.cc
    chi_squared.cc
  DEPS apmap::core)
