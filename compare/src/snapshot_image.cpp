#include "silofill/compare/snapshot_image.hpp"

#include <fmt/format.h>
#include <gnuplot-iostream.h>

#include <algorithm>
#include <fstream>

#include "gnuplot_data.hpp"
#include "silofill/compare/atomic_file.hpp"

namespace silofill::compare {

void plot_snapshot(const std::filesystem::path& path, const std::vector<std::uint8_t>& cells, int columns,
                   const std::string& title) {
  if (columns <= 0 || cells.size() % static_cast<std::size_t>(columns) != 0)
    throw OutputError("plot_snapshot: cells do not form whole rows");
  const int rows = static_cast<int>(cells.size() / static_cast<std::size_t>(columns));
  produce_file_atomically(path, [&](const std::filesystem::path& tmp) {
    {
      GnuplotDataFiles files(tmp);  // removed once gnuplot has drawn (the pipe closed below)
      Gnuplot gp(std::string(SILOFILL_GNUPLOT) + " 2>/dev/null || true");  // a failure: no file (below)
      const int width = std::clamp(columns * 3, 400, 2000);
      const int height = std::clamp(static_cast<int>(rows * 3 * 0.866) + 80, 300, 2400);
      gp << fmt::format("set terminal pngcairo size {},{} noenhanced font 'sans,10'\n", width, height);
      gp << "set output '" << tmp.string() << "'\n";
      gp << "set title " << gnuplot_quoted(title) << "\n";
      gp << "set palette defined (0 'white', 1 '#303030', 2 '#d62728', 3 '#1f77b4')\n";
      gp << "set cbrange [-0.5:3.5]\nset cbtics ('empty' 0, 'bulk' 1, 'moving' 2, 'unsupported rest' 3)\n";
      gp << fmt::format("set xrange [-0.5:{}]\nset yrange [-0.5:{}]\n", columns - 0.5, (rows - 0.5) * 0.866);
      gp << "set size ratio -1\nset xlabel 'x (lattice constants)'\nset ylabel 'height (lattice "
            "constants)'\n";
      // One point per node, at its physical position (odd rows shifted by half a column).
      fmt::memory_buffer nodes;
      for (int j = 0; j < rows; ++j)
        for (int i = 0; i < columns; ++i) {
          const int v = cells[static_cast<std::size_t>(j * columns + i)];
          if (v == 0) continue;
          fmt::format_to(std::back_inserter(nodes), "{} {} {}\n", i + 0.5 * (j & 1), j * 0.8660254037844386,
                         v);
        }
      gp << "plot " << files.add_text(std::string_view(nodes.data(), nodes.size()))
         << " using 1:2:3 with points pt 5 ps 0.35 palette notitle\n";
      gp << "set output\n";
    }
    std::error_code ec;
    if (!std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0)
      throw OutputError("gnuplot produced no snapshot for " + path.string());
  });
}

}  // namespace silofill::compare
