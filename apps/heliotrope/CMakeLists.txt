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
  cmd_replay.cc
  replay.cc
  ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cc
)
# The replay page's parts, built into the program: its template and script, and Debian's
# three.js (libjs-three, which tools/deps.sh installs) with its orbit controls.
set(HELIOTROPE_THREE_DIR /usr/share/javascript/three CACHE PATH
    "three.js's folder (Debian's libjs-three): three.min.js and examples/js/controls")
set(replay_assets
    ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.html
    ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.js
    ${HELIOTROPE_THREE_DIR}/three.min.js
    ${HELIOTROPE_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(asset ${replay_assets})
  if(NOT EXISTS ${asset})
    message(FATAL_ERROR "${asset} is missing: the replay page inlines it (Debian's libjs-three; "
                        "tools/deps.sh installs it)")
  endif()
endforeach()
string(REPLACE ";" "|" replay_files "${replay_assets}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cc
          -DNAMES=kPage|kApp|kThree|kControls -DFILES=${replay_files}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/embed.cmake
  DEPENDS ${replay_assets} ${CMAKE_CURRENT_SOURCE_DIR}/replay/embed.cmake
  COMMENT "Embedding the replay page's assets"
  VERBATIM)
set_target_properties(heliotrope_cli PROPERTIES OUTPUT_NAME heliotrope
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The CLI's own headers are included as "apps/heliotrope/..." (the libraries cannot see them).
target_include_directories(heliotrope_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heliotrope_cli PRIVATE heliotrope_io heliotrope_mpi fmt::fmt CLI11::CLI11
                      heliotrope_warnings)
# `report` runs the plot script from the source tree.
target_compile_definitions(heliotrope_cli PRIVATE
                           HELIOTROPE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/report.py")

