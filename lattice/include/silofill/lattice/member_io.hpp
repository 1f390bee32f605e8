// The checkpoint of a lattice ensemble (issue 8): the members finished so far, exactly (every double and
// integer bit for bit), so that a resumed ensemble equals an uninterrupted one. A small binary format:
//
//   "SILOFILL-MEMBERS 1\n", u32 members, u32 columns, u32 stored, then per stored member its u32 index and
//   its fields in declaration order (vectors as u64 length + elements), and a final u64 FNV-1a checksum of
//   everything before it. Little-endian, as written by this machine.
//
// decode_members checks everything (magic, sizes against the ensemble, lengths, the checksum) and throws
// CheckpointError saying what is wrong; it never reads out of bounds, whatever the bytes.
#pragma once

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

std::string encode_members(const std::vector<std::optional<MemberProfiles>>& members, int columns);
std::vector<std::optional<MemberProfiles>> decode_members(std::string_view bytes, int members, int columns);

}  // namespace silofill::lattice
