// The ensemble checkpoint (member_io.hpp): exact round trip of real members, and every kind of damage
// reported as a CheckpointError, never a crash.
#include "silofill/lattice/member_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::lattice {
namespace {

LatticeParams small_mixture() {
  LatticeParams p;
  p.columns = 30;
  p.particles = 1500;
  p.members = 3;
  p.two_species = true;
  p.Q = 0.3;
  p.Q_up = 0.15;
  p.Q_dn = 0.15;
  p.mu_up = 0.25;
  p.mu_dn = 0.073;
  p.mu_up_dn = 0.25;
  p.mu_dn_up = 0.073;
  p.flight_rows = 3;  // the old model's drop feed makes fliers: F and JF are not all zero
  return p;
}

void expect_same(const MemberProfiles& a, const MemberProfiles& b) {
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.R, b.R);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.F, b.F);
  EXPECT_EQ(a.JF, b.JF);
  EXPECT_EQ(a.R_moving, b.R_moving);
  EXPECT_EQ(a.R_up, b.R_up);
  EXPECT_EQ(a.J_up, b.J_up);
  EXPECT_EQ(a.deposited, b.deposited);
  EXPECT_EQ(a.deposited_up, b.deposited_up);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.window_steps, b.window_steps);
  EXPECT_EQ(std::memcmp(&a.rolling_mean, &b.rolling_mean, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.rolling_cv, &b.rolling_cv, sizeof(double)), 0);
  EXPECT_EQ(a.reach_step, b.reach_step);
  EXPECT_EQ(a.steady_step, b.steady_step);
  EXPECT_EQ(a.end_step, b.end_step);
  EXPECT_EQ(a.steady, b.steady);
  EXPECT_EQ(std::memcmp(&a.counters, &b.counters, sizeof(Counters)), 0);
  EXPECT_EQ(std::memcmp(&a.window_counters, &b.window_counters, sizeof(Counters)), 0);
  EXPECT_EQ(a.present, b.present);
  EXPECT_EQ(a.present_up, b.present_up);
  EXPECT_EQ(a.final_mean_height_rows, b.final_mean_height_rows);
  EXPECT_EQ(a.snapshot, b.snapshot);
  EXPECT_EQ(a.species_snapshot, b.species_snapshot);
}

TEST(MemberIo, RoundTripIsExactAndResumedEnsembleEqualsUninterrupted) {
  const LatticeParams p = small_mixture();
  EnsembleControl all;
  run_members(p, 1, all);
  std::vector<std::optional<MemberProfiles>> partial = all.finished;
  partial[1].reset();  // as if interrupted before member 1 finished
  const std::string bytes = encode_members(partial, p.columns);
  EnsembleControl resumed;
  resumed.finished = decode_members(bytes, p.members, p.columns);
  ASSERT_TRUE(resumed.finished[0] && resumed.finished[2] && !resumed.finished[1]);
  // Every profile travels, the fliers' and the movers' too (none of them all zero here).
  for (const auto* v : {&all.finished[0]->F, &all.finished[0]->JF, &all.finished[0]->R_moving})
    EXPECT_TRUE(std::any_of(v->begin(), v->end(), [](double x) { return x != 0.0; }));
  expect_same(*resumed.finished[0], *all.finished[0]);  // member 0 carries the snapshots
  run_members(p, 2, resumed);
  for (int m = 0; m < p.members; ++m)
    expect_same(*resumed.finished[static_cast<std::size_t>(m)], *all.finished[static_cast<std::size_t>(m)]);
}

// What MPI ranks do (study/include/silofill/study/processes.hpp): each runs its share, the shares travel in
// the checkpoint encoding, and the merged ensemble equals one process's bit for bit.
TEST(MemberIo, SharesOfAnEnsembleMergeIntoTheWholeEnsemble) {
  LatticeParams p = small_mixture();
  p.members = 5;
  EnsembleControl all;
  run_members(p, 2, all);
  std::vector<std::optional<MemberProfiles>> merged(static_cast<std::size_t>(p.members));
  for (int rank = 0; rank < 2; ++rank) {
    EnsembleControl share;
    share.assigned = [rank](int m) { return m % 2 == rank; };
    int done = 0;
    run_members(p, 1, share, [&](int finished, int total) {
      done = finished;
      EXPECT_EQ(total, rank == 0 ? 3 : 2);  // progress counts the share, not the ensemble
    });
    EXPECT_EQ(done, rank == 0 ? 3 : 2);
    for (int m = 0; m < p.members; ++m)
      EXPECT_EQ(share.finished[static_cast<std::size_t>(m)].has_value(), m % 2 == rank) << m;
    auto arrived = decode_members(encode_members(share.finished, p.columns), p.members, p.columns);
    for (int m = 0; m < p.members; ++m)
      if (arrived[static_cast<std::size_t>(m)])
        merged[static_cast<std::size_t>(m)] = std::move(arrived[static_cast<std::size_t>(m)]);
  }
  for (int m = 0; m < p.members; ++m) {
    ASSERT_TRUE(merged[static_cast<std::size_t>(m)]) << m;
    expect_same(*merged[static_cast<std::size_t>(m)], *all.finished[static_cast<std::size_t>(m)]);
  }
}

