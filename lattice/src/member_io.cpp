#include "silofill/lattice/member_io.hpp"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace silofill::lattice {
namespace {

constexpr std::string_view kMagic = "SILOFILL-MEMBERS 5\n";
// A new field of MemberProfiles must be written and read here (and the version raised): this size is that
// of the fields handled below (x86-64, GCC and clang). Counters go field by field through Counters::kFields
// (a new counter changes the format too: raise the version).
static_assert(sizeof(MemberProfiles) == 648, "MemberProfiles changed: update encode_members/decode_members");
// A member has at most a few vectors of `columns` entries and two snapshots of the silo: anything longer
// is corruption (checked before allocating).
constexpr std::uint64_t kMaxVector = std::uint64_t{1} << 32;

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) put(x);
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - pos_ < sizeof(T)) throw CheckpointError(std::string("truncated at ") + what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector(const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > kMaxVector || n > (bytes_.size() - pos_) / sizeof(T))
      throw CheckpointError(std::string("impossible length of ") + what);
    std::vector<T> v(static_cast<std::size_t>(n));
    for (T& x : v) x = get<T>(what);
    return v;
  }
  std::size_t position() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

void put_counters(Writer& w, const Counters& c) {
  for (auto field : Counters::kFields) w.put(c.*field);
}

Counters get_counters(Reader& r) {
  Counters c;
  for (auto field : Counters::kFields) c.*field = r.get<std::int64_t>("counters");
  return c;
}

}  // namespace

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string encode_members(const std::vector<std::optional<MemberProfiles>>& members, int columns,
                           std::string_view binding) {
  Writer w;
  w.out.append(kMagic);
  w.put(static_cast<std::uint32_t>(members.size()));
  w.put(static_cast<std::uint32_t>(columns));
  w.put_vector(std::vector<std::uint8_t>(binding.begin(), binding.end()));
  std::uint32_t stored = 0;
  for (const auto& m : members) stored += m.has_value();
  w.put(stored);
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (!members[i]) continue;
    const MemberProfiles& m = *members[i];
    w.put(static_cast<std::uint32_t>(i));
    w.put_vector(m.h);
    w.put_vector(m.R);
    w.put_vector(m.J);
    w.put_vector(m.F);
    w.put_vector(m.JF);
    w.put_vector(m.R_moving);
    w.put_vector(m.R_up);
    w.put_vector(m.J_up);
    w.put_vector(m.deposited);
    w.put_vector(m.deposited_up);
    w.put(static_cast<std::int32_t>(m.samples));
    w.put(m.window_steps);
    w.put(m.rolling_mean);
    w.put(m.rolling_cv);
    w.put(m.quiet_steps);
    w.put_vector(m.quiet_runs);
    w.put(m.reach_step);
    w.put(m.steady_step);
    w.put(m.end_step);
    w.put(static_cast<std::uint8_t>(m.steady));
    put_counters(w, m.counters);
    put_counters(w, m.window_counters);
    w.put(m.present);
    w.put(m.present_up);
    w.put(m.final_mean_height_rows);
    w.put_vector(m.snapshot);
    w.put_vector(m.species_snapshot);
  }
  w.put(fnv1a(w.out));
  return std::move(w.out);
}

