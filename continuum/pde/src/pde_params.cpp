#include "silofill/continuum/pde/pde_params.hpp"

#include <array>
#include <utility>

namespace silofill::continuum::pde {
namespace {

template <class E, std::size_t n>
using Names = std::array<std::pair<E, std::string_view>, n>;

constexpr Names<Grid, 2> kGrid{{{Grid::uniform, "uniform"}, {Grid::geometric, "geometric"}}};
constexpr Names<Scheme, 2> kScheme{{{Scheme::upwind, "upwind"}, {Scheme::muscl, "muscl"}}};
constexpr Names<Integrator, 3> kIntegrator{{{Integrator::cvode_bdf, "cvode-bdf"},
                                            {Integrator::arkode_imex, "arkode-imex"},
                                            {Integrator::arkode_erk, "arkode-erk"}}};
constexpr Names<Advection, 2> kAdvection{
    {{Advection::conservative, "conservative"}, {Advection::nonconservative, "nonconservative"}}};
constexpr Names<Positivity, 2> kPositivity{
    {{Positivity::constraint, "constraint"}, {Positivity::fluxes, "fluxes"}}};
constexpr Names<Exchange, 2> kExchange{{{Exchange::dynamic, "dynamic"}, {Exchange::pinned, "pinned"}}};
constexpr Names<Closure, 3> kClosure{{{Closure::A, "A"}, {Closure::B, "B"}, {Closure::matrix, "matrix"}}};
constexpr Names<Method, 2> kMethod{{{Method::transient, "transient"}, {Method::newton, "newton"}}};

template <class E, std::size_t n>
std::string_view name_of(const Names<E, n>& names, E e) {
  for (const auto& [k, v] : names)
    if (k == e) return v;
  return "?";
}
template <class E, std::size_t n>
std::optional<E> parse(const Names<E, n>& names, std::string_view s) {
  for (const auto& [k, v] : names)
    if (v == s) return k;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(Grid e) { return name_of(kGrid, e); }
std::string_view to_string(Scheme e) { return name_of(kScheme, e); }
std::string_view to_string(Integrator e) { return name_of(kIntegrator, e); }
std::string_view to_string(Advection e) { return name_of(kAdvection, e); }
std::string_view to_string(Positivity e) { return name_of(kPositivity, e); }
std::string_view to_string(Exchange e) { return name_of(kExchange, e); }
std::string_view to_string(Closure e) { return name_of(kClosure, e); }
std::string_view to_string(Method e) { return name_of(kMethod, e); }
std::optional<Grid> grid_from_string(std::string_view s) { return parse(kGrid, s); }
std::optional<Scheme> scheme_from_string(std::string_view s) { return parse(kScheme, s); }
std::optional<Integrator> integrator_from_string(std::string_view s) { return parse(kIntegrator, s); }
std::optional<Advection> advection_from_string(std::string_view s) { return parse(kAdvection, s); }
std::optional<Positivity> positivity_from_string(std::string_view s) { return parse(kPositivity, s); }
std::optional<Exchange> exchange_from_string(std::string_view s) { return parse(kExchange, s); }
std::optional<Closure> closure_from_string(std::string_view s) { return parse(kClosure, s); }
std::optional<Method> method_from_string(std::string_view s) { return parse(kMethod, s); }

}  // namespace silofill::continuum::pde
