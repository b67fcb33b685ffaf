add_executable(heliotrope_cli
  main.cc
  common.cc
  process.cc
  folder_lock.cc
  summaries.cc
  cmd_config.cc
  cmd_currents.cc
  cmd_recover.cc
  cmd_studies.cc
  cmd_simulate.cc
  cmd_campaign.cc
  campaign_run.cc
  cmd_sweep.cc
  sweep_grid.cc
  cmd_compare.cc
  cmd_report.cc
  cmd_reproduce.cc
  cmd_ephemeris.cc
  cmd_environment.cc
  cmd_albedo.cc
  campaign_report.cc
  hil_link.cc
  cmd_hil.cc
)
set_target_properties(heliotrope_cli PROPERTIES OUTPUT_NAME heliotrope
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The CLI's own headers are included as "apps/heliotrope/..." (the libraries cannot see them).
target_include_directories(heliotrope_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heliotrope_cli PRIVATE heliotrope_io heliotrope_mpi fmt::fmt CLI11::CLI11
                      heliotrope_warnings)
# `report` runs the plot script from the source tree.
target_compile_definitions(heliotrope_cli PRIVATE
                           HELIOTROPE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/report.py")

