# Persistence of the crowdsourcing server (issue 11): the Store interface, its SQLite
# implementation, the schema migrations, API-key hashing (OpenSSL).
find_package(OpenSSL REQUIRED)
apmap_add_library(storage
  SOURCES
    store.cc
    migrations.cc
    key_hash.cc
    sqlite_store.cc
  DEPS apmap::formats SQLite::SQLite3 OpenSSL::Crypto)
