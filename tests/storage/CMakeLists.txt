# The SQLite store's own tests and the Store contract (store_contract_test.cc) on SQLite: always.
apmap_add_test(apmap_storage_tests
  SOURCES
    sqlite_store_test.cc
    store_contract_test.cc
  DEPS apmap::storage SQLite::SQLite3
  PREFIX "storage.")
target_compile_definitions(apmap_storage_tests PRIVATE APMAP_CONTRACT_SQLITE=1)

# The PostgreSQL store's own tests and the Store contract on PostgreSQL, against a throwaway
# cluster (with_pg_cluster.sh: initdb in a temp dir, unix socket only, stopped at the end;
# exit 77 = skipped when the server binaries are absent). One CTest entry for the whole
# binary, since every test needs the cluster's environment.
if(TARGET PkgConfig::PQXX)
  add_executable(apmap_postgres_tests postgres_store_test.cc store_contract_test.cc)
  target_compile_definitions(apmap_postgres_tests PRIVATE APMAP_CONTRACT_POSTGRES=1)
  target_include_directories(apmap_postgres_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(apmap_postgres_tests PRIVATE apmap::storage apmap::server apmap::locate
    PkgConfig::PQXX GTest::gtest GTest::gtest_main apmap_warnings apmap_sanitize)
  add_test(NAME storage.postgres
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_pg_cluster.sh $<TARGET_FILE:apmap_postgres_tests>)
  set_tests_properties(storage.postgres PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The commands end to end on the cluster: keys add / serve --postgres, 3 x `apmap worker --once`,
# the served map against `apmap locate`.
if(TARGET PkgConfig::PQXX AND TARGET apmap)
  add_test(NAME storage.postgres_workers_cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_pg_cluster.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/pg_worker_cli.sh $<TARGET_FILE:apmap>)
  set_tests_properties(storage.postgres_workers_cli PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
