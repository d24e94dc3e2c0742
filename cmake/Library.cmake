# apmap_add_library(<name> SOURCES ... DEPS ...): a layer library apmap_<name> with alias
# apmap::<name>, headers under src/ (#include "apmap/<layer>/<file>.h"), installed as
# lib/libapmap_<name>.a and include/apmap/<name>/*.h and exported as apmap::<name>
# (cmake/Install.cmake). The warning list and the sanitizer flags are build-only usage
# requirements; a sanitizer build's installed libraries ask their consumers to link the
# sanitizer runtimes (their code is instrumented).
include(GNUInstallDirs)

function(apmap_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(apmap_${name} STATIC ${ARG_SOURCES})
  add_library(apmap::${name} ALIAS apmap_${name})
  target_include_directories(apmap_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(apmap_${name}
    PUBLIC ${ARG_DEPS} $<BUILD_INTERFACE:apmap_sanitize>
    PRIVATE $<BUILD_INTERFACE:apmap_warnings>)
  target_compile_features(apmap_${name} PUBLIC cxx_std_20)  # the headers use C++20
  if(APMAP_SANITIZE)
    target_link_options(apmap_${name} INTERFACE
      $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()
  set_target_properties(apmap_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME ${name})

  install(TARGETS apmap_${name} EXPORT apmapTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/apmap/${name}
    FILES_MATCHING PATTERN "*.h")
  set_property(GLOBAL APPEND PROPERTY APMAP_LAYERS ${name})
endfunction()
