// How a term is evaluated: a term visits its faces or cells and, for each, hands a local kernel (a
// template on the scalar type) the global indices of the unknowns it reads and the rows it adds to. The
// RHS sink evaluates the kernel on doubles; the Jacobian sink on Dual<K> and scatters the partial
// derivatives into a SUNDIALS band matrix.
#pragma once

#include <sundials/sundials_matrix.h>
#include <sunmatrix/sunmatrix_band.h>

#include <array>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "silofill/continuum/pde/dual.hpp"

namespace silofill::continuum::pde {

using Row = std::pair<int, double>;  // (row, coefficient the kernel's value is multiplied by)

struct RhsSink {
  const double* y;
  double* f;

  template <std::size_t K, class Kernel>
  void emit(const std::array<int, K>& cols, Kernel&& kernel, std::initializer_list<Row> rows) {
    std::array<double, K> a;
    for (std::size_t k = 0; k < K; ++k) a[k] = y[cols[k]];
    const double r = kernel(a);
    for (const Row& row : rows) f[row.first] += row.second * r;
  }
  void constant(int row, double c) { f[row] += c; }
};

struct JacobianSink {
  const double* y;
  SUNMatrix J;  // band matrix, bandwidth covering every stencil (Problem::bandwidth)

  template <std::size_t K, class Kernel>
  void emit(const std::array<int, K>& cols, Kernel&& kernel, std::initializer_list<Row> rows) {
    constexpr int n = static_cast<int>(K);
    std::array<Dual<n>, K> a;
    for (std::size_t k = 0; k < K; ++k) a[k] = Dual<n>::seed(y[cols[k]], static_cast<int>(k));
    const Dual<n> r = kernel(a);
    for (const Row& row : rows)
      for (std::size_t k = 0; k < K; ++k)
        if (r.d[k] != 0.0) {
          if (cols[k] - row.first > SM_UBAND_B(J) || row.first - cols[k] > SM_LBAND_B(J))
            throw std::logic_error("JacobianSink: entry outside the band (Problem::bandwidth too small)");
          SM_ELEMENT_B(J, row.first, cols[k]) += row.second * r.d[k];
        }
  }
  void constant(int, double) {}
};

}  // namespace silofill::continuum::pde
