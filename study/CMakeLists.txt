# The study layer (issue 19): the pipelines of the commands that run scenes (run, reproduce, plan, sweep,
# lattice, continuum, calibrate, bench lattice), their checkpoints, output directories and headers, and the
# process model (serial or MPI). Below app/ (the command line), above scene/ and compare/.

file(READ "${PROJECT_SOURCE_DIR}/data/scenes/mixture-small.toml" SILOFILL_RUN_DEFAULT_SCENE_TEXT)
file(READ "${PROJECT_SOURCE_DIR}/data/reference/paper-values.toml" SILOFILL_PAPER_VALUES_TEXT)
file(READ "${PROJECT_SOURCE_DIR}/data/scenes/mono.toml" SILOFILL_SCENE_MONO_TEXT)
file(READ "${PROJECT_SOURCE_DIR}/data/scenes/mixture-A.toml" SILOFILL_SCENE_MIXTURE_A_TEXT)
file(READ "${PROJECT_SOURCE_DIR}/data/scenes/mixture-B.toml" SILOFILL_SCENE_MIXTURE_B_TEXT)
configure_file(src/run_defaults.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/run_defaults.cpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/scenes/mixture-small.toml"
             "${PROJECT_SOURCE_DIR}/data/reference/paper-values.toml" "${PROJECT_SOURCE_DIR}/data/scenes/mono.toml"
             "${PROJECT_SOURCE_DIR}/data/scenes/mixture-A.toml" "${PROJECT_SOURCE_DIR}/data/scenes/mixture-B.toml")
# build_info.cpp is written by the build, not by the configuration (cmake/SilofillBuildInfo.cmake): the
# commit in every output is that of the build.
add_custom_target(silofill_build_info
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/src/build_info.cpp.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp -DPROJECT_VERSION=${PROJECT_VERSION}
          -P "${PROJECT_SOURCE_DIR}/cmake/SilofillBuildInfo.cmake"
  BYPRODUCTS "${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp"
  COMMENT "Recording the git commit of the build"
  VERBATIM)

# The output header and the checkpoint files: what the fuzz bodies need beside the scene format, without
# the commands (so that the fuzz build compiles these alone).
add_library(silofill_study_files STATIC
  "${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp"
  src/output_header.cpp
  src/lattice_checkpoint.cpp
  src/continuum_checkpoint.cpp
)
target_include_directories(silofill_study_files PUBLIC include PRIVATE src)
add_dependencies(silofill_study_files silofill_build_info)
target_link_libraries(silofill_study_files
  PUBLIC silofill::scene silofill::compare
  PRIVATE silofill_warnings tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

add_library(silofill_study_core STATIC
  "${CMAKE_CURRENT_BINARY_DIR}/run_defaults.cpp"
  src/checkpointed_ensemble.cpp
  src/plan.cpp
  src/bench_lattice.cpp
  src/bench_lattice_figure.cpp
  src/bench_lattice_outputs.cpp
  src/bench_lattice_results.cpp
  src/sweep.cpp
  src/sweep_spec.cpp
  src/sweep_results.cpp
  src/sweep_products.cpp
  src/reproduce.cpp
  src/run.cpp
  src/member_table_write.cpp
  src/member_table_read.cpp
  src/reanalysis_record.cpp
  src/saved_run.cpp
  src/compare_run.cpp
  src/analysis_timing.cpp
  src/run_constancy.cpp
  src/run_events.cpp
  src/run_figures.cpp
  src/joint_figures.cpp
  src/run_joint.cpp
  src/run_headlines.cpp
  src/run_references.cpp
  src/run_report.cpp
  src/run_summary.cpp
  src/target_ensemble.cpp
  src/continuum_run.cpp
  src/lattice_run.cpp
  src/calibrate.cpp
  src/run_support.cpp
  src/pile_exchange_law.cpp
  src/support.cpp
  src/output_directory.cpp
)
target_include_directories(silofill_study_core PUBLIC include PRIVATE src)
target_link_libraries(silofill_study_core
  PUBLIC silofill_study_files silofill::compare
  PRIVATE silofill_warnings tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

# Processes (issue 9, study/include/silofill/study/processes.hpp): one file each for one process and for MPI
# ranks. silofill::app (every test, the fuzz bodies, `silofill`) takes the serial one and links no MPI; with
# SILOFILL_MPI the same build also makes `silofill-mpi`, which differs from `silofill` in that file alone.
add_library(silofill_processes_serial STATIC src/processes_serial.cpp)
target_link_libraries(silofill_processes_serial PUBLIC silofill_study_core PRIVATE silofill_warnings)
if(SILOFILL_MPI)
  add_library(silofill_processes_mpi STATIC src/processes_mpi.cpp)
  target_link_libraries(silofill_processes_mpi PUBLIC silofill_study_core MPI::MPI_CXX PRIVATE silofill_warnings)
endif()
