# FindERFA: ERFA, the IAU SOFA routines in C (Debian's liberfa-dev), which ships a pkg-config
# file but no CMake package.
#
#   find_package(ERFA [REQUIRED])
#
# defines ERFA_FOUND, ERFA_INCLUDE_DIR, ERFA_LIBRARY, ERFA_VERSION (from pkg-config when it
# is there) and the imported target ERFA::ERFA. Installed beside heliotropeConfig.cmake, for
# a consumer of a static heliotrope.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_ERFA QUIET erfa)
endif()

find_path(ERFA_INCLUDE_DIR NAMES erfa.h HINTS ${PC_ERFA_INCLUDEDIR} ${PC_ERFA_INCLUDE_DIRS})
find_library(ERFA_LIBRARY NAMES erfa HINTS ${PC_ERFA_LIBDIR} ${PC_ERFA_LIBRARY_DIRS})
if(PC_ERFA_VERSION)
  set(ERFA_VERSION ${PC_ERFA_VERSION})
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ERFA REQUIRED_VARS ERFA_LIBRARY ERFA_INCLUDE_DIR
                                  VERSION_VAR ERFA_VERSION)
mark_as_advanced(ERFA_INCLUDE_DIR ERFA_LIBRARY)

if(ERFA_FOUND AND NOT TARGET ERFA::ERFA)
  add_library(ERFA::ERFA UNKNOWN IMPORTED)
  set_target_properties(ERFA::ERFA PROPERTIES IMPORTED_LOCATION "${ERFA_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${ERFA_INCLUDE_DIR}")
  # The static liberfa.a calls libm.
  if(ERFA_LIBRARY MATCHES "\\.a$")
    set_property(TARGET ERFA::ERFA APPEND PROPERTY INTERFACE_LINK_LIBRARIES m)
  endif()
endif()
