// The checkpoint of a lattice ensemble (issue 8): the members finished so far, exactly (every double and
// integer bit for bit), so that a resumed ensemble equals an uninterrupted one. A small binary format:
//
//   "SILOFILL-MEMBERS 5\n", u32 members, u32 columns, the binding (u64 length + bytes), u32 stored, then
//   per stored member its u32 index and its fields in declaration order (vectors as u64 length +
//   elements), and a final u64 FNV-1a checksum of everything before it. Little-endian, as written by this
//   machine.
//
// The binding names the run the members belong to (the app writes a digest of the resolved scene, its
// seed and variants included): decode_members refuses members written under another binding, so that a
// checkpoint is never resumed into a run it was not written by (issue 17). It checks everything else too
// (magic, sizes against the ensemble, lengths, the checksum) and throws CheckpointError saying what is
// wrong; it never reads out of bounds, whatever the bytes.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "silofill/lattice/observables.hpp"

namespace silofill::lattice {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The 64-bit FNV-1a hash of the bytes: the checkpoint's checksum, and the app's digest for the binding.
std::uint64_t fnv1a(std::string_view bytes);

std::string encode_members(const std::vector<std::optional<MemberProfiles>>& members, int columns,
                           std::string_view binding = {});
std::vector<std::optional<MemberProfiles>> decode_members(std::string_view bytes, int members, int columns,
                                                          std::string_view binding = {});

}  // namespace silofill::lattice
