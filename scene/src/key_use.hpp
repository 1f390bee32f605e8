// Internal: keys a scene may give but not use. A given key that the scene then ignores (lattice.mu in a
// mixture) is reported at its line instead of being dropped without a word (issue 17 item 14).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "silofill/scene/scene.hpp"

namespace silofill::scene {

struct UnusedKey {
  std::string message, expected;
};

// Why the scene does not use the given key `dotted` ("lattice.mu"), or nothing if it does.
std::optional<UnusedKey> unused_key_reason(std::string_view dotted, const Scene& scene);

}  // namespace silofill::scene
