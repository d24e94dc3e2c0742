apmap_add_test(apmap_radio_tests
  SOURCES
    path_loss_test.cc
  DEPS apmap::radio)
