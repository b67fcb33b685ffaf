cmake_minimum_required(VERSION 3.25)
project(heliotrope VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# cmake/FindERFA.cmake (ERFA has a pkg-config file but no CMake package).
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Built on its own, heliotrope builds everything and treats warnings as errors; inside another
# project (add_subdirectory, FetchContent) it builds only the libraries, without -Werror.
option(HELIOTROPE_WERROR "Treat compiler warnings as errors" ${PROJECT_IS_TOP_LEVEL})
option(HELIOTROPE_BUILD_TESTS "Build the unit and property tests" ${PROJECT_IS_TOP_LEVEL})
option(HELIOTROPE_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(HELIOTROPE_BUILD_CLI "Build the heliotrope command" ${PROJECT_IS_TOP_LEVEL})
option(HELIOTROPE_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(HELIOTROPE_BUILD_PYTHON
       "Build the Python module where pybind11 and Python 3 are found (not under sanitizers)"
       ${PROJECT_IS_TOP_LEVEL})
option(HELIOTROPE_INSTALL "Generate the install rules and the CMake package"
       ${PROJECT_IS_TOP_LEVEL})

# Every dependency is a Debian package, found here, never downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# ERFA (Debian's liberfa-dev): time scales and the Sun's and the Moon's ephemerides.
find_package(ERFA REQUIRED)
if(HELIOTROPE_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  # Optional: Debian's libopenmpi-dev, for `mpirun -np K heliotrope campaign`.
  find_package(MPI COMPONENTS CXX)
endif()

add_library(heliotrope_warnings INTERFACE)
target_compile_options(heliotrope_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${HELIOTROPE_WERROR}>:-Werror>)

# The libraries' include folder holds only `heliotrope/` (a link to the sources) and the
# generated heliotrope/version.h: `#include "apps/..."` or "fuzz/..." cannot compile in them.
set(HELIOTROPE_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
set(HELIOTROPE_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${HELIOTROPE_INCLUDE_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/heliotrope ${HELIOTROPE_INCLUDE_DIR}/heliotrope SYMBOLIC)
# The version is written once, in project() above.
configure_file(cmake/version.h.in ${HELIOTROPE_GENERATED_DIR}/heliotrope/version.h @ONLY)

add_subdirectory(heliotrope)
if(HELIOTROPE_BUILD_CLI)
  add_subdirectory(apps/heliotrope)
endif()
if(HELIOTROPE_INSTALL)
  include(cmake/install.cmake)
endif()

if(HELIOTROPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  include(GoogleTest)
  # heliotrope_test(NAME SOURCE): one test binary beside the code it tests.
  function(heliotrope_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE heliotrope fmt::fmt heliotrope_warnings
                          GTest::gtest_main rapidcheck rapidcheck_gtest)
    # RapidCheck: 2,000 random cases per property (its default is 100).
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=2000")
  endfunction()
  add_subdirectory(heliotrope/math/test)
  add_subdirectory(heliotrope/core/test)
  add_subdirectory(heliotrope/stats/test)
  add_subdirectory(heliotrope/sensor/test)
  add_subdirectory(heliotrope/estimation/test)
  add_subdirectory(heliotrope/study/test)
  add_subdirectory(heliotrope/dynamics/test)
  add_subdirectory(heliotrope/control/test)
  add_subdirectory(heliotrope/sim/test)
  add_subdirectory(heliotrope/campaign/test)
  add_subdirectory(heliotrope/io/test)
  add_subdirectory(heliotrope/environment/test)
  add_subdirectory(heliotrope/fault/test)
  add_subdirectory(heliotrope/hil/test)
  if(HELIOTROPE_BUILD_CLI)
    add_subdirectory(apps/heliotrope/test)
  endif()
  # The installed package as a consumer sees it: install into a scratch prefix, build
  # examples/embed against it with this build's compiler and flags (so also under the
  # sanitizers), run it and compare its figures with `heliotrope simulate --json`'s.
  if(HELIOTROPE_BUILD_CLI AND HELIOTROPE_INSTALL)
    add_test(NAME embed_example
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                     -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/embed
                     -DWORK_DIR=${PROJECT_BINARY_DIR}/embed_check -DVERSION=${PROJECT_VERSION}
                     "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER}
                     "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                     -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                     -DIPO=${CMAKE_INTERPROCEDURAL_OPTIMIZATION}
                     -P ${PROJECT_SOURCE_DIR}/tools/check_embed.cmake)
    set_tests_properties(embed_example PROPERTIES TIMEOUT 600)
  endif()
endif()

if(HELIOTROPE_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

if(HELIOTROPE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(HELIOTROPE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
