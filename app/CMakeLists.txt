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
add_library(silofill_app_files STATIC
  "${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp"
  src/output_header.cpp
  src/lattice_checkpoint.cpp
  src/continuum_checkpoint.cpp
)
target_include_directories(silofill_app_files PUBLIC include PRIVATE src)
add_dependencies(silofill_app_files silofill_build_info)
target_link_libraries(silofill_app_files
  PUBLIC silofill::scene silofill::compare
  PRIVATE silofill_warnings tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

add_library(silofill_app_core
  "${CMAKE_CURRENT_BINARY_DIR}/run_defaults.cpp"
  src/checkpointed_ensemble.cpp
  src/command_check.cpp
  src/command_theory.cpp
  src/command_plan.cpp
  src/command_bench_lattice.cpp
  src/bench_lattice_figure.cpp
  src/bench_lattice_outputs.cpp
  src/bench_lattice_results.cpp
  src/command_sweep.cpp
  src/sweep_spec.cpp
  src/sweep_results.cpp
  src/sweep_products.cpp
  src/command_reproduce.cpp
  src/command_run.cpp
  src/run_constancy.cpp
  src/run_events.cpp
  src/run_figures.cpp
  src/run_headlines.cpp
  src/run_references.cpp
  src/run_report.cpp
  src/run_summary.cpp
  src/command_rt.cpp
  src/command_version.cpp
  src/target_ensemble.cpp
  src/command_continuum.cpp
  src/command_lattice.cpp
  src/command_calibrate.cpp
  src/run_support.cpp
  src/pile_exchange_law.cpp
  src/command_support.cpp
  src/output_directory.cpp
  src/cli.cpp
)
target_include_directories(silofill_app_core PUBLIC include PRIVATE src)
target_link_libraries(silofill_app_core
  PUBLIC silofill_app_files silofill::compare
  PRIVATE silofill_warnings tomlplusplus::tomlplusplus fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

# Processes (issue 9, app/include/silofill/app/processes.hpp): one file each for one process and for MPI
# ranks. silofill::app (every test, the fuzz bodies, `silofill`) is the serial one and links no MPI; with
# SILOFILL_MPI the same build also makes `silofill-mpi`, which differs from `silofill` in that file alone.
add_library(silofill_processes_serial STATIC src/processes_serial.cpp)
target_link_libraries(silofill_processes_serial PUBLIC silofill_app_core PRIVATE silofill_warnings)
add_library(silofill_app INTERFACE)
target_link_libraries(silofill_app INTERFACE silofill_app_core silofill_processes_serial)
add_library(silofill::app ALIAS silofill_app)

add_executable(silofill src/main.cpp)
target_link_libraries(silofill PRIVATE silofill::app silofill_warnings)
set_target_properties(silofill PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

if(SILOFILL_MPI)
  add_library(silofill_processes_mpi STATIC src/processes_mpi.cpp)
  target_link_libraries(silofill_processes_mpi PUBLIC silofill_app_core MPI::MPI_CXX PRIVATE silofill_warnings)
  add_executable(silofill-mpi src/main.cpp)
  target_link_libraries(silofill-mpi PRIVATE silofill_app_core silofill_processes_mpi silofill_warnings)
  set_target_properties(silofill-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
endif()
