#include "man_page.hpp"

#include <fmt/format.h>

namespace silofill::app {
namespace {

constexpr std::string_view kHead = R"(.SH NAME
silofill, silofill\-mpi \- theory\-versus\-simulation studies of granular silo filling
.SH SYNOPSIS
.B silofill
.I COMMAND
.RI [ OPTIONS ]
.br
.B mpirun \-np
.I N
.B silofill\-mpi
.BR run | lattice | sweep
.RI [ OPTIONS ]
.SH DESCRIPTION
silofill fills a two\-dimensional silo with grains that differ only in friction, with a granular lattice
gas, and compares the profiles it measures with the continuum theory of surface flows (Bouchaud, Cates,
Ravi Prakash and Edwards; Boutreux and de Gennes), as in K\('arolyi, Kert\('esz, Havlin,
Makse and Stanley, Europhys. Lett. (1998).
.PP
A
.I SCENE
is a TOML file (the format:
.BR "silofill scene\-doc" )
or the name of a shipped scene
.RB ( "silofill scenes"
lists them); a file path wins over a name. Without a scene,
.B silofill run
runs the built\-in mixture\-small into
.IR ./silofill\-out .
Every command takes
.BR \-\-help .
.SH COMMANDS
)";

constexpr std::string_view kTail = R"(.SH FILES
.TP
.I PREFIX/share/silofill/scenes
The shipped scenes, named by file name without .toml
.RB ( "silofill run mixture\-B" ).
.TP
.I PREFIX/share/silofill/sweeps
The shipped sweeps
.RB ( "silofill sweep psi \-\-out DIR" ).
.TP
.I PREFIX/share/silofill/reference/paper\-values.toml
The paper's values the reports compare with (compiled in as well).
.PP
PREFIX is the directory above the one that holds the program
.RI ( /usr
for the Debian package). In a build tree the data is
.I share/silofill
beside the program, a link to the source tree's
.IR data/ .
.SH EXIT STATUS
0 on success, 1 on a failure while running (a solver, an output), 2 on invalid input (a scene, an
option), 130 when interrupted by SIGINT or SIGTERM (with a checkpoint that
.B silofill resume
continues).
.SH SEE ALSO
.BR mpirun (1),
.BR gnuplot (1);
the documentation in
.I PREFIX/share/doc/silofill/
(README.md and docs/).
)";

// The subcommand's full name ("silofill bench lattice") and its --help text, then its own subcommands'.
std::vector<CLI::App*> named_subcommands(CLI::App& app) {
  return app.get_subcommands([](CLI::App* sub) { return !sub->get_name().empty(); });
}

void append_commands(std::string& page, CLI::App& sub, const std::string& parent) {
  const std::string name = parent + " " + sub.get_name();
  page += fmt::format(".SS \"{}\"\n", roff_escaped(name));
  page += ".nf\n" + roff_escaped(sub.help(parent)) + ".fi\n";
  for (CLI::App* nested : named_subcommands(sub)) append_commands(page, *nested, name);
}

}  // namespace

std::string roff_escaped(std::string_view text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
    line_start = c == '\n';
  }
  return out;
}

std::string man_page(CLI::App& app, std::string_view version) {
  std::string page = fmt::format(".TH SILOFILL 1 \"\" \"silofill {}\" \"User Commands\"\n", version);
  page += kHead;
  for (CLI::App* sub : named_subcommands(app)) append_commands(page, *sub, app.get_name());
  page += kTail;
  return page;
}

}  // namespace silofill::app
