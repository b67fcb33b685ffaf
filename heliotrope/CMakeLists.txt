# The core library: sensor model, estimators and the studies built on them.
# Eigen and fmt only; no file I/O, no command line, no globals.
add_library(heliotrope
  sensor/pyramid_sensor.cc
  sensor/sensor_errors.cc
  dynamics/rigid_body.cc
  dynamics/thrusters.cc
  dynamics/gyro.cc
  sensor/sensor_mount.cc
  control/cso_guidance.cc
  control/controller.cc
  sim/simulation.cc
  sim/spacecraft_model.cc
  sim/stages.cc
  sim/observers.cc
  sim/run.cc
  campaign/dispersion.cc
  campaign/statistics.cc
  campaign/runner.cc
  campaign/summary.cc
  estimation/sun_estimate.cc
  estimation/paper_estimator.cc
  estimation/model_estimator.cc
  estimation/wls_estimator.cc
  estimation/tracking_estimator.cc
  estimation/registry.cc
  estimation/consistency.cc
  study/characteristic.cc
  study/error_map.cc
  study/compare.cc
)
target_include_directories(heliotrope PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heliotrope PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
                      PRIVATE heliotrope_warnings)

# Configuration (TOML) and writers: a layer on top of the core.
add_library(heliotrope_io
  io/config.cc
  io/files.cc
  io/format.cc
  io/study_csv.cc
  io/trace_csv.cc
  io/cases_csv.cc
)
target_include_directories(heliotrope_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heliotrope_io PUBLIC heliotrope PRIVATE tomlplusplus::tomlplusplus
                      heliotrope_warnings)