std::vector<std::optional<MemberProfiles>> decode_members(std::string_view bytes, int members, int columns,
                                                          std::string_view binding) {
  constexpr std::string_view kFamily = "SILOFILL-MEMBERS ";
  if (bytes.substr(0, kFamily.size()) == kFamily && bytes.substr(0, kMagic.size()) != kMagic) {
    const std::string_view rest = bytes.substr(kFamily.size());
    throw CheckpointError("member checkpoint of format version " +
                          std::string(rest.substr(0, rest.find('\n'))) + "; this silofill reads version " +
                          std::string(kMagic.substr(kFamily.size(), kMagic.size() - kFamily.size() - 1)) +
                          ": run the ensemble again");
  }
  if (bytes.size() < kMagic.size() + sizeof(std::uint64_t) || bytes.substr(0, kMagic.size()) != kMagic)
    throw CheckpointError("not a silofill member checkpoint (bad magic)");
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof(std::uint64_t));
  std::uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + body.size(), sizeof checksum);
  if (checksum != fnv1a(body)) throw CheckpointError("checksum mismatch (the file is corrupt or truncated)");
  Reader r(body.substr(kMagic.size()));
  const auto n = r.get<std::uint32_t>("member count");
  const auto c = r.get<std::uint32_t>("column count");
  if (static_cast<int>(n) != members || static_cast<int>(c) != columns)
    throw CheckpointError("written for " + std::to_string(n) + " members of " + std::to_string(c) +
                          " columns, resumed with " + std::to_string(members) + " of " +
                          std::to_string(columns));
  const std::vector<std::uint8_t> bound = r.get_vector<std::uint8_t>("binding");
  if (std::string_view(reinterpret_cast<const char*>(bound.data()), bound.size()) != binding)
    throw CheckpointError("written by another run (bound to \"" + std::string(bound.begin(), bound.end()) +
                          "\", this run is \"" + std::string(binding) +
                          "\"): its scene, seed, member count or rules differ");
  const auto stored = r.get<std::uint32_t>("stored count");
  if (stored > n) throw CheckpointError("more stored members than the ensemble has");
  std::vector<std::optional<MemberProfiles>> out(n);
  for (std::uint32_t k = 0; k < stored; ++k) {
    const auto index = r.get<std::uint32_t>("member index");
    if (index >= n || out[index])
      throw CheckpointError("bad or repeated member index " + std::to_string(index));
    MemberProfiles m;
    m.h = r.get_vector<double>("h");
    m.R = r.get_vector<double>("R");
    m.J = r.get_vector<double>("J");
    m.F = r.get_vector<double>("F");
    m.JF = r.get_vector<double>("JF");
    m.R_moving = r.get_vector<double>("R_moving");
    m.R_up = r.get_vector<double>("R_up");
    m.J_up = r.get_vector<double>("J_up");
    m.deposited = r.get_vector<std::int64_t>("deposited");
    m.deposited_up = r.get_vector<std::int64_t>("deposited_up");
    for (const auto* v : {&m.h, &m.R, &m.J, &m.F, &m.JF, &m.R_moving})
      if (v->size() != c) throw CheckpointError("a profile of the wrong length");
    // The species' profiles: all four empty (one species) or all four one value per column.
    const std::size_t species = m.R_up.empty() ? 0 : c;
    if (m.R_up.size() != species || m.J_up.size() != species || m.deposited.size() != species ||
        m.deposited_up.size() != species)
      throw CheckpointError("a species profile of the wrong length");
    m.samples = r.get<std::int32_t>("samples");
    m.window_steps = r.get<std::int64_t>("window_steps");
    m.rolling_mean = r.get<double>("rolling_mean");
    m.rolling_cv = r.get<double>("rolling_cv");
    m.quiet_steps = r.get<std::int64_t>("quiet_steps");
    m.quiet_runs = r.get_vector<std::int64_t>("quiet_runs");
    m.reach_step = r.get<std::uint32_t>("reach_step");
    m.steady_step = r.get<std::uint32_t>("steady_step");
    m.end_step = r.get<std::uint32_t>("end_step");
    m.steady = r.get<std::uint8_t>("steady") != 0;
    m.counters = get_counters(r);
    m.window_counters = get_counters(r);
    m.present = r.get<std::int64_t>("present");
    m.present_up = r.get<std::int64_t>("present_up");
    m.final_mean_height_rows = r.get<double>("final_mean_height_rows");
    m.snapshot = r.get_vector<std::uint8_t>("snapshot");
    m.species_snapshot = r.get_vector<std::uint8_t>("species_snapshot");
    out[index] = std::move(m);
  }
  if (r.position() != body.size() - kMagic.size())
    throw CheckpointError("trailing bytes after the last member");
  return out;
}

}  // namespace silofill::lattice
