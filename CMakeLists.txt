cmake_minimum_required(VERSION 3.25)
project(heliotrope VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HELIOTROPE_WERROR "Treat compiler warnings as errors" ON)
option(HELIOTROPE_BUILD_TESTS "Build the unit and property tests" ON)
option(HELIOTROPE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HELIOTROPE_BUILD_CLI "Build the heliotrope command" ON)
option(HELIOTROPE_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

# Every dependency is a Debian package, found here, never downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Optional: Debian's libopenmpi-dev, for `mpirun -np K heliotrope campaign`.
find_package(MPI COMPONENTS CXX)

add_library(heliotrope_warnings INTERFACE)
target_compile_options(heliotrope_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${HELIOTROPE_WERROR}>:-Werror>)

add_subdirectory(heliotrope)
if(HELIOTROPE_BUILD_CLI)
  add_subdirectory(apps/heliotrope)
endif()

if(HELIOTROPE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  include(GoogleTest)
  # heliotrope_test(NAME SOURCE): one test binary beside the code it tests.
  function(heliotrope_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE heliotrope heliotrope_warnings GTest::gtest_main
                          rapidcheck rapidcheck_gtest)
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
  if(HELIOTROPE_BUILD_CLI)
    add_subdirectory(apps/heliotrope/test)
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
