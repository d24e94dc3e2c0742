apmap_add_library(radio
  SOURCES
    path_loss.cc
  DEPS apmap::core)
