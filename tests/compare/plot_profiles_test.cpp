#include "silofill/compare/plot_profiles.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "silofill/compare/atomic_file.hpp"

namespace silofill::compare {
namespace {
namespace fs = std::filesystem;

TEST(PlotProfiles, WritesAPngThroughGnuplot) {
  const fs::path dir = fs::temp_directory_path() / ("silofill-plot-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Figure f{"test figure", {}, 2, 640, 480};
  Series s{"R(x)", {}, {}};
  for (int i = 1; i <= 50; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 25 ? std::nan("") : std::log(i));
  }
  f.panels.push_back({"it's a panel", "x", "R", {s}});
  f.panels.push_back({"empty", "x", "y", {Series{"nothing", {}, {}}}});
  plot_png(dir / "p.png", f);
  std::ifstream in(dir / "p.png", std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(dir / "p.png"), 1000u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(PlotProfiles, UnwritableTargetThrows) {
  Figure f{"t", {Panel{"p", "x", "y", {Series{"s", {1, 2}, {1, 2}}}}}};
  EXPECT_THROW(plot_png("/proc/silofill-no/p.png", f), OutputError);
}

}  // namespace
}  // namespace silofill::compare
