#include "silofill/study/output_header.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "silofill/study/build_info.hpp"

namespace silofill::study {

using scene::resolved_parameters;
using scene::Scene;

std::vector<std::string> provenance_lines(std::string_view command_line) {
  return {fmt::format("silofill {} (git {})", version(), git_describe()),
          fmt::format("command: {}", command_line)};
}

std::vector<std::string> scene_header_lines(const Scene& scene, std::string_view command_line) {
  std::vector<std::string> lines = provenance_lines(command_line);
  lines.push_back(fmt::format("scene: {} ({})", scene.name, scene.source));
  lines.push_back("parameters (lattice units; angles in radians):");
  for (const auto& [key, value] : resolved_parameters(scene))
    lines.push_back(fmt::format("  {} = {}", key, value));
  return lines;
}

std::string shell_word(std::string_view a) {
  const auto plain = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
  };
  const auto control = [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; };
  if (!a.empty() && std::all_of(a.begin(), a.end(), plain)) return std::string(a);
  std::string out;
  if (std::none_of(a.begin(), a.end(), control)) {
    out = "'";
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  }
  out = "$'";
  for (char c : a) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\\' || c == '\'')
      out += std::string("\\") + c;
    else if (control(c))
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out + "'";
}

std::string markdown_text(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace silofill::study
