// silofill's serial N_Vector (serial_vector.hpp) against SUNDIALS's own serial vector, operation by
// operation, to the bit (the same arithmetic in the same order), on data with zeros, both signs and every
// kind of constraint, and with the coefficients SUNDIALS treats apart.
#include "silofill/continuum/pde/serial_vector.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

constexpr sunindextype kN = 803;  // not a multiple of the four partial sums

// The same entries in a silofill vector and in a SUNDIALS vector.
struct Pair {
  NVectorPtr ours, theirs;
  Pair(SUNContext ctx, const std::vector<double>& v)
      : ours(new_serial_vector(kN, ctx)), theirs(N_VNew_Serial(kN, ctx)) {
    for (sunindextype i = 0; i < kN; ++i) NV_Ith_S(ours.get(), i) = NV_Ith_S(theirs.get(), i) = v[i];
  }
};

std::vector<double> random_entries(unsigned seed, bool with_zeros) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<double> v(kN);
  for (double& x : v) x = with_zeros && rng() % 7 == 0 ? 0.0 : u(rng);
  return v;
}

std::vector<double> constraint_entries(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> v(kN);
  for (double& x : v) x = static_cast<double>(static_cast<int>(rng() % 5) - 2);  // -2 ... 2
  return v;
}

void expect_bitwise_equal(N_Vector ours, N_Vector theirs) {
  for (sunindextype i = 0; i < kN; ++i) EXPECT_EQ(NV_Ith_S(ours, i), NV_Ith_S(theirs, i)) << i;
}

void expect_same(double ours, double theirs) { EXPECT_EQ(ours, theirs); }

class SerialVector : public ::testing::Test {
 protected:
  SundialsContext ctx;
  Pair x{ctx, random_entries(1, true)}, y{ctx, random_entries(2, false)}, z{ctx, random_entries(3, false)};
};

