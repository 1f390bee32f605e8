# continuum work-precision benchmarks (issue 4)