TEST(MemberIo, StopFlagInterruptsBeforeNewMembers) {
  LatticeParams p = small_mixture();
  std::atomic<bool> stop{false};
  EnsembleControl c;
  c.stop = &stop;
  int calls = 0;
  c.member_done = [&](int) {
    ++calls;
    stop = true;  // the first finished member asks to stop
  };
  EXPECT_THROW(run_members(p, 1, c), Interrupted);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(std::count_if(c.finished.begin(), c.finished.end(), [](const auto& m) { return m.has_value(); }),
            1);
}

// A running member does not hold a stop up (issue 17): with the flag set it is abandoned within
// kStopCheckSteps steps (here a member of 4e6 particles, minutes of work, started with the flag already
// set, as a worker would be that began just before the signal), and an ensemble stopped before its last
// member ends interrupted with that member not stored.
TEST(MemberIo, StopAbandonsARunningMember) {
  LatticeParams p = small_mixture();
  p.members = 1;
  p.particles = 4'000'000;
  std::atomic<bool> stop{true};
  EnsembleControl c;
  c.stop = &stop;
  c.finished.resize(1);
  EXPECT_THROW(run_member(p, 0, false, &stop), MemberAbandoned);
  EXPECT_THROW(run_members(p, 1, c), Interrupted);
  EXPECT_FALSE(c.finished[0].has_value());
  // Without the flag the same call is an ordinary member (the check costs nothing when stop is null).
  p.particles = 1500;
  EXPECT_NO_THROW(run_member(p, 0, false, nullptr));
}

TEST(MemberIo, DamageIsReportedNotTrusted) {
  const LatticeParams p = small_mixture();
  EnsembleControl all;
  run_members(p, 1, all);
  const std::string bytes = encode_members(all.finished, p.columns);
  EXPECT_THROW(decode_members("garbage", p.members, p.columns), CheckpointError);
  std::string older = bytes;  // a file of an earlier format version names both versions
  older[std::string("SILOFILL-MEMBERS ").size()] = '4';  // version 4 had no JF, R_moving
  try {
    decode_members(older, p.members, p.columns);
    ADD_FAILURE() << "an older format version was read";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 4; this silofill reads version 5"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decode_members(bytes.substr(0, bytes.size() / 2), p.members, p.columns), CheckpointError);
  std::string flipped = bytes;
  flipped[bytes.size() / 3] ^= 0x10;
  EXPECT_THROW(decode_members(flipped, p.members, p.columns), CheckpointError);
  EXPECT_THROW(decode_members(bytes, p.members + 1, p.columns), CheckpointError);  // another ensemble
  // Members bound to one run are refused by another, however alike their sizes (issue 17).
  const std::string bound = encode_members(all.finished, p.columns, "scene 0123456789abcdef");
  EXPECT_EQ(decode_members(bound, p.members, p.columns, "scene 0123456789abcdef").size(), 3u);
  for (const std::string_view other : {std::string_view("scene 0123456789abcdee"), std::string_view()}) {
    try {
      decode_members(bound, p.members, p.columns, other);
      ADD_FAILURE() << "members of another run were accepted";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("written by another run"), std::string::npos) << e.what();
    }
  }
  try {
    decode_members(bytes, p.members, p.columns + 1);
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("resumed with"), std::string::npos) << e.what();
  }
  // A per-column profile of the wrong length, however well checksummed, is refused: the ensemble reads
  // every member's profiles column by column.
  for (auto shorten :
       {+[](MemberProfiles& m) { m.F.pop_back(); }, +[](MemberProfiles& m) { m.JF.pop_back(); },
        +[](MemberProfiles& m) { m.R_moving.pop_back(); }, +[](MemberProfiles& m) { m.R_up.pop_back(); },
        +[](MemberProfiles& m) { m.J_up.pop_back(); }, +[](MemberProfiles& m) { m.deposited.pop_back(); },
        +[](MemberProfiles& m) { m.deposited_up.clear(); }, +[](MemberProfiles& m) { m.R_up.clear(); }}) {
    auto damaged = all.finished;
    shorten(*damaged[2]);
    try {
      decode_members(encode_members(damaged, p.columns), p.members, p.columns);
      ADD_FAILURE() << "a short profile was accepted";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("wrong length"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace silofill::lattice
