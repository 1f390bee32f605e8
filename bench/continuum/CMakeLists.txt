# continuum work-precision benchmarks (issue 4)
add_executable(continuum_bench continuum_bench.cpp)
target_link_libraries(continuum_bench PRIVATE silofill::continuum benchmark::benchmark silofill_warnings)
