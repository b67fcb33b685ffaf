# Install rules and the CMake package (heliotropeConfig.cmake): the libraries as
# heliotrope::heliotrope and heliotrope::io, their headers under include/heliotrope/ with the
# source tree's paths, the command as bin/heliotrope and the scenarios under
# share/heliotrope/scenarios/.
#   cmake --install build/release --prefix P
# then, in a consumer, find_package(heliotrope REQUIRED) with CMAKE_PREFIX_PATH=P
# (examples/embed).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HELIOTROPE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/heliotrope)

target_include_directories(heliotrope PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS heliotrope EXPORT heliotropeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS heliotrope_io EXPORT heliotropeIoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Every header of the libraries; not the tests' (test/, and testing/, which needs RapidCheck).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/heliotrope/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heliotrope
        FILES_MATCHING PATTERN "*.h"
        PATTERN "test" EXCLUDE
        PATTERN "testing" EXCLUDE)
install(FILES ${HELIOTROPE_GENERATED_DIR}/heliotrope/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heliotrope)

install(EXPORT heliotropeTargets NAMESPACE heliotrope:: DESTINATION ${HELIOTROPE_CMAKE_DIR})
install(EXPORT heliotropeIoTargets NAMESPACE heliotrope:: DESTINATION ${HELIOTROPE_CMAKE_DIR})

# Static libraries need their private link dependencies found by the consumer too.
get_target_property(_heliotrope_type heliotrope TYPE)
if(_heliotrope_type STREQUAL "STATIC_LIBRARY")
  set(HELIOTROPE_STATIC TRUE)
else()
  set(HELIOTROPE_STATIC FALSE)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/heliotropeConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/heliotropeConfig.cmake
                              INSTALL_DESTINATION ${HELIOTROPE_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same MAJOR.MINOR is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/heliotropeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
# FindERFA.cmake beside them: a static build's consumer finds ERFA with it.
install(FILES ${PROJECT_BINARY_DIR}/heliotropeConfig.cmake
              ${PROJECT_BINARY_DIR}/heliotropeConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindERFA.cmake
        DESTINATION ${HELIOTROPE_CMAKE_DIR})

if(HELIOTROPE_BUILD_CLI)
  install(TARGETS heliotrope_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The named configurations, for `heliotrope ... --config P/share/heliotrope/scenarios/F.toml`.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/heliotrope/scenarios
          FILES_MATCHING PATTERN "*.toml")
endif()
