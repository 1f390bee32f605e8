# Benchmarks (Google Benchmark). Speed is measured here, never asserted in tests; figures go to
# docs/performance.md with the command, the machine and the date.
add_executable(rt_solver_bench rt_solver_bench.cpp)
target_link_libraries(rt_solver_bench PRIVATE silofill::continuum benchmark::benchmark fmt::fmt GSL::gsl silofill_warnings)
add_subdirectory(continuum)
add_executable(lattice_bench lattice_bench.cpp)
target_link_libraries(lattice_bench PRIVATE silofill::lattice benchmark::benchmark silofill_warnings)
add_executable(joint_fit_bench joint_fit_bench.cpp)
target_link_libraries(joint_fit_bench PRIVATE silofill::compare benchmark::benchmark silofill_warnings)
