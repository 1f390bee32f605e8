#include "silofill/continuum/pde/band_solver.hpp"

#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace silofill::continuum::pde {
namespace {

// ---- the matrix: SUNDIALS's band matrix, its whole-storage operations replaced ----

bool same_shape(SUNMatrix A, SUNMatrix B) {
  return SM_COLUMNS_B(A) == SM_COLUMNS_B(B) && SM_UBAND_B(A) == SM_UBAND_B(B) &&
         SM_LBAND_B(A) == SM_LBAND_B(B) && SM_SUBAND_B(A) == SM_SUBAND_B(B);
}

int zero(SUNMatrix A) {
  std::fill(SM_DATA_B(A), SM_DATA_B(A) + SM_LDATA_B(A), 0.0);
  return SUNMAT_SUCCESS;
}

// B = A. The rows above A's upper band (room for the fill-in) are copied too; no solver reads them before
// it writes them.
int copy(SUNMatrix A, SUNMatrix B) {
  if (!same_shape(A, B)) return SUNMatCopy_Band(A, B);  // SUNDIALS reshapes B
  std::copy(SM_DATA_B(A), SM_DATA_B(A) + SM_LDATA_B(A), SM_DATA_B(B));
  return SUNMAT_SUCCESS;
}

// A = c A + I.
int scale_add_identity(double c, SUNMatrix A) {
  double* a = SM_DATA_B(A);
  std::for_each(a, a + SM_LDATA_B(A), [c](double& x) { x *= c; });
  for (sunindextype j = 0; j < SM_COLUMNS_B(A); ++j) SM_COLUMN_B(A, j)[0] += 1.0;
  return SUNMAT_SUCCESS;
}

void replace_operations(SUNMatrix A);

SUNMatrix clone(SUNMatrix A) {
  SUNMatrix B = SUNMatClone_Band(A);
  if (B) replace_operations(B);
  return B;
}

void replace_operations(SUNMatrix A) {
  A->ops->clone = clone;
  A->ops->zero = zero;
  A->ops->copy = copy;
  A->ops->scaleaddi = scale_add_identity;
}

// ---- the LU: Gaussian elimination with partial pivoting inside the band (LINPACK's dgbfa/dgbsl, the
// algorithm and the arithmetic of SUNDIALS's bandGBTRF/bandGBTRS, so the results are the same to the bit).
// Entry (i, j) of the band sits at column(j)[i - j], column(j) pointing at the diagonal; rows j - s_mu to
// j + ml are stored, s_mu = mu + ml. ----

double* column(SUNMatrix A, sunindextype j) { return SM_COLUMN_B(A, j); }

// Factors A in place; 0, or k + 1 when U(k, k) = 0.
sunindextype band_factor(SUNMatrix A, std::vector<sunindextype>& pivots) {
  const sunindextype n = SM_COLUMNS_B(A), smu = SM_SUBAND_B(A), ml = SM_LBAND_B(A);
  pivots.assign(static_cast<std::size_t>(n), 0);
  // The fill-in room starts empty (it may hold an earlier factorisation's fill-in).
  for (sunindextype j = 0; j < n; ++j) std::fill_n(SM_COLUMN_B(A, j) - smu, smu - SM_UBAND_B(A), 0.0);
  for (sunindextype k = 0; k + 1 < n; ++k) {
    double* ck = column(A, k);
    const sunindextype last_row = std::min(n - 1, k + ml);
    sunindextype l = k;
    double largest = std::abs(ck[0]);
    for (sunindextype i = k + 1; i <= last_row; ++i)
      if (std::abs(ck[i - k]) > largest) {
        l = i;
        largest = std::abs(ck[i - k]);
      }
    pivots[static_cast<std::size_t>(k)] = l;
    if (ck[l - k] == 0.0) return k + 1;
    if (l != k) std::swap(ck[l - k], ck[0]);
    const double mult = -1.0 / ck[0];
    for (sunindextype i = k + 1; i <= last_row; ++i) ck[i - k] *= mult;
    // Row i -= (a(i,k) / a(k,k)) row k for the rows below, in the columns the band reaches.
    const sunindextype last_col = std::min(k + smu, n - 1);
    for (sunindextype j = k + 1; j <= last_col; ++j) {
      double* cj = column(A, j);
      const double a_kj = cj[l - j];
      if (l != k) {
        cj[l - j] = cj[k - j];
        cj[k - j] = a_kj;
      }
      if (a_kj != 0.0)
        for (sunindextype i = k + 1; i <= last_row; ++i) cj[i - j] += a_kj * ck[i - k];
    }
  }
  pivots[static_cast<std::size_t>(n - 1)] = n - 1;
  return column(A, n - 1)[0] == 0.0 ? n : 0;
}

// The loops of SUNDIALS's bandGBTRS, on b with A factored by band_factor: L y = P b from column k on, and
// U x = y from column k down.
void forward_from(SUNMatrix A, const std::vector<sunindextype>& pivots, double* b, sunindextype k) {
  const sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A);
  for (; k + 1 < n; ++k) {
    const sunindextype l = pivots[static_cast<std::size_t>(k)];
    const double mult = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = mult;
    }
    const double* ck = column(A, k);
    const sunindextype last_row = std::min(n - 1, k + ml);
    for (sunindextype i = k + 1; i <= last_row; ++i) b[i] += mult * ck[i - k];
  }
}

void backward_from(SUNMatrix A, double* b, sunindextype k) {
  const sunindextype smu = SM_SUBAND_B(A);
  for (; k >= 0; --k) {
    const double* ck = column(A, k);
    const sunindextype first_row = std::max<sunindextype>(0, k - smu);
    b[k] /= ck[0];
    const double mult = -b[k];
    for (sunindextype i = first_row; i < k; ++i) b[i] += mult * ck[i - k];
  }
}

