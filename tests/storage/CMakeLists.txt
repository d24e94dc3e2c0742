apmap_add_test(apmap_storage_tests
  SOURCES
    sqlite_store_test.cc
  DEPS apmap::storage SQLite::SQLite3)
