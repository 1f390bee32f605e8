// Counter-based random numbers (Random123 Philox4x32-10): the stream of one node in one step of one ensemble
// member is a pure function of (seed, member, step, node, purpose), so results do not depend on the order in
// which members or nodes are processed, nor on the number of threads.
#pragma once

#include <Random123/philox.h>

#include <cstdint>

namespace silofill::lattice {

// Bernoulli thresholds are 32-bit: a draw u < threshold(p) happens with probability p (to 2^-32).
constexpr std::uint64_t kOne32 = 1ull << 32;
inline std::uint64_t threshold(double p) {
  if (!(p > 0.0)) return 0;
  if (p >= 1.0) return kOne32;
  return static_cast<std::uint64_t>(p * static_cast<double>(kOne32));
}

// `species`: the draws that only decide which particle of a node is of which species (two-species runs).
// They have a stream of their own, so the dynamics of a mixture whose species have equal frictions are the
// one-species dynamics, draw for draw.
enum class Purpose : std::uint32_t { node_update = 1, injection = 2, species = 3 };

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint32_t member, std::uint32_t step, std::uint32_t node,
               Purpose purpose)
      : key_{{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}},
        counter_{{step, node, member, static_cast<std::uint32_t>(purpose) << 24}} {}

  std::uint32_t next() {
    if (used_ == 4) {
      block_ = r123::Philox4x32()(counter_, key_);
      ++counter_.v[3];
      used_ = 0;
    }
    return block_.v[used_++];
  }
  bool bernoulli(std::uint64_t thresh) { return next() < thresh; }
  // Uniform in [0, n) for small n (bias below n 2^-32).
  int below(int n) {
    return static_cast<int>((static_cast<std::uint64_t>(next()) * static_cast<std::uint64_t>(n)) >> 32);
  }

 private:
  r123::Philox4x32::key_type key_;
  r123::Philox4x32::ctr_type counter_;
  r123::Philox4x32::ctr_type block_{};
  int used_ = 4;
};

}  // namespace silofill::lattice
