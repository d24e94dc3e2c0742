apmap_add_library(nav SOURCES step_detector.cc DEPS apmap::core)
