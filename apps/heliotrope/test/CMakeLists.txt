# apps/heliotrope/test/cli_run.h is included from the source root.
include_directories(${PROJECT_SOURCE_DIR})
heliotrope_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>"
                           HELIOTROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test heliotrope_cli)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)  # reads manifest.json
if(MPI_CXX_FOUND)
  target_compile_definitions(cli_test PRIVATE HELIOTROPE_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
heliotrope_test(cli_errors_test cli_errors_test.cc)
target_compile_definitions(cli_errors_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
add_dependencies(cli_errors_test heliotrope_cli)
heliotrope_test(cli_ephemeris_test cli_ephemeris_test.cc)
target_compile_definitions(cli_ephemeris_test PRIVATE
                           HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
target_link_libraries(cli_ephemeris_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_ephemeris_test heliotrope_cli)
heliotrope_test(cli_campaign_folder_test cli_campaign_folder_test.cc)
target_compile_definitions(cli_campaign_folder_test PRIVATE
                           HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
add_dependencies(cli_campaign_folder_test heliotrope_cli)
if(MPI_CXX_FOUND)
  target_compile_definitions(cli_campaign_folder_test PRIVATE
                             HELIOTROPE_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
heliotrope_test(cli_paper_test cli_paper_test.cc)
target_compile_definitions(cli_paper_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>"
                           HELIOTROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cli_paper_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_paper_test heliotrope_cli)
# The readings' table, from the CLI's summaries source.
heliotrope_test(summaries_test summaries_test.cc)
target_sources(summaries_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/heliotrope/summaries.cc)
heliotrope_test(cli_environment_test cli_environment_test.cc)
target_compile_definitions(cli_environment_test PRIVATE
                           HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
target_link_libraries(cli_environment_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_environment_test heliotrope_cli)
# The sweep's grid, from the CLI's sources.
heliotrope_test(sweep_grid_test sweep_grid_test.cc)
target_sources(sweep_grid_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/heliotrope/sweep_grid.cc)
target_link_libraries(sweep_grid_test PRIVATE heliotrope_io)
heliotrope_test(cli_sweep_test cli_sweep_test.cc)
target_compile_definitions(cli_sweep_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
target_link_libraries(cli_sweep_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_sweep_test heliotrope_cli)
if(MPI_CXX_FOUND)
  target_compile_definitions(cli_sweep_test PRIVATE HELIOTROPE_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
heliotrope_test(cli_albedo_test cli_albedo_test.cc)
target_compile_definitions(cli_albedo_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
target_link_libraries(cli_albedo_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_albedo_test heliotrope_cli)
# plant and fsw over the loopback, with a proxy that damages packets (Debian's python3 and
# pytest; tools/hil/fsw_client.py's packets).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME cli_hil
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli_hil_test.py)
  set_tests_properties(cli_hil PROPERTIES ENVIRONMENT "HELIOTROPE_CLI=$<TARGET_FILE:heliotrope_cli>"
                       TIMEOUT 600)
endif()
if(Python3_FOUND)
  # The replay page in headless Chromium (Debian's chromium, which tools/deps.sh installs).
  add_test(NAME cli_replay
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli_replay_test.py)
  set_tests_properties(cli_replay PROPERTIES ENVIRONMENT
                       "HELIOTROPE_CLI=$<TARGET_FILE:heliotrope_cli>" TIMEOUT 900)
endif()
if(Python3_FOUND)
  # The bench's benchmark script, small, so that it keeps working (its figures: docs/hil.md).
  add_test(NAME hil_bench_runs
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/hil/bench.py
                   --cli $<TARGET_FILE:heliotrope_cli> --cycles 200 --repeats 1
                   --realtime-s 0.5 --speeds 10)
endif()
# The bench's link, from the CLI's sources.
heliotrope_test(hil_link_test hil_link_test.cc)
target_sources(hil_link_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/heliotrope/hil_link.cc
               ${PROJECT_SOURCE_DIR}/apps/heliotrope/common.cc
               ${PROJECT_SOURCE_DIR}/apps/heliotrope/process.cc)
target_link_libraries(hil_link_test PRIVATE heliotrope_io CLI11::CLI11 fmt::fmt)
