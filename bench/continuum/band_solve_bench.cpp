// One solve of a factored band system of the size of continuum-mono.toml at N = 400 (800 unknowns,
// bandwidths 4/4, the upwind scheme's): silofill's band solver (band_solver.hpp) against SUNDIALS's own
// SUNLinSol_Band from Debian's build. The matrix is diagonally dominant (so neither pivots: the systems of
// the integrators are I - gamma J), the right-hand side fixed. Argument: 0 = silofill, 1 = SUNDIALS.
//
//   build/release/bench/continuum/band_solve_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <random>

#include "silofill/continuum/pde/band_solver.hpp"
#include "silofill/continuum/pde/serial_vector.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace {

using namespace silofill::continuum;

void BM_BandSolve(benchmark::State& state) {
  constexpr sunindextype n = 800, w = 4;
  SundialsContext ctx;
  const bool sundials = state.range(0) == 1;
  MatrixPtr A(sundials ? SUNBandMatrix(n, w, w, ctx) : pde::new_band_matrix(n, w, w, ctx));
  NVectorPtr b(N_VNew_Serial(n, ctx)), x(N_VNew_Serial(n, ctx));
  LinearSolverPtr LS(sundials ? SUNLinSol_Band(b.get(), A.get(), ctx) : pde::new_band_solver(A.get(), ctx));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = std::max<sunindextype>(0, j - w); i <= std::min<sunindextype>(n - 1, j + w); ++i)
      SM_ELEMENT_B(A.get(), i, j) = i == j ? 10.0 : u(rng);
  for (sunindextype i = 0; i < n; ++i) NV_Ith_S(b.get(), i) = u(rng);
  if (SUNLinSolInitialize(LS.get()) != SUNLS_SUCCESS || SUNLinSolSetup(LS.get(), A.get()) != SUNLS_SUCCESS)
    state.SkipWithError("setup failed");
  for (auto _ : state) {
    SUNLinSolSolve(LS.get(), A.get(), x.get(), b.get(), 0.0);
    benchmark::DoNotOptimize(N_VGetArrayPointer(x.get()));
  }
}
BENCHMARK(BM_BandSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
