// The helpers every process shares: percentiles of reported figures, the
// named counters of the status messages and the throttled rejection log.
#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/nodes/node.h"

namespace sigmaplan::nodes {
namespace {

// Nearest rank: the q-quantile of n values is the ceil(q n)-th smallest.
TEST(Percentile, NearestRank) {
  const std::vector<double> v{5.0, 1.0, 4.0, 2.0, 3.0};
  EXPECT_EQ(Percentile(v, 0.5), 3.0);   // ceil(2.5) = 3rd
  EXPECT_EQ(Percentile(v, 0.99), 5.0);  // ceil(4.95) = 5th
  EXPECT_EQ(Percentile(v, 0.2), 1.0);   // ceil(1.0) = 1st
  EXPECT_EQ(Percentile(v, 1e-9), 1.0);
  EXPECT_EQ(Percentile({7.0}, 0.5), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(Counters, CountByNameFromManyThreads) {
  Counters counters;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) counters.Add("rejected_nan");
    });
  }
  for (auto& t : threads) t.join();
  counters.Add("tracks_born", 3);
  EXPECT_EQ(counters.Get("rejected_nan"), 4000u);
  EXPECT_EQ(counters.Get("never"), 0u);
  const auto snapshot = counters.Snapshot();  // sorted by name
  ASSERT_EQ(snapshot.size(), 2u);
  EXPECT_EQ(snapshot[0].name, "rejected_nan");
  EXPECT_EQ(snapshot[1].name, "tracks_born");
  EXPECT_EQ(snapshot[1].count, 3u);
}

// Every rejection is counted; only the 1st, 10th, 100th, ... is logged.
TEST(CountRejection, CountsAllLogsPowersOfTen) {
  Counters counters;
  testing::internal::CaptureStderr();
  for (int i = 0; i < 150; ++i) CountRejection("planner", &counters, "rejected_frame", "in 'odom'");
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(counters.Get("rejected_frame"), 150u);
  size_t lines = 0;
  for (char c : log) lines += c == '\n';
  EXPECT_EQ(lines, 3u) << log;
  EXPECT_NE(log.find("planner rejected rejected_frame: in 'odom'\n"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected_frame: in 'odom' (10 so far)"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected_frame: in 'odom' (100 so far)"), std::string::npos) << log;
}

}  // namespace
}  // namespace sigmaplan::nodes
