# The core library: sensor model, estimators and the studies built on them.
# Eigen, fmt and ERFA only (fmt and ERFA privately: no public header includes them); no file
# I/O, no command line, no globals. Installed and exported as heliotrope::heliotrope (cmake/install.cmake).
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
  stats/statistics.cc
  sim/parameters.cc
  sim/spacecraft_model.cc
  sim/stages.cc
  sim/observers.cc
  sim/run.cc
  campaign/dispersion.cc
  campaign/runner.cc
  campaign/summary.cc
  estimation/sun_estimate.cc
  estimation/paper_estimator.cc
  estimation/model_estimator.cc
  estimation/model_three_cells.cc
  estimation/cell_isolation.cc
  estimation/wls_estimator.cc
  estimation/tracking_estimator.cc
  estimation/registry.cc
  estimation/consistency.cc
  study/grid.cc
  study/characteristic.cc
  study/error_map.cc
  study/compare.cc
  study/paper_figures.cc
  study/paper_fit.cc
  study/paper_readings.cc
  study/albedo_orbit.cc
  environment/time_scales.cc
  environment/ephemeris.cc
  environment/orbit.cc
  environment/eclipse.cc
  environment/albedo.cc
  environment/environment.cc
  fault/fault.cc
  fault/fdir.cc
  hil/packets.cc
  hil/split.cc
)
add_library(heliotrope::heliotrope ALIAS heliotrope)
target_include_directories(heliotrope PUBLIC $<BUILD_INTERFACE:${HELIOTROPE_INCLUDE_DIR}>
                           $<BUILD_INTERFACE:${HELIOTROPE_GENERATED_DIR}>)
target_compile_features(heliotrope PUBLIC cxx_std_20)
target_link_libraries(heliotrope PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE fmt::fmt ERFA::ERFA $<BUILD_INTERFACE:heliotrope_warnings>)

# Configuration (TOML) and writers: a layer on top of the core. Exported as heliotrope::io;
# toml++ and fmt stay private (no public header includes them).
add_library(heliotrope_io
  io/config.cc
  io/config_builder.cc
  io/config_faults.cc
  io/toml_screen.cc
  io/files.cc
  io/format.cc
  io/json.cc
  io/study_csv.cc
  io/table.cc
  io/recovery.cc
  io/run_json.cc
  io/campaign_json.cc
  io/trace_csv.cc
  io/cases_csv.cc
  io/campaign_store.cc
)
add_library(heliotrope::io ALIAS heliotrope_io)
set_target_properties(heliotrope_io PROPERTIES EXPORT_NAME io)
# nlohmann_json is public: io/json.h hands its documents to the callers.
target_link_libraries(heliotrope_io PUBLIC heliotrope nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt tomlplusplus::tomlplusplus
                      $<BUILD_INTERFACE:heliotrope_warnings>)

# A campaign across the processes of an `mpirun` launch: with MPI when it was found (at the
# top level, for the CLI), otherwise a world of one process. Not installed: the CLI's.
add_library(heliotrope_mpi mpi/world.cc)
target_link_libraries(heliotrope_mpi PUBLIC heliotrope PRIVATE heliotrope_io
                      $<BUILD_INTERFACE:heliotrope_warnings>)
if(MPI_CXX_FOUND)
  target_link_libraries(heliotrope_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(heliotrope_mpi PRIVATE HELIOTROPE_HAVE_MPI=1)
endif()
