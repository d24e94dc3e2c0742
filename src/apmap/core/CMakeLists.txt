apmap_add_library(core
  SOURCES
    quaternion.cc
    least_squares.cc
  DEPS Eigen3::Eigen)
