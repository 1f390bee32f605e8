// compare/src/gnuplot_data.hpp: a figure's data in files beside it, as send1d wrote it inline.
#include "gnuplot_data.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace silofill::compare {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GnuplotData, RowsAreWrittenAsSend1dWroteThemAndRemovedAfterwards) {
  const fs::path dir = fs::temp_directory_path() / ("silofill-gnuplot-data-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path stem = dir / ".fig.png.tmp";
  {
    GnuplotDataFiles files(stem);
    EXPECT_EQ(files.add_rows({{1.0, -0.1}, {std::nan(""), 2.5e-300}}),
              fmt::format("'{}.data0'", stem.string()));
    EXPECT_EQ(files.add_text("1 2 3\n"), fmt::format("'{}.data1'", stem.string()));
    // gnuplot-iostream's stream: std::scientific with precision 18.
    std::ostringstream expected;
    expected << std::scientific << std::setprecision(18) << 1.0 << " " << -0.1 << "\n"
             << std::nan("") << " " << 2.5e-300 << "\n";
    EXPECT_EQ(read(stem.string() + ".data0"), expected.str());
    EXPECT_EQ(read(stem.string() + ".data1"), "1 2 3\n");
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(GnuplotData, QuotesAreDoubled) { EXPECT_EQ(gnuplot_quoted("it's"), "'it''s'"); }

}  // namespace
}  // namespace silofill::compare
