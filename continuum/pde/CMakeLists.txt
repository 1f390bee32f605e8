# The method-of-lines integration of the BCRE/Boutreux equations (issue 4), part of silofill_continuum.
target_sources(silofill_continuum PRIVATE
  src/pde_params.cpp
  src/problem.cpp
  src/advection.cpp
  src/exchange.cpp
  src/matrix_exchange.cpp
  src/stratigraphy.cpp
  src/diffusion.cpp
  src/erosion.cpp
  src/rhs.cpp
  src/serial_vector.cpp
  src/band_solver.cpp
  src/integrators.cpp
  src/run.cpp
  src/profiles.cpp
  src/pseudo_transient.cpp
  src/steady.cpp
)
# ARKODE for the IMEX and explicit integrators, KINSOL for the steady Newton solve; sundials_check.cpp
# names their flags. The band matrix is linked explicitly although CVODE's library also carries it; its LU
# is silofill's (band_solver.hpp).
target_link_libraries(silofill_continuum PUBLIC
  SUNDIALS::arkode_shared SUNDIALS::kinsol_shared SUNDIALS::sunmatrixband_shared)
