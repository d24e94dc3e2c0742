# C API over apmap::fusion (apmap::nav and apmap::position) (apmap_nav.h is plain C). STATIC always; SHARED with
# -DAPMAP_CAPI_SHARED=ON (libapmap_nav.so, C++ runtime linked in as usual).
apmap_add_library(capi
  SOURCES
    apmap_nav.cc
  DEPS apmap::fusion)

option(APMAP_CAPI_SHARED "Also build the C API as a shared library" OFF)
if(APMAP_CAPI_SHARED)
  add_library(apmap_capi_shared SHARED apmap_nav.cc)
  set_target_properties(apmap_capi_shared PROPERTIES OUTPUT_NAME apmap_nav)
  target_include_directories(apmap_capi_shared PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(apmap_capi_shared PRIVATE apmap::fusion apmap_warnings)
endif()
