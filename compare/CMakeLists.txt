add_library(silofill_compare
  src/linear_fit.cpp
  src/atomic_file.cpp
  src/bounded_read.cpp
  src/profile_table.cpp
  src/plot_profiles.cpp
  src/theory_figure.cpp
  src/snapshot_image.cpp
  src/gnuplot_data.cpp
  src/species_snapshot.cpp
)
add_library(silofill::compare ALIAS silofill_compare)
target_include_directories(silofill_compare PUBLIC include PRIVATE ${GNUPLOT_IOSTREAM_INCLUDE_DIR})
target_link_libraries(silofill_compare
  PUBLIC silofill::lattice silofill::continuum Eigen3::Eigen
  PRIVATE silofill_warnings GSL::gsl Boost::iostreams Boost::filesystem fmt::fmt)
target_compile_definitions(silofill_compare PRIVATE SILOFILL_GNUPLOT="${GNUPLOT_EXECUTABLE}")
target_sources(silofill_compare PRIVATE
  src/nonlinear_fit.cpp
  src/outer_angle_fit.cpp
  src/velocity_fit.cpp
  src/linearity_fit.cpp
  src/rt_transform_fit.cpp
  src/mixture_exponent.cpp
  src/exponent_constancy.cpp
  src/trend_fit.cpp
  src/bootstrap.cpp
  src/model_selection.cpp
  src/continuum_cost.cpp
  src/error_time.cpp
  src/exchange_law_fit.cpp
  src/pile_exchange_law.cpp
  src/study.cpp
  src/figure_files.cpp
  src/curve_root.cpp
  src/joint_model.cpp
  src/joint_fit.cpp
  src/consistency.cpp
  src/study_joint.cpp
  src/r_definitions.cpp
)
