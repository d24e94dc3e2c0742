# Persistence of the crowdsourcing server (issue 11): the Store interface, its SQLite
# implementation, the schema migrations, API-key hashing (OpenSSL).
find_package(OpenSSL REQUIRED)
apmap_add_library(storage
  SOURCES
    store.cc
    migrations.cc
    key_hash.cc
    sqlite_store.cc
    postgres_store.cc
  DEPS apmap::formats SQLite::SQLite3 OpenSSL::Crypto)

# The PostgreSQL store is optional: without libpqxx (Debian libpqxx-dev) it is built as a stub
# whose OpenPostgresStore says so, and `--postgres` exits 2.
option(APMAP_WITH_POSTGRES "Build the PostgreSQL store when libpqxx is found" ON)
if(APMAP_WITH_POSTGRES)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(PQXX IMPORTED_TARGET GLOBAL libpqxx)
  endif()
endif()
if(PQXX_FOUND)
  target_link_libraries(apmap_storage PRIVATE PkgConfig::PQXX)
  target_compile_definitions(apmap_storage PRIVATE APMAP_HAVE_POSTGRES=1)
  message(STATUS "apmap: PostgreSQL store on (libpqxx ${PQXX_VERSION})")
else()
  message(STATUS "apmap: PostgreSQL store off (libpqxx not found or APMAP_WITH_POSTGRES=OFF)")
endif()
