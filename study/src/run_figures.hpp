// Internal: the figures of `silofill run` (docs/compare.md): the snapshots (fig2a, fig2b), the profiles
// against the continuum overlay (fig3a, fig3b), the mixture's R_alpha and Phi (fig4a, fig4b), the continuum's
// work-precision (continuum-cost) and the local r(x) with the constancy segments (fig5), each as .png with
// its .csv and .gp where it is a profile figure (figure_files.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "silofill/compare/figure_files.hpp"
#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::study {

// What every profile figure of `run` labels its x axis with, and how it draws the lattice's points.
inline constexpr const char* kFigureX = "x (lattice constants, from the far wall)";
inline constexpr const char* kFigurePoints = "points pt 7 ps 0.6";

// Writes them into dir; returns every file written. Throws OutputError when gnuplot fails.
std::vector<std::filesystem::path> write_run_figures(const std::filesystem::path& dir,
                                                     const scene::Scene& scene,
                                                     const lattice::EnsembleProfiles& ensemble,
                                                     const compare::Study& study,
                                                     const std::vector<std::string>& provenance, int columns,
                                                     std::int64_t particles);

// fig3a-fig3d of a run with a joint fit (joint_figures.cpp); rt_inset: fig3a's R_t transform; mixture: the
// fitted f and Phi_dn data of a two-species fit (fig4c, fig4d), else null.
std::vector<std::filesystem::path> write_joint_figures(const std::filesystem::path& dir,
                                                       const scene::Scene& scene,
                                                       const lattice::EnsembleProfiles& ensemble,
                                                       const compare::Study& study,
                                                       const std::vector<std::string>& provenance,
                                                       const std::optional<compare::PlotPanel>& rt_inset,
                                                       const compare::JointFitData* mixture);

}  // namespace silofill::study
