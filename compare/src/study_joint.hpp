// The parts of analyse() (study.cpp) that concern the joint fit: its data and start from the ensemble and
// the one-by-one fits, the mass balance, the consistency table, and the overlay drawn from the fit.
#pragma once

#include <vector>

#include "silofill/compare/study.hpp"

namespace silofill::compare {

using MemberColumns = std::vector<std::vector<double>>;  // [member][column]

JointFitData joint_data(const lattice::EnsembleProfiles& e, const MemberColumns& theta_m,
                        const MemberColumns& R_m, const MemberColumns& J_m, double L, double Q);

// Two species: f = R_up/R as the ratio of the ensemble means, its error and members' values by the delta
// method (each member's linearised ratio), and Phi_dn with the members' own values.
void add_mixture_data(JointFitData& d, const lattice::EnsembleProfiles& e, const MemberColumns& R_up_m,
                      double feed_up);

// The start of the two-species fit: the scene's angles (the calibrated theta_up, theta_dn), gamma of the
// outer theta(x) fit (else r Q/(psi L) of closure A), v0 of v(x), q of the mass balance.
JointParams joint_mixture_start(const Study& st, const continuum::TheoryParams& theory);

// Weighted means and least squares on [lo, hi] (lattice units).
MassBalance mass_balance(const lattice::EnsembleProfiles& e, double L, double Q, double lo, double hi);

// The start of the joint fit: theta_rep and gamma from the exchange law (else the outer region's), v0 from
// v(x) = v0 - a/x, lambda from the AIC-best R_t form, q from the mass balance.
JointParams joint_start(const OneSpeciesStudy& o, const MassBalance& mass);

// The members' profiles the fit's covariance and f's errors are taken from.
struct MemberData {
  const MemberColumns *theta, *R, *J, *R_up;  // R_up: empty for one species
};

// The joint fit of st (one species or two) on the profile window into st.joint (and st.joint_data for two
// species); why it did not run into st.joint_note. Needs st.one, st.mix and st.mass.
void run_joint_fit(Study& st, const lattice::EnsembleProfiles& e, const MemberData& members,
                   const continuum::TheoryParams& theory, const StudyOptions& options);

// The theory's relations on this run (consistency.hpp).
std::vector<ConsistencyRow> consistency_rows(const Study& st, const lattice::EnsembleProfiles& e);

// The overlay of a one-species run: the joint fit's AIC-best form at the lattice's columns.
ContinuumOverlay overlay_from_joint(const JointFit& fit, const continuum::TheoryParams& theory);

}  // namespace silofill::compare
