apmap_add_test(apmap_formats_text_tests
  SOURCES
    text_fields_test.cc
  DEPS apmap::formats)
