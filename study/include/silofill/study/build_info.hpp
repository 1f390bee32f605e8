// The version and git commit of this build, recorded in every output.
#pragma once

#include <string_view>

namespace silofill::study {

std::string_view version();
std::string_view git_describe();

}  // namespace silofill::study
