# PDR + WiFi fusion over whole sensor streams (issue 10): the navigator's steps into the
# particle filter, streaming (fused_navigator.h, the C API's engine) and for recorded logs
# (recorded_walk_fusion.h, behind `apmap position` and `apmap eval-position`).
apmap_add_library(fusion
  SOURCES
    fused_navigator.cc
    recorded_walk_fusion.cc
    floor_plan_matching.cc
  DEPS apmap::nav apmap::position)