// b = A^{-1} b.
void band_solve_generic(SUNMatrix A, const std::vector<sunindextype>& pivots, double* b) {
  forward_from(A, pivots, b, 0);
  backward_from(A, b, SM_COLUMNS_B(A) - 1);
}

// The same solve with the bandwidths known at compile time and the rows a column updates held in a window
// of locals, which the compiler keeps in registers: each row's value then passes from one column's update to
// the next without a store and a reload, whose latency bounded the generic loops. Every row receives the same
// operations in the same order, so the results are the same to the bit. Only the columns whose window lies
// inside the matrix go through the window; the first and last few use the generic loops' arithmetic.
template <int ML, int SMU>
void band_solve_fixed(SUNMatrix A, const std::vector<sunindextype>& pivots, double* b) {
  const sunindextype n = SM_COLUMNS_B(A);
  // L y = P b: the window holds rows k ... k + ML.
  double w[ML + 1];
  for (int i = 0; i <= ML; ++i) w[i] = b[i];
  sunindextype k = 0;
  for (; k + ML + 1 < n; ++k) {
    const auto d = static_cast<int>(pivots[static_cast<std::size_t>(k)] - k);
    if (d != 0)
      for (int i = 1; i <= ML; ++i)
        if (i == d) std::swap(w[0], w[i]);
    const double mult = w[0];
    const double* ck = column(A, k);
    for (int i = 1; i <= ML; ++i) w[i] += mult * ck[i];
    b[k] = w[0];
    for (int i = 0; i < ML; ++i) w[i] = w[i + 1];
    w[ML] = b[k + ML + 1];
  }
  for (int i = 0; i <= ML; ++i) b[k + i] = w[i];
  forward_from(A, pivots, b, k);
  // U x = y: the window holds rows k - SMU ... k.
  double u[SMU + 1];
  for (int j = 0; j <= SMU; ++j) u[j] = b[n - 1 - SMU + j];
  k = n - 1;
  for (; k - SMU - 1 >= 0; --k) {
    const double* ck = column(A, k);
    u[SMU] /= ck[0];
    const double mult = -u[SMU];
    for (int j = 0; j < SMU; ++j) u[j] += mult * ck[j - SMU];
    b[k] = u[SMU];
    for (int j = SMU; j > 0; --j) u[j] = u[j - 1];
    u[0] = b[k - SMU - 1];
  }
  for (int j = 0; j <= SMU; ++j) b[k - SMU + j] = u[j];
  backward_from(A, b, k);
}

// The bandwidths of the continuum's systems (Problem::bandwidth, mu = ml: one species 4 or 6, two 6 or 9,
// the matrix closure 15 or 20) get the windowed solve; any other shape, or a matrix too small for its
// window, the generic one.
void band_solve(SUNMatrix A, const std::vector<sunindextype>& pivots, double* b) {
  const sunindextype n = SM_COLUMNS_B(A), smu = SM_SUBAND_B(A), ml = SM_LBAND_B(A);
  using Solve = void (*)(SUNMatrix, const std::vector<sunindextype>&, double*);
  struct Shape {
    sunindextype ml, smu;
    Solve solve;
  };
  static constexpr Shape kShapes[] = {{4, 8, band_solve_fixed<4, 8>},
                                      {6, 12, band_solve_fixed<6, 12>},
                                      {9, 18, band_solve_fixed<9, 18>},
                                      {15, 30, band_solve_fixed<15, 30>},
                                      {20, 40, band_solve_fixed<20, 40>}};
  if (n > 2 * (smu + ml + 2))
    for (const Shape& s : kShapes)
      if (s.ml == ml && s.smu == smu) return s.solve(A, pivots, b);
  band_solve_generic(A, pivots, b);
}

// ---- the solver ----

struct Content {
  std::vector<sunindextype> pivots;
  sunindextype last_flag = 0;
};

Content& content(SUNLinearSolver S) { return *static_cast<Content*>(S->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver S) {
  content(S).last_flag = 0;
  return SUNLS_SUCCESS;
}

int setup(SUNLinearSolver S, SUNMatrix A) {
  Content& c = content(S);
  if (SM_SUBAND_B(A) < SM_UBAND_B(A) + SM_LBAND_B(A)) return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  c.last_flag = band_factor(A, c.pivots);
  return c.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;  // recoverable: a smaller step may help
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double) {
  Content& c = content(S);
  const sunindextype n = SM_COLUMNS_B(A);
  if (c.last_flag != 0 || c.pivots.size() != static_cast<std::size_t>(n))
    return SUNLS_PACKAGE_FAIL_UNREC;  // not factored
  double* xd = N_VGetArrayPointer(x);
  if (x != b) std::copy(N_VGetArrayPointer(b), N_VGetArrayPointer(b) + n, xd);
  band_solve(A, c.pivots, xd);
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) { return content(S).last_flag; }

int space(SUNLinearSolver S, long* real_words, long* int_words) {
  *real_words = 0;
  *int_words = static_cast<long>(content(S).pivots.size()) + 2;
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNMatrix new_band_matrix(sunindextype n, sunindextype mu, sunindextype ml, SUNContext context) {
  SUNMatrix A = SUNBandMatrix(n, mu, ml, context);
  if (A) replace_operations(A);
  return A;
}

SUNLinearSolver new_band_solver(SUNMatrix A, SUNContext context) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_BAND) return nullptr;
  SUNLinearSolver S = SUNLinSolNewEmpty(context);
  if (!S) return nullptr;
  S->content = new (std::nothrow) Content;
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->space = space;
  S->ops->free = free_solver;
  return S;
}

}  // namespace silofill::continuum::pde
