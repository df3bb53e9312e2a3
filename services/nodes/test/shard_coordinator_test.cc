// The planner's worker bookkeeping on a fake clock: liveness, the bounded
// table, ids bound to their participant, shard assignment, the costs'
// checks, the late-shard wait and the health counts.
#include "services/nodes/shard_coordinator.h"

#include <gtest/gtest.h>

#include <string>

namespace sigmaplan::nodes {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint64_t kHash = 0xabcdef;

ShardCoordinatorParams Params() {
  ShardCoordinatorParams p;
  p.worker_timeout_ns = 500 * kMs;
  p.shard_deadline_ns = 30 * kMs;
  p.worker_backoff_ns = 10'000 * kMs;
  p.evaluate_locally = true;
  p.params_hash = kHash;
  p.lanes = 8;
  return p;
}

ParticipantId Participant(std::uint8_t n) {
  ParticipantId p{};
  p[0] = n;
  return p;
}

using Status = ShardCoordinator::StatusVerdict;
using Costs = ShardCoordinator::CostsVerdict;

TEST(ShardCoordinator, WorkersAreAliveWhileHeardWithOurParameters) {
  ShardCoordinator c(Params());
  EXPECT_EQ(c.OnStatus("w1", Participant(1), kHash, 0), Status::kAccepted);
  EXPECT_EQ(c.OnStatus("w2", Participant(2), kHash + 1, 0), Status::kAccepted);
  const auto up = c.Update(100 * kMs);
  ASSERT_EQ(up.size(), 1u);  // w2 has other parameters: never alive
  EXPECT_EQ(up[0].id, "w1");
  EXPECT_TRUE(up[0].alive);
  EXPECT_TRUE(c.Update(500 * kMs).empty());  // heard exactly a timeout ago: still alive
  const auto down = c.Update(501 * kMs);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_FALSE(down[0].alive);
  EXPECT_EQ(c.Workers().size(), 2u);
  // Silent for 20 timeouts: forgotten.
  c.Update(20 * 500 * kMs + 1);
  EXPECT_TRUE(c.Workers().empty());
}

// A map from `map` changes the planner's hash: the workers that still have
// the old one get no shards and their costs are refused.
TEST(ShardCoordinator, ANewParamsHashLeavesOutWorkersWithTheOld) {
  ShardCoordinator c(Params());
  c.OnStatus("old", Participant(1), kHash, 0);
  c.OnStatus("new", Participant(2), kHash + 1, 0);
  c.Update(0);
  auto ids = [](const std::vector<ShardAssignment>& a) {
    std::vector<std::string> out;
    for (const ShardAssignment& s : a) out.push_back(s.worker_id);
    return out;
  };
  EXPECT_EQ(ids(c.Assign(1, 64, 0)), std::vector<std::string>{"old"});
  c.Finish();
  c.SetParamsHash(kHash + 1);
  c.OnStatus("old", Participant(1), kHash, 10 * kMs);
  c.OnStatus("new", Participant(2), kHash + 1, 10 * kMs);
  c.Update(10 * kMs);
  const std::vector<ShardAssignment> a = c.Assign(2, 64, 10 * kMs);
  ASSERT_EQ(ids(a), std::vector<std::string>{"new"});
  std::int64_t rtt = 0;
  EXPECT_EQ(c.OnCosts(2, "new", Participant(2), kHash, a[0].begin, a[0].end, a[0].end - a[0].begin,
                      11 * kMs, &rtt),
            Costs::kMismatch);  // costs with the old hash
  EXPECT_EQ(c.OnCosts(2, "new", Participant(2), kHash + 1, a[0].begin, a[0].end,
                      a[0].end - a[0].begin, 11 * kMs, &rtt),
            Costs::kAccepted);
}

TEST(ShardCoordinator, TheTableIsBounded) {
  ShardCoordinator c(Params());
  for (std::size_t i = 0; i < ShardCoordinator::kMaxWorkers; ++i) {
    ASSERT_EQ(c.OnStatus("w" + std::to_string(i), Participant(1), kHash, 0), Status::kAccepted);
  }
  EXPECT_EQ(c.OnStatus("one_more", Participant(1), kHash, 0), Status::kTableFull);
  EXPECT_EQ(c.OnStatus("w3", Participant(1), kHash, 1), Status::kAccepted);  // known: heard
  EXPECT_EQ(c.Workers().size(), ShardCoordinator::kMaxWorkers);
}

TEST(ShardCoordinator, AnIdBelongsToItsParticipantWhileAlive) {
  ShardCoordinator c(Params());
  EXPECT_EQ(c.OnStatus("w1", Participant(1), kHash, 0), Status::kAccepted);
  EXPECT_EQ(c.OnStatus("w1", Participant(2), kHash, 100 * kMs), Status::kIdInUse);
  EXPECT_EQ(c.OwnerOf("w1"), Participant(1));
  EXPECT_EQ(c.OnStatus("w1", ParticipantId{}, kHash, 200 * kMs), Status::kAccepted);  // unknown
  // After a timeout of silence the id may move (a restarted worker).
  EXPECT_EQ(c.OnStatus("w1", Participant(2), kHash, 701 * kMs), Status::kAccepted);
  EXPECT_EQ(c.OwnerOf("w1"), Participant(2));
  EXPECT_EQ(c.ParamsHashOf("w1"), std::optional<std::uint64_t>(kHash));
  EXPECT_EQ(c.ParamsHashOf("w9"), std::nullopt);
}

TEST(ShardCoordinator, AssignsAShareToEveryLiveWorkerAndToThePlanner) {
  ShardCoordinator c(Params());
  c.OnStatus("a", Participant(1), kHash, 0);
  c.OnStatus("b", Participant(2), kHash, 0);
  c.Update(0);
  const auto shards = c.Assign(7, 100, 10 * kMs);
  // Three shares of 100 samples in multiples of 8 lanes: 40, 40, 20.
  ASSERT_EQ(shards.size(), 2u);
  EXPECT_EQ(shards[0].worker_id, "a");
  EXPECT_EQ(shards[0].begin, 0);
  EXPECT_EQ(shards[0].end, 40);
  EXPECT_EQ(shards[1].worker_id, "b");
  EXPECT_EQ(shards[1].begin, 40);
  EXPECT_EQ(shards[1].end, 80);
  EXPECT_EQ(c.local_begin(), 80);
  EXPECT_TRUE(c.pending());
  EXPECT_FALSE(c.all_returned());
  EXPECT_EQ(c.deadline_ns(), 40 * kMs);
  EXPECT_EQ(c.Workers()[0].shards_assigned, 1u);

  // An excluded worker gets nothing until its backoff is over.
  c.Exclude("a", 20 * kMs);
  const auto without_a = c.Assign(8, 100, 30 * kMs);
  ASSERT_EQ(without_a.size(), 1u);
  EXPECT_EQ(without_a[0].worker_id, "b");
  EXPECT_EQ(c.local_begin(), 56);  // two shares: 56 and 44
  c.Update(10'020 * kMs);  // both silent by now: all local
  EXPECT_EQ(c.Assign(9, 100, 10'020 * kMs).size(), 0u);
  EXPECT_EQ(c.local_begin(), 0);
  EXPECT_FALSE(c.pending());
}

TEST(ShardCoordinator, WithoutLocalEvaluationTheWorkersShareAll) {
  ShardCoordinatorParams p = Params();
  p.evaluate_locally = false;
  ShardCoordinator c(p);
  c.OnStatus("a", Participant(1), kHash, 0);
  c.Update(0);
  const auto shards = c.Assign(1, 100, 0);
  ASSERT_EQ(shards.size(), 1u);
  EXPECT_EQ(shards[0].end, 100);
  EXPECT_EQ(c.local_begin(), 100);
}

TEST(ShardCoordinator, CostsAreCheckedAgainstTheRequest) {
  ShardCoordinator c(Params());
  c.OnStatus("a", Participant(1), kHash, 0);
  c.OnStatus("b", Participant(2), kHash, 0);
  c.Update(0);
  c.Assign(7, 100, 10 * kMs);
  const ParticipantId pa = Participant(1);
  EXPECT_EQ(c.OnCosts(6, "a", pa, kHash, 0, 40, 40, 12 * kMs), Costs::kOldIteration);
  EXPECT_EQ(c.OnCosts(7, "a", Participant(3), kHash, 0, 40, 40, 12 * kMs),
            Costs::kOtherParticipant);
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash + 1, 0, 40, 40, 12 * kMs), Costs::kMismatch);
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash, 0, 39, 39, 12 * kMs), Costs::kMismatch);
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash, 0, 40, 39, 12 * kMs), Costs::kMismatch);
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash, 40, 80, 40, 12 * kMs), Costs::kMismatch);  // b's
  EXPECT_EQ(c.OnCosts(7, "x", ParticipantId{}, kHash, 0, 40, 40, 12 * kMs), Costs::kMismatch);
  std::int64_t round_trip = 0;
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash, 0, 40, 40, 14 * kMs, &round_trip), Costs::kAccepted);
  EXPECT_EQ(round_trip, 4 * kMs);
  EXPECT_TRUE(c.done(0));
  EXPECT_EQ(c.OnCosts(7, "a", pa, kHash, 0, 40, 40, 15 * kMs), Costs::kTaken);
  EXPECT_FALSE(c.all_returned());
  EXPECT_EQ(c.OnCosts(7, "b", Participant(2), kHash, 40, 80, 40, 15 * kMs), Costs::kAccepted);
  EXPECT_TRUE(c.all_returned());
  c.Finish();
  EXPECT_EQ(c.OnCosts(7, "b", Participant(2), kHash, 40, 80, 40, 16 * kMs), Costs::kOldIteration);
}

