// silofill's band matrix and LU (band_solver.hpp) against SUNDIALS's band matrix and SUNLinSol_Band: the
// same factors, pivots and solutions to the bit, over shapes from 1 x 1 to 803 x 803, bandwidths from 0 to
// 5 on either side, matrices that need pivoting and singular ones; and the whole-matrix operations.
#include "silofill/continuum/pde/band_solver.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <random>
#include <vector>

#include "silofill/continuum/pde/serial_vector.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

struct Shape {
  sunindextype n, mu, ml;
};

// Random band entries in [-1, 1]: no diagonal dominance, so the LU pivots. zero_column >= 0 empties that
// column (a singular matrix).
void fill(SUNMatrix A, unsigned seed, sunindextype zero_column = -1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const sunindextype n = SM_COLUMNS_B(A);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = std::max<sunindextype>(0, j - SM_UBAND_B(A));
         i <= std::min<sunindextype>(n - 1, j + SM_LBAND_B(A)); ++i)
      SM_ELEMENT_B(A, i, j) = j == zero_column ? 0.0 : u(rng);
}

void expect_same_storage(SUNMatrix ours, SUNMatrix theirs) {
  ASSERT_EQ(SM_LDATA_B(ours), SM_LDATA_B(theirs));
  for (sunindextype k = 0; k < SM_LDATA_B(ours); ++k)
    EXPECT_EQ(SM_DATA_B(ours)[k], SM_DATA_B(theirs)[k]) << k;
}

class BandSolver : public ::testing::TestWithParam<Shape> {
 protected:
  SundialsContext ctx;
};

TEST_P(BandSolver, FactorsAndSolvesAsSundialsDoesToTheBit) {
  const Shape s = GetParam();
  MatrixPtr ours(new_band_matrix(s.n, s.mu, s.ml, ctx)), theirs(SUNBandMatrix(s.n, s.mu, s.ml, ctx));
  NVectorPtr b(N_VNew_Serial(s.n, ctx)), x_ours(new_serial_vector(s.n, ctx)),
      x_theirs(N_VNew_Serial(s.n, ctx));
  LinearSolverPtr solver_ours(new_band_solver(ours.get(), ctx)),
      solver_theirs(SUNLinSol_Band(b.get(), theirs.get(), ctx));
  ASSERT_NE(solver_ours.get(), nullptr);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    fill(ours.get(), seed);
    fill(theirs.get(), seed);
    ASSERT_EQ(SUNLinSolInitialize(solver_ours.get()), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolInitialize(solver_theirs.get()), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSetup(solver_ours.get(), ours.get()),
              SUNLinSolSetup(solver_theirs.get(), theirs.get()));
    EXPECT_EQ(SUNLinSolLastFlag(solver_ours.get()), SUNLinSolLastFlag(solver_theirs.get()));
    expect_same_storage(ours.get(), theirs.get());  // the factors
    std::mt19937_64 rng(100 + seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (sunindextype i = 0; i < s.n; ++i) NV_Ith_S(b.get(), i) = u(rng);
    ASSERT_EQ(SUNLinSolSolve(solver_ours.get(), ours.get(), x_ours.get(), b.get(), 0.0), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSolve(solver_theirs.get(), theirs.get(), x_theirs.get(), b.get(), 0.0), SUNLS_SUCCESS);
    for (sunindextype i = 0; i < s.n; ++i)
      EXPECT_EQ(NV_Ith_S(x_ours.get(), i), NV_Ith_S(x_theirs.get(), i)) << i;
  }
}

TEST_P(BandSolver, ASingularMatrixIsARecoverableFailureAsInSundials) {
  const Shape s = GetParam();
  MatrixPtr ours(new_band_matrix(s.n, s.mu, s.ml, ctx)), theirs(SUNBandMatrix(s.n, s.mu, s.ml, ctx));
  NVectorPtr b(N_VNew_Serial(s.n, ctx)), x(N_VNew_Serial(s.n, ctx));
  LinearSolverPtr solver_ours(new_band_solver(ours.get(), ctx)),
      solver_theirs(SUNLinSol_Band(b.get(), theirs.get(), ctx));
  const sunindextype column = s.n / 2;
  fill(ours.get(), 7, column);
  fill(theirs.get(), 7, column);
  const int flag = SUNLinSolSetup(solver_ours.get(), ours.get());
  EXPECT_EQ(flag, SUNLS_LUFACT_FAIL);
  EXPECT_EQ(flag, SUNLinSolSetup(solver_theirs.get(), theirs.get()));
  EXPECT_EQ(SUNLinSolLastFlag(solver_ours.get()), SUNLinSolLastFlag(solver_theirs.get()));
  EXPECT_GT(SUNLinSolLastFlag(solver_ours.get()), 0);
  // A failed factorisation is never used.
  N_VConst(1.0, b.get());
  EXPECT_NE(SUNLinSolSolve(solver_ours.get(), ours.get(), x.get(), b.get(), 0.0), SUNLS_SUCCESS);
}

TEST_P(BandSolver, MatrixOperationsAsSundialsAndACloneKeepsThem) {
  const Shape s = GetParam();
  MatrixPtr ours(new_band_matrix(s.n, s.mu, s.ml, ctx)), theirs(SUNBandMatrix(s.n, s.mu, s.ml, ctx));
  fill(ours.get(), 3);
  fill(theirs.get(), 3);
  MatrixPtr copy_ours(SUNMatClone(ours.get())), copy_theirs(SUNMatClone(theirs.get()));
  EXPECT_EQ(copy_ours->ops->scaleaddi, ours->ops->scaleaddi);
  ASSERT_EQ(SUNMatCopy(ours.get(), copy_ours.get()), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatCopy(theirs.get(), copy_theirs.get()), SUNMAT_SUCCESS);
  expect_same_storage(copy_ours.get(), copy_theirs.get());
  ASSERT_EQ(SUNMatScaleAddI(-0.37, copy_ours.get()), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatScaleAddI(-0.37, copy_theirs.get()), SUNMAT_SUCCESS);
  expect_same_storage(copy_ours.get(), copy_theirs.get());
  ASSERT_EQ(SUNMatZero(copy_ours.get()), SUNMAT_SUCCESS);
  for (sunindextype k = 0; k < SM_LDATA_B(copy_ours.get()); ++k)
    EXPECT_EQ(SM_DATA_B(copy_ours.get())[k], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shapes, BandSolver,
                         ::testing::Values(Shape{1, 0, 0}, Shape{2, 1, 1}, Shape{5, 0, 2}, Shape{5, 2, 0},
                                           Shape{50, 1, 3}, Shape{50, 3, 1}, Shape{50, 5, 5},
                                           Shape{803, 4, 4}, Shape{803, 6, 6},
                                           // the windowed solves (band_solve_fixed): the smallest matrix
                                           // that takes one, and every other shape of the dispatch table
                                           Shape{29, 4, 4}, Shape{803, 9, 9}, Shape{300, 15, 15},
                                           Shape{300, 20, 20}));

}  // namespace
}  // namespace silofill::continuum::pde
