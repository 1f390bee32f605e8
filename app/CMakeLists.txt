# The command line (issue 19): `silofill`'s options parsed into each command's options (cli.cpp), the
# commands that run no scene study (check, theory, rt, version) and main. Each study is study/'s.
add_library(silofill_app_core STATIC
  src/command_check.cpp
  src/command_theory.cpp
  src/command_rt.cpp
  src/command_version.cpp
  src/command_scenes.cpp
  src/shipped_data.cpp
  src/man_page.cpp
  src/cli.cpp
)
# Where the installed program finds its data (shipped_data.hpp): DATADIR/silofill relative to BINDIR.
file(RELATIVE_PATH SILOFILL_DATA_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/silofill")
set_property(SOURCE src/shipped_data.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SILOFILL_DATA_FROM_BIN="${SILOFILL_DATA_FROM_BIN}")
target_include_directories(silofill_app_core PUBLIC include PRIVATE src)
target_link_libraries(silofill_app_core
  PUBLIC silofill_study_core silofill::scene silofill::compare
  PRIVATE silofill_warnings tomlplusplus::tomlplusplus fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

add_library(silofill_app INTERFACE)
target_link_libraries(silofill_app INTERFACE silofill_app_core silofill_processes_serial)
add_library(silofill::app ALIAS silofill_app)

add_executable(silofill src/main.cpp)
target_link_libraries(silofill PRIVATE silofill::app silofill_warnings)
set_target_properties(silofill PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

if(SILOFILL_MPI)
  add_executable(silofill-mpi src/main.cpp)
  target_link_libraries(silofill-mpi PRIVATE silofill_app_core silofill_processes_mpi silofill_warnings)
  set_target_properties(silofill-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
endif()
