#include "silofill/compare/species_snapshot.hpp"

#include <algorithm>

#include "silofill/lattice/geometry.hpp"
#include "silofill/lattice/snapshot.hpp"

namespace silofill::compare {

Figure species_snapshot_figure(const std::vector<std::uint8_t>& cells, int columns, const std::string& title,
                               int pixels_per_column) {
  Series up{"up (sticky) in the majority", {}, {}, "points pt 5 ps 0.35 lc rgb '#d62728'"};
  Series dn{"dn (slippery) in the majority", {}, {}, "points pt 5 ps 0.35 lc rgb '#202020'"};
  Series tied{"tied", {}, {}, "points pt 5 ps 0.35 lc rgb '#9a9a9a'"};
  const std::size_t n = columns > 0 ? static_cast<std::size_t>(columns) : 1;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto i = static_cast<int>(c % n), j = static_cast<int>(c / n);
    Series* target = cells[c] == lattice::kUpMajority   ? &up
                     : cells[c] == lattice::kDnMajority ? &dn
                     : cells[c] == lattice::kTied       ? &tied
                                                        : nullptr;
    if (target) {
      target->x.push_back(i + 0.5 * (j & 1));
      target->y.push_back(j * lattice::kRowHeight);
    }
  }
  const int rows = columns > 0 ? static_cast<int>(cells.size() / n) : 0;
  const int px = std::max(1, pixels_per_column);
  Figure f;
  f.title = title;
  f.columns = 1;
  f.width = std::clamp(columns * px, 500, 2000);
  f.height = std::clamp(static_cast<int>(rows * px * lattice::kRowHeight) + 120, 400, 2400);
  f.panels.push_back({"majority species per node (paper Fig. 2b)",
                      "x (lattice constants, from the far wall)",
                      "height (lattice constants)",
                      {dn, up, tied}});
  return f;
}

}  // namespace silofill::compare