TEST_F(SerialVector, ElementWiseOperationsEqualSundialsToTheBit) {
  // a x + b y for the coefficients SUNDIALS's serial vector handles apart (a = b, a = -b, +-1) and others.
  const double coefficients[][2] = {{1.7, -0.3}, {1.7, 1.7},   {1.7, -1.7}, {1.0, 1.0}, {1.0, -1.0},
                                    {-1.0, 1.0}, {-1.0, -1.0}, {1.0, 0.3},  {0.3, 1.0}, {-1.0, 0.3},
                                    {0.3, -1.0}, {0.0, 2.0},   {0.0, 0.0}};
  for (const auto& ab : coefficients) {
    N_VLinearSum(ab[0], x.ours.get(), ab[1], y.ours.get(), z.ours.get());
    N_VLinearSum_Serial(ab[0], x.theirs.get(), ab[1], y.theirs.get(), z.theirs.get());
    expect_bitwise_equal(z.ours.get(), z.theirs.get());
  }
  N_VProd(x.ours.get(), y.ours.get(), z.ours.get());
  N_VProd_Serial(x.theirs.get(), y.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VDiv(x.ours.get(), y.ours.get(), z.ours.get());
  N_VDiv_Serial(x.theirs.get(), y.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VScale(-2.5, y.ours.get(), z.ours.get());
  N_VScale_Serial(-2.5, y.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VAbs(x.ours.get(), z.ours.get());
  N_VAbs_Serial(x.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VInv(y.ours.get(), z.ours.get());
  N_VInv_Serial(y.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VAddConst(x.ours.get(), 0.25, z.ours.get());
  N_VAddConst_Serial(x.theirs.get(), 0.25, z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VCompare(1.0, x.ours.get(), z.ours.get());
  N_VCompare_Serial(1.0, x.theirs.get(), z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  N_VConst(4.5, z.ours.get());
  N_VConst_Serial(4.5, z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
}

TEST_F(SerialVector, AnOperationMayWriteIntoItsInput) {
  N_VLinearSum(2.0, x.ours.get(), 3.0, y.ours.get(), x.ours.get());
  N_VLinearSum_Serial(2.0, x.theirs.get(), 3.0, y.theirs.get(), x.theirs.get());
  expect_bitwise_equal(x.ours.get(), x.theirs.get());
  N_VLinearSum(0.7, x.ours.get(), 1.0, y.ours.get(), y.ours.get());  // SUNDIALS's axpy
  N_VLinearSum_Serial(0.7, x.theirs.get(), 1.0, y.theirs.get(), y.theirs.get());
  expect_bitwise_equal(y.ours.get(), y.theirs.get());
  N_VScale(0.5, y.ours.get(), y.ours.get());
  N_VScale_Serial(0.5, y.theirs.get(), y.theirs.get());
  expect_bitwise_equal(y.ours.get(), y.theirs.get());
}

TEST_F(SerialVector, ReductionsEqualSundialsToTheBit) {
  Pair w{ctx, random_entries(4, false)}, id{ctx, random_entries(5, true)};
  expect_same(N_VDotProd(x.ours.get(), y.ours.get()), N_VDotProd_Serial(x.theirs.get(), y.theirs.get()));
  expect_same(N_VWrmsNorm(x.ours.get(), w.ours.get()), N_VWrmsNorm_Serial(x.theirs.get(), w.theirs.get()));
  expect_same(N_VWrmsNormMask(x.ours.get(), w.ours.get(), id.ours.get()),
              N_VWrmsNormMask_Serial(x.theirs.get(), w.theirs.get(), id.theirs.get()));
  expect_same(N_VWL2Norm(x.ours.get(), w.ours.get()), N_VWL2Norm_Serial(x.theirs.get(), w.theirs.get()));
  expect_same(N_VL1Norm(x.ours.get()), N_VL1Norm_Serial(x.theirs.get()));
  expect_same(N_VWSqrSumLocal(x.ours.get(), w.ours.get()),
              N_VWSqrSumLocal_Serial(x.theirs.get(), w.theirs.get()));
  // The extrema are exact.
  EXPECT_EQ(N_VMaxNorm(x.ours.get()), N_VMaxNorm_Serial(x.theirs.get()));
  EXPECT_EQ(N_VMin(x.ours.get()), N_VMin_Serial(x.theirs.get()));
  EXPECT_EQ(N_VMinQuotient(y.ours.get(), x.ours.get()),
            N_VMinQuotient_Serial(y.theirs.get(), x.theirs.get()));
}

TEST_F(SerialVector, TestsAndMasksEqualSundials) {
  // x has zeros: the inverse test fails and leaves those entries alone.
  N_VConst(7.0, z.ours.get());
  N_VConst_Serial(7.0, z.theirs.get());
  EXPECT_EQ(N_VInvTest(x.ours.get(), z.ours.get()), N_VInvTest_Serial(x.theirs.get(), z.theirs.get()));
  EXPECT_EQ(N_VInvTest(x.ours.get(), z.ours.get()), SUNFALSE);
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  EXPECT_EQ(N_VInvTest(y.ours.get(), z.ours.get()), SUNTRUE);
  // Every kind of constraint (-2, -1, 0, 1, 2) against entries of both signs and zeros.
  Pair c{ctx, constraint_entries(6)};
  EXPECT_EQ(N_VConstrMask(c.ours.get(), x.ours.get(), z.ours.get()),
            N_VConstrMask_Serial(c.theirs.get(), x.theirs.get(), z.theirs.get()));
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  // All met: the positive part of x against "x >= 0".
  N_VAbs(x.ours.get(), y.ours.get());
  N_VConst(1.0, c.ours.get());
  EXPECT_EQ(N_VConstrMask(c.ours.get(), y.ours.get(), z.ours.get()), SUNTRUE);
  // No denominator: SUNDIALS's BIG_REAL.
  N_VConst(0.0, z.ours.get());
  N_VConst_Serial(0.0, z.theirs.get());
  EXPECT_EQ(N_VMinQuotient(x.ours.get(), z.ours.get()),
            N_VMinQuotient_Serial(x.theirs.get(), z.theirs.get()));
}

// SUNDIALS's serial vector leaves its fused operations off, so CVODE computes a linear combination as
// z = c_0 X_0 followed by z = c_j X_j + z (N_VLinearCombination's fallback): the reference here.
void fallback_linear_combination(int nv, double* c, N_Vector* X, N_Vector z) {
  N_VScale_Serial(c[0], X[0], z);
  for (int j = 1; j < nv; ++j) N_VLinearSum_Serial(c[j], X[j], 1.0, z, z);
}

TEST_F(SerialVector, FusedOperationsEqualSundialsFallbackToTheBit) {
  Pair a{ctx, random_entries(7, false)}, b{ctx, random_entries(8, false)};
  double c[3] = {0.5, 0.5, -1.0};
  for (int nv = 1; nv <= 3; ++nv) {
    N_Vector ours[3] = {x.ours.get(), a.ours.get(), b.ours.get()};
    N_Vector theirs[3] = {x.theirs.get(), a.theirs.get(), b.theirs.get()};
    N_VLinearCombination(nv, c, ours, z.ours.get());
    fallback_linear_combination(nv, c, theirs, z.theirs.get());
    expect_bitwise_equal(z.ours.get(), z.theirs.get());
  }
  // Into the first input, as CVODE's predictor does.
  N_Vector ours[3] = {z.ours.get(), a.ours.get(), b.ours.get()};
  N_Vector theirs[3] = {z.theirs.get(), a.theirs.get(), b.theirs.get()};
  N_VLinearCombination(3, c, ours, z.ours.get());
  fallback_linear_combination(3, c, theirs, z.theirs.get());
  expect_bitwise_equal(z.ours.get(), z.theirs.get());
  // Z_j = c_j x + Y_j, in place.
  N_Vector Y_ours[2] = {a.ours.get(), b.ours.get()};
  N_Vector Y_theirs[2] = {a.theirs.get(), b.theirs.get()};
  N_VScaleAddMulti(2, c, x.ours.get(), Y_ours, Y_ours);
  for (int j = 0; j < 2; ++j) N_VLinearSum_Serial(c[j], x.theirs.get(), 1.0, Y_theirs[j], Y_theirs[j]);
  expect_bitwise_equal(a.ours.get(), a.theirs.get());
  expect_bitwise_equal(b.ours.get(), b.theirs.get());
  double d_ours[2], d_theirs[2];
  N_VDotProdMulti(2, x.ours.get(), Y_ours, d_ours);
  for (int j = 0; j < 2; ++j) d_theirs[j] = N_VDotProd_Serial(x.theirs.get(), Y_theirs[j]);
  expect_same(d_ours[0], d_theirs[0]);
  expect_same(d_ours[1], d_theirs[1]);
}

TEST_F(SerialVector, AClonePerformsTheSameOperations) {
  NVectorPtr clone(N_VClone(x.ours.get()));
  ASSERT_NE(clone.get(), nullptr);
  EXPECT_EQ(clone->ops->nvwrmsnorm, x.ours->ops->nvwrmsnorm);
  EXPECT_EQ(clone->ops->nvlinearcombination, x.ours->ops->nvlinearcombination);
  EXPECT_NE(clone->ops->nvwrmsnorm, x.theirs->ops->nvwrmsnorm);
  EXPECT_EQ(N_VGetLength(clone.get()), kN);
}

// The reductions add in index order: the same entries give the same bits wherever they lie in memory (a
// vectorised sum would depend on the alignment).
TEST_F(SerialVector, ReductionsDoNotDependOnTheAlignmentOfTheData) {
  const std::vector<double> v = random_entries(9, false), w = random_entries(10, false);
  std::vector<double> storage(kN + 1), weights(kN + 1);
  NVectorPtr a(new_serial_vector(kN, ctx)), b(new_serial_vector(kN, ctx));
  std::copy(v.begin(), v.end(), N_VGetArrayPointer(a.get()));
  std::copy(w.begin(), w.end(), N_VGetArrayPointer(b.get()));
  const double norm = N_VWrmsNorm(a.get(), b.get()), dot = N_VDotProd(a.get(), b.get());
  double* const own_a = N_VGetArrayPointer(a.get());
  double* const own_b = N_VGetArrayPointer(b.get());
  for (std::size_t shift : {std::size_t{0}, std::size_t{1}}) {
    std::copy(v.begin(), v.end(), storage.begin() + static_cast<long>(shift));
    std::copy(w.begin(), w.end(), weights.begin() + static_cast<long>(shift));
    N_VSetArrayPointer(storage.data() + shift, a.get());
    N_VSetArrayPointer(weights.data() + shift, b.get());
    EXPECT_EQ(N_VWrmsNorm(a.get(), b.get()), norm) << shift;
    EXPECT_EQ(N_VDotProd(a.get(), b.get()), dot) << shift;
  }
  N_VSetArrayPointer(own_a, a.get());  // the vectors free their own data
  N_VSetArrayPointer(own_b, b.get());
}

}  // namespace
}  // namespace silofill::continuum::pde
