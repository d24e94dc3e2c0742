# `cmake --install <build> [--prefix <dir>]` (docs/architecture.md "Installing"):
#   bin/apmap                                 the command-line program
#   include/apmap/<layer>/*.h                 every layer's headers (C API: apmap/capi/apmap_nav.h)
#   lib/libapmap_<layer>.a                    the layer libraries (static, as the build makes them)
#   lib/cmake/apmap/apmap{Config,ConfigVersion,Targets}.cmake
#                                             find_package(apmap): targets apmap::core, apmap::nav,
#                                             apmap::imu, apmap::radio, apmap::locate,
#                                             apmap::position, apmap::fusion,
#                                             apmap::formats, apmap::capi
#   lib/pkgconfig/apmap.pc, apmap-nav.pc      the C++ layers; the C API alone (plain C callers)
# Every installed file is relocatable: the CMake package and the .pc files find the prefix from
# their own location, so a tree installed with --prefix can be moved.
# tests/consumer/ builds a C and a C++ program against an installed tree (ctest install.consumer).
include(CMakePackageConfigHelpers)

install(TARGETS apmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(APMAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/apmap)
install(EXPORT apmapTargets NAMESPACE apmap:: DESTINATION ${APMAP_CMAKE_DIR})
configure_package_config_file(cmake/install/apmapConfig.cmake.in
  ${PROJECT_BINARY_DIR}/install/apmapConfig.cmake
  INSTALL_DESTINATION ${APMAP_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/install/apmapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/install/apmapConfig.cmake
  ${PROJECT_BINARY_DIR}/install/apmapConfigVersion.cmake DESTINATION ${APMAP_CMAKE_DIR})

# pkg-config. The libraries are static, so `pkg-config --libs` alone must name everything they
# need: the layers in link order (the reverse of the order they were added, which is dependency
# order), their dependencies, and for C callers the C++ runtime (what the C++ compiler links
# implicitly and the C compiler does not: libstdc++, libm with GCC).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "apmap: CMAKE_INSTALL_LIBDIR must be relative to the prefix for the "
    "relocatable .pc files (is ${CMAKE_INSTALL_LIBDIR})")
endif()
# prefix relative to ${pcfiledir} = <prefix>/<libdir>/pkgconfig
string(REGEX REPLACE "[^/]+" ".." APMAP_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

get_property(APMAP_LAYERS GLOBAL PROPERTY APMAP_LAYERS)
list(REVERSE APMAP_LAYERS)
set(APMAP_PC_LAYER_LIBS "")
foreach(layer IN LISTS APMAP_LAYERS)
  if(NOT layer STREQUAL "capi")
    string(APPEND APMAP_PC_LAYER_LIBS " -lapmap_${layer}")
  endif()
endforeach()

set(APMAP_PC_CXX_RUNTIME "")
foreach(lib IN LISTS CMAKE_CXX_IMPLICIT_LINK_LIBRARIES)
  if(NOT lib IN_LIST CMAKE_C_IMPLICIT_LINK_LIBRARIES)
    string(APPEND APMAP_PC_CXX_RUNTIME " -l${lib}")
  endif()
endforeach()
set(APMAP_PC_SANITIZE "")
if(APMAP_SANITIZE)
  set(APMAP_PC_SANITIZE " -fsanitize=address,undefined")  # the libraries are instrumented
endif()

configure_file(cmake/install/apmap.pc.in ${PROJECT_BINARY_DIR}/install/apmap.pc @ONLY)
configure_file(cmake/install/apmap-nav.pc.in ${PROJECT_BINARY_DIR}/install/apmap-nav.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/install/apmap.pc ${PROJECT_BINARY_DIR}/install/apmap-nav.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
