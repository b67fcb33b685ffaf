# libFuzzer targets (clang only: the `fuzz` preset builds them with clang++-14, ASan and UBSan).
# Each target has two tests: `<name>.corpus` runs every committed input once (a regression
# test), `<name>.fuzz` fuzzes for HELIOTROPE_FUZZ_SECONDS from that corpus.
# tools/fuzz.sh runs them for longer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HELIOTROPE_BUILD_FUZZ needs clang (libFuzzer): use the fuzz preset")
endif()
set(HELIOTROPE_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the test suite")

function(heliotrope_fuzz name corpus)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "fuzz/fuzz_check.h"
  target_link_libraries(${name} PRIVATE heliotrope_io heliotrope_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${corpus})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name}.corpus COMMAND ${name} -runs=0 ${seeds})
  # New inputs go to the build folder's work corpus; the committed one is only read.
  add_test(NAME ${name}.fuzz
           COMMAND ${name} -max_total_time=${HELIOTROPE_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}- ${work} ${seeds})
  set_tests_properties(${name}.corpus ${name}.fuzz PROPERTIES LABELS fuzz)
endfunction()

heliotrope_fuzz(estimators_fuzz estimators)
heliotrope_fuzz(config_fuzz config)
heliotrope_fuzz(cases_csv_fuzz cases_csv)
heliotrope_fuzz(hil_packets_fuzz hil_packets)
