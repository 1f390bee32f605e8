add_library(silofill_continuum
  src/theory_params.cpp
  src/wright_omega.cpp
  src/log_equation.cpp
  src/rt_equation.cpp
  src/rt_reference.cpp
  src/rt_branch_ode.cpp
  src/sundials_check.cpp
  src/monodisperse.cpp
  src/mixture.cpp
  src/height_profile.cpp
  src/theory_profiles.cpp
)
add_library(silofill::continuum ALIAS silofill_continuum)
target_include_directories(silofill_continuum PUBLIC include)
target_link_libraries(silofill_continuum
  PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared GSL::gsl
  PRIVATE silofill_warnings Boost::headers ${QUADMATH_LIBRARY})
if(QUADMATH_INCLUDE_DIR)
  target_include_directories(silofill_continuum SYSTEM PRIVATE "${QUADMATH_INCLUDE_DIR}")
endif()
add_subdirectory(pde)
