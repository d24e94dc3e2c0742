apmap_add_test(apmap_formats_text_tests
  SOURCES
    text_fields_test.cc
  DEPS apmap::formats)

apmap_add_test(apmap_formats_plot_tests
  SOURCES
    plot_test.cc
  DEPS apmap::formats)
