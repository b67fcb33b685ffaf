# Google Benchmark programs: `cmake --build --preset release --target bench_sensor` then run
# ./build/release/bench/bench_sensor (see docs/performance.md).
add_executable(bench_sensor sensor_bench.cc)
target_link_libraries(bench_sensor PRIVATE heliotrope heliotrope_warnings benchmark::benchmark)
add_executable(bench_sim sim_bench.cc)
target_link_libraries(bench_sim PRIVATE heliotrope heliotrope_warnings benchmark::benchmark)
add_executable(bench_campaign campaign_bench.cc)
target_link_libraries(bench_campaign PRIVATE heliotrope heliotrope_io heliotrope_warnings
                      benchmark::benchmark)
# The lunar campaign reads the shipped scenario, as `heliotrope campaign --config` does.
target_compile_definitions(bench_campaign PRIVATE
                           HELIOTROPE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_executable(bench_environment environment_bench.cc)
target_link_libraries(bench_environment PRIVATE heliotrope heliotrope_warnings benchmark::benchmark)
