apmap_add_library(core
  SOURCES
    quaternion.cc
    least_squares.cc
    statistics.cc
    resampler.cc
    butterworth.cc
    golden_section.cc
  DEPS Eigen3::Eigen)
