cmake_minimum_required(VERSION 3.25)
project(silofill VERSION 0.1.0 LANGUAGES CXX)

# silofill: theory-versus-simulation of granular silo filling.
# Modules: lattice (GMLG engine), continuum (closed forms, R_t solver, SUNDIALS PDEs),
# compare (fits, plots, reports), scene (the scene format), study (the pipelines of the commands), app (the
# `silofill` command line). app -> study -> scene -> compare -> {lattice, continuum}.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SILOFILL_WERROR "Treat warnings as errors" ON)
option(SILOFILL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SILOFILL_BUILD_TESTS "Build the test suite" ON)
option(SILOFILL_BUILD_BENCH "Build the benchmarks" ON)
option(SILOFILL_FUZZ "Build the libFuzzer targets (clang; the preset \"fuzz\")" OFF)
option(SILOFILL_MPI "Share ensembles over MPI ranks (OpenMPI; the preset \"mpi\")" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SilofillDependencies)
include(SilofillWarnings)

if(SILOFILL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SILOFILL_FUZZ needs clang (libFuzzer): configure with the preset \"fuzz\"")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SILOFILL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and git commit, recorded in every output: app/CMakeLists.txt records the commit at every build.

add_subdirectory(lattice)
add_subdirectory(continuum)
add_subdirectory(compare)
add_subdirectory(scene)
add_subdirectory(study)
add_subdirectory(app)
include(SilofillInstall)

if(SILOFILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(SILOFILL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SILOFILL_MPI)
  # The MPI tests (mpirun -np 2 against one process); the preset "mpi" builds only these and silofill.
  enable_testing()
  add_subdirectory(tests/mpi)
endif()
if(SILOFILL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
