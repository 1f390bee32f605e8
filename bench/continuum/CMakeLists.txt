# continuum work-precision benchmarks (issue 4)
add_executable(continuum_bench continuum_bench.cpp)
target_link_libraries(continuum_bench PRIVATE silofill::continuum benchmark::benchmark silofill_warnings)
# the band solve alone, silofill's against SUNDIALS's (docs/performance.md)
add_executable(band_solve_bench band_solve_bench.cpp)
target_link_libraries(band_solve_bench PRIVATE silofill::continuum SUNDIALS::sunlinsolband_shared benchmark::benchmark
                                               silofill_warnings)
