configure_file(core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/greenpack_version.hpp @ONLY)
# the commit, at every build (greenpack --version, run.json): rewritten only when it changed
add_custom_target(greenpack_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
  COMMENT "greenpack: the build's commit" VERBATIM)
add_library(greenpack
  ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
  core/progress.cpp
  core/process.cpp
  packing/fcc.cpp
  packing/fcc_wedge.cpp
  packing/disorder.cpp
  packing/compression.cpp
  dem/cell_list.cpp
  dem/contact_list.cpp
  dem/system.cpp
  dem/system_forces.cpp
  dem/pair_chunk.cpp
  dem/system_diagnostics.cpp
  dem/relaxation.cpp
  dem/contact_forces.cpp
  dem/fire.cpp
  dem/symmetry.cpp
  dem/unfold.cpp
  perturb/protocol.cpp
  perturb/lammps_relaxation.cpp
  perturb/apparent_force.cpp
  perturb/sliding_record.cpp
  cg/direct.cpp
  cg/fft_stress.cpp
  cg/symmetric_fill.cpp
  cg/field_view.cpp
  analysis/response.cpp
  analysis/response_field.cpp
  analysis/response_scan.cpp
  analysis/dilatation_reference.cpp
  sweep/power_law.cpp
  sweep/collapse.cpp
  sweep/grid.cpp
  sweep/summary.cpp
  sweep/scheduler.cpp
  sweep/guess.cpp
  report/report.cpp
  report/report_helpers.cpp
  report/fig_maps.cpp
  report/fig_profiles.cpp
  report/fig_scan.cpp
  report/fig_power_laws.cpp
  report/fig_phase.cpp
  report/fig_sliding.cpp
  report/fig_collapse.cpp
  report/fig_box_size.cpp
  report/escape.cpp
  perturb/swelling.cpp
  config/config.cpp
  config/config_schema.cpp
  io/checkpoint.cpp
  io/lammps.cpp
  io/lammps_deck.cpp
  io/atomic_file.cpp
  io/json_file.cpp
  io/vtk.cpp
  io/contacts_file.cpp
  io/field_file.cpp
  io/field_npy_read.cpp
  io/csv.cpp
  io/staged_directory.cpp
  io/work_lock.cpp
  io/input_file.cpp
  io/thermo_log.cpp
  records/run_record.cpp
  records/summary_record.cpp
  pipeline/setup.cpp
  pipeline/cg_step.cpp
  pipeline/analysis_step.cpp
  pipeline/run.cpp
  pipeline/state_files.cpp
  pipeline/run_progress.cpp
  pipeline/simulate.cpp
  pipeline/sweep.cpp
  pipeline/cg.cpp
  pipeline/analyze.cpp
  pipeline/export.cpp
  pipeline/convert.cpp
)
target_include_directories(greenpack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(greenpack greenpack_build_commit)
target_link_libraries(greenpack PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP PkgConfig::FFTW3)
