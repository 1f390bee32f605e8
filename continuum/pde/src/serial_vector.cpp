#include "silofill/continuum/pde/serial_vector.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

// Each operation does what SUNDIALS's serial vector documents for it (SUNDIALS 6.4 user guide, "Description
// of the NVECTOR operations"); tests/continuum/pde/serial_vector_test.cpp holds every one against
// SUNDIALS's own implementation.
namespace silofill::continuum::pde {
namespace {

sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }
double* data(N_Vector v) { return NV_DATA_S(v); }

// z = a x + b y, rounded as SUNDIALS rounds it: a (x + y) when a = b, a (x - y) when a = -b (every other
// case SUNDIALS singles out rounds as a x + b y does).
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  const sunindextype n = length(z);
  if (a == b)
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  else if (a == -b)
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  else
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void set_const(double c, N_Vector z) { std::fill(data(z), data(z) + length(z), c); }

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = c * xd[i];
}

void abs_value(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, double b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] + b;
}

// The reductions add in index order, as SUNDIALS does: the same sums to the bit.
double dot_prod(N_Vector x, N_Vector y) {
  const double *xd = data(x), *yd = data(y);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

double max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

double wsqr_sum(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = data(x), *wd = data(w), *md = data(id);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i)
    if (md[i] > 0.0) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}

double wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqr_sum(x, w) / static_cast<double>(length(x)));
}

double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wsqr_sum_mask(x, w, id) / static_cast<double>(length(x)));
}

double min_value(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (sunindextype i = 1, n = length(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}

double wl2_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w)); }

double l1_norm(N_Vector x) {
  const double* xd = data(x);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) sum += std::abs(xd[i]);
  return sum;
}

void compare(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

booleantype inv_test(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  bool no_zero = true;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    if (xd[i] == 0.0)
      no_zero = false;
    else
      zd[i] = 1.0 / xd[i];
  }
  return no_zero ? SUNTRUE : SUNFALSE;
}

// m_i = 1 where x_i violates constraint c_i (|c| = 2: x c > 0; |c| = 1: x c >= 0; 0: none), else 0.
booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const double *cd = data(c), *xd = data(x);
  double* md = data(m);
  bool all_met = true;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    const bool violated =
        (std::abs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) || (std::abs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0);
    if (violated) {
      md[i] = 1.0;
      all_met = false;
    }
  }
  return all_met ? SUNTRUE : SUNFALSE;
}

// min over denom_i != 0 of num_i / denom_i; DBL_MAX (SUNDIALS's BIG_REAL) when every denom_i is 0.
double min_quotient(N_Vector num, N_Vector denom) {
  const double *nd = data(num), *dd = data(denom);
  double m = DBL_MAX;
  bool first = true;
  for (sunindextype i = 0, n = length(num); i < n; ++i) {
    if (dd[i] == 0.0) continue;
    m = first ? nd[i] / dd[i] : std::min(m, nd[i] / dd[i]);
    first = false;
  }
  return m;
}

// z = sum_j c_j X_j, added in j order (as SUNDIALS's fallback adds it: z = c_0 X_0, then z += c_j X_j); z may
// be one of the X_j (each entry reads every X_j before it is written).
int linear_combination(int nv, double* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) {
    double sum = c[0] * data(X[0])[i];
    for (int j = 1; j < nv; ++j) sum += c[j] * data(X[j])[i];
    zd[i] = sum;
  }
  return 0;
}

// Z_j = a_j x + Y_j; Z_j may be Y_j.
int scale_add_multi(int nv, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int j = 0; j < nv; ++j) linear_sum(a[j], x, 1.0, Y[j], Z[j]);
  return 0;
}

int dot_prod_multi(int nv, N_Vector x, N_Vector* Y, double* d) {
  for (int j = 0; j < nv; ++j) d[j] = dot_prod(x, Y[j]);
  return 0;
}

void replace_operations(N_Vector_Ops ops) {
  ops->nvlinearsum = linear_sum;
  ops->nvconst = set_const;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = abs_value;
  ops->nvinv = inv;
  ops->nvaddconst = add_const;
  ops->nvdotprod = dot_prod;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwrmsnormmask = wrms_norm_mask;
  ops->nvmin = min_value;
  ops->nvwl2norm = wl2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvcompare = compare;
  ops->nvinvtest = inv_test;
  ops->nvconstrmask = constr_mask;
  ops->nvminquotient = min_quotient;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvdotprodmulti = dot_prod_multi;
  // The local reductions equal the global ones on one process.
  ops->nvdotprodlocal = dot_prod;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = min_value;
  ops->nvl1normlocal = l1_norm;
  ops->nvinvtestlocal = inv_test;
  ops->nvconstrmasklocal = constr_mask;
  ops->nvminquotientlocal = min_quotient;
  ops->nvwsqrsumlocal = wsqr_sum;
  ops->nvwsqrsummasklocal = wsqr_sum_mask;
  // The vector-array operations stay unset: SUNDIALS then loops over the operations above.
}

}  // namespace

N_Vector new_serial_vector(sunindextype n, SUNContext context) {
  N_Vector v = N_VNew_Serial(n, context);
  if (v) replace_operations(v->ops);
  return v;
}

}  // namespace silofill::continuum::pde