TEST(ShardCoordinator, ALateShardIsWaitedForOnlyIfItsWorkerUsuallyAnswersFirst) {
  ShardCoordinator c(Params());
  c.OnStatus("a", Participant(1), kHash, 0);
  c.Update(0);
  c.Assign(1, 80, 0);  // a: [0, 40)
  // No round trip yet: expected as long as the planner takes for 40
  // samples (1.25 x 40 x 1 ms = 50 ms after sending); evaluating it here
  // from 30 ms on would end at 70 ms: wait.
  EXPECT_EQ(c.WaitUntil(0, 1e6, 30 * kMs), std::optional<std::int64_t>(50 * kMs));
  // At 20 us a sample the planner is quicker: no wait.
  EXPECT_EQ(c.WaitUntil(0, 2e4, 30 * kMs), std::nullopt);
  EXPECT_EQ(c.OnCosts(1, "a", Participant(1), kHash, 0, 40, 40, 8 * kMs), Costs::kAccepted);
  EXPECT_EQ(c.WaitUntil(0, 1e6, 30 * kMs), std::nullopt);  // done
  EXPECT_TRUE(c.Close(0));
  EXPECT_EQ(c.Workers()[0].shards_returned, 1u);

  // Its round trip (8 ms) is now the expectation: 10 ms after sending.
  c.Assign(2, 80, 100 * kMs);
  EXPECT_EQ(c.WaitUntil(0, 1e6, 105 * kMs), std::optional<std::int64_t>(110 * kMs));
  EXPECT_EQ(c.WaitUntil(0, 1e5, 105 * kMs), std::nullopt);  // done here by 109 ms
  EXPECT_EQ(c.WaitUntil(0, 1e6, 131 * kMs), std::nullopt);  // past it: evaluate here
  EXPECT_FALSE(c.Close(0));  // late: the planner takes it
  EXPECT_EQ(c.Workers()[0].shards_late, 1u);
  EXPECT_EQ(c.OnCosts(2, "a", Participant(1), kHash, 0, 40, 40, 132 * kMs), Costs::kTaken);
  // A worker that died is not waited for.
  c.Assign(3, 80, 200 * kMs);
  c.Update(501 * kMs);
  EXPECT_EQ(c.WaitUntil(0, 1e6, 230 * kMs), std::nullopt);
}

}  // namespace
}  // namespace sigmaplan::nodes
