# MPI ensembles and sweeps (issue 9): `mpirun -np 2|3 silofill-mpi ...` against the serial `silofill`.
include(GoogleTest)
add_executable(mpi_cli_test mpi_cli_test.cpp)
target_link_libraries(mpi_cli_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json silofill_warnings)
target_include_directories(mpi_cli_test PRIVATE "${PROJECT_SOURCE_DIR}/tests/cli")  # run_silofill.hpp
target_compile_definitions(mpi_cli_test PRIVATE
  SILOFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SILOFILL_BINARY="$<TARGET_FILE:silofill>"
  SILOFILL_MPI_BINARY="$<TARGET_FILE:silofill-mpi>" SILOFILL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(mpi_cli_test silofill silofill-mpi)
gtest_discover_tests(mpi_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
