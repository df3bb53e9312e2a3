// The helpers every process shares: percentiles of reported figures, the
// named counters of the status messages, the throttled rejection log and
// the stamp guard.
#include "services/nodes/node.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <vector>

#include "services/nodes/stamp_guard.h"

namespace sigmaplan::nodes {
namespace {

TEST(Security, EnclaveOfEachRole) {
  EXPECT_EQ(EnclaveName("sim"), "/sigmaplan/simulator");
  EXPECT_EQ(EnclaveName("estimator"), "/sigmaplan/estimator");
  EXPECT_EQ(EnclaveName("planner"), "/sigmaplan/planner");
  EXPECT_EQ(EnclaveName("predictor_w1"), "/sigmaplan/worker_w1");
  EXPECT_EQ(EnclaveName("tracker"), "/sigmaplan/tracker");
}

TEST(RosGraph, NodeNameOfEachRole) {
  EXPECT_EQ(RosNodeName("sigmaplan_", "sim"), "sigmaplan_simulator");
  EXPECT_EQ(RosNodeName("sigmaplan_", "estimator"), "sigmaplan_estimator");
  EXPECT_EQ(RosNodeName("sigmaplan_", "planner"), "sigmaplan_planner");
  EXPECT_EQ(RosNodeName("sigmaplan_", "predictor_w1"), "sigmaplan_worker_w1");
  // Worker ids may hold characters a ROS 2 node name may not.
  EXPECT_EQ(RosNodeName("", "predictor_gpu-1.a"), "worker_gpu_1_a");
  EXPECT_EQ(RosNodeName("", "9lives"), "_9lives");
  EXPECT_EQ(RosNodeName(std::string(300, 'a'), "planner").size(), 256u);
}

TEST(QosEvents, CountedPerEventAndTopic) {
  Counters counters;
  const transport::QosEventCallback report = QosEventCounter("test", &counters);
  using Kind = transport::QosEvent::Kind;
  for (int i = 1; i <= 12; ++i) {
    report(
        {Kind::kRequestedIncompatibleQos, "rt/odom", "RELIABILITY", static_cast<std::uint64_t>(i)});
  }
  report({Kind::kOfferedIncompatibleQos, "rt/cmd_vel", "DURABILITY", 1});
  EXPECT_EQ(counters.Get("qos_requested_incompatible_qos:rt/odom"), 12u);
  EXPECT_EQ(counters.Get("qos_offered_incompatible_qos:rt/cmd_vel"), 1u);
  EXPECT_EQ(counters.Get("qos_offered_incompatible_qos:rt/odom"), 0u);
}

TEST(Security, KeystoreFromTheEnvironmentAsRos2DoesElseTheFile) {
  PipelineConfig config;
  config.security_keystore = "/from/file";
  unsetenv("ROS_SECURITY_ENABLE");
  setenv("ROS_SECURITY_KEYSTORE", "/from/env", 1);
  EXPECT_EQ(SecurityKeystore(config), "/from/file");  // not enabled
  setenv("ROS_SECURITY_ENABLE", "false", 1);
  EXPECT_EQ(SecurityKeystore(config), "/from/file");
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  EXPECT_EQ(SecurityKeystore(config), "/from/env");
  unsetenv("ROS_SECURITY_KEYSTORE");
  EXPECT_EQ(SecurityKeystore(config), "/from/file");  // enabled, but no keystore named
  unsetenv("ROS_SECURITY_ENABLE");
  config.security_keystore.clear();
  EXPECT_EQ(SecurityKeystore(config), "");
}

// Nearest rank: the q-quantile of n values is the ceil(q n)-th smallest.
// Late odometry carried forward at its body-frame twist: worked by hand.
TEST(ExtrapolatedPose, MovesAtTheTwistTurnedIntoTheWorld) {
  constexpr double kTol = 1e-12;
  msgs::Odometry odom;
  odom.pose = {1.0, 2.0, M_PI / 2};     // facing +y
  odom.twist.linear = {1.0, 0.5, 0.0};  // forward 1 m/s, left 0.5 m/s
  odom.twist.angular = {0.0, 0.0, 0.2};
  const Eigen::Vector3d p = ExtrapolatedPose(odom, 0.1);
  EXPECT_NEAR(p.x(), 1.0 - 0.05, kTol);  // left of a robot facing +y is -x
  EXPECT_NEAR(p.y(), 2.0 + 0.1, kTol);
  EXPECT_NEAR(p.z(), M_PI / 2 + 0.02, kTol);
  const Eigen::Vector3d same = ExtrapolatedPose(odom, 0.0);
  EXPECT_EQ(same, Eigen::Vector3d(1.0, 2.0, M_PI / 2));
}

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

// What a peer sent cannot forge a log line or drive the terminal, and a
// long detail is cut.
TEST(Log, OneLineWhateverTheDetail) {
  testing::internal::CaptureStderr();
  Log("planner", "worker_params_mismatch", "raw_\n00:00:00.000Z planner goal 1 1\x1b[2J has");
  Log("estimator", "rejected", std::string(5000, 'x'));
  const std::string log = testing::internal::GetCapturedStderr();
  size_t lines = 0;
  for (char c : log) lines += c == '\n';
  EXPECT_EQ(lines, 2u) << log;
  EXPECT_NE(log.find("raw_\\x0a00:00:00.000Z planner goal 1 1\\x1b[2J has\n"), std::string::npos)
      << log;
  EXPECT_NE(log.find(std::string(1024, 'x') + "... (5000 bytes in all)\n"), std::string::npos);
  EXPECT_EQ(log.find(std::string(1025, 'x')), std::string::npos);
}

// A timing window keeps its capacity's most recent values and counts all.
TEST(RecentValues, KeepsABoundedWindowOfTheNewest) {
  RecentValues r;
  EXPECT_TRUE(r.empty());
  const std::size_t n = RecentValues::kCapacity + 7;
  for (std::size_t i = 0; i < n; ++i) r.push_back(static_cast<double>(i));
  EXPECT_EQ(r.count(), n);
  ASSERT_EQ(r.values().size(), RecentValues::kCapacity);
  EXPECT_EQ(*std::min_element(r.values().begin(), r.values().end()), 7.0);  // 0..6 overwritten
  EXPECT_EQ(*std::max_element(r.values().begin(), r.values().end()), static_cast<double>(n - 1));
}

// A reader's malformed samples: the total and the topic's own counter.
TEST(MalformedCounter, CountsPerTopicAndInTotal) {
  Counters counters;
  testing::internal::CaptureStderr();
  const transport::ErrorCallback odom = MalformedCounter("planner", &counters, "odom");
  const transport::ErrorCallback goal = MalformedCounter("planner", &counters, "goal_pose");
  odom("odom: truncated sample (3 bytes)");
  odom("odom: malformed sample");
  goal("goal_pose: malformed sample");
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_EQ(counters.Get("rejected_malformed"), 3u);
  EXPECT_EQ(counters.Get("rejected_malformed:odom"), 2u);
  EXPECT_EQ(counters.Get("rejected_malformed:goal_pose"), 1u);
  EXPECT_NE(log.find("rejected_malformed: odom: truncated sample (3 bytes)"), std::string::npos)
      << log;
}

}  // namespace
}  // namespace sigmaplan::nodes

namespace sigmaplan::nodes {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(StampGuard, RefusesStampsTooFarAheadWithoutMovingTheLastStamp) {
  StampGuard guard(kSecond / 2, 3);
  const std::int64_t now = 100 * kSecond;
  EXPECT_EQ(guard.Check(now, now), StampGuard::Verdict::kAccept);
  // A poison pill stamped years ahead: refused, and the next ordinary stamp
  // is still accepted.
  EXPECT_EQ(guard.Check(now + 12 * 365 * 24 * 3600 * kSecond, now), StampGuard::Verdict::kInFuture);
  EXPECT_EQ(guard.last_ns(), now);
  EXPECT_EQ(guard.Why(StampGuard::Verdict::kInFuture, 7),
            "stamp 7 ns is more than 500 ms ahead of this host's clock");
  EXPECT_EQ(guard.Check(now + kSecond / 20, now + kSecond / 20), StampGuard::Verdict::kAccept);
  // Within the skew bound ahead of the receiver's clock: accepted.
  EXPECT_EQ(guard.Check(now + kSecond / 2, now + kSecond / 10), StampGuard::Verdict::kAccept);
}

TEST(StampGuard, ResynchronisesAfterEnoughStampsInARowGoBack) {
  StampGuard guard(kSecond, 3);
  EXPECT_EQ(guard.Check(50 * kSecond, 50 * kSecond), StampGuard::Verdict::kAccept);
  // The source restarts its clock at 1 s: refused twice, then followed.
  EXPECT_EQ(guard.Check(1 * kSecond, 51 * kSecond), StampGuard::Verdict::kNotIncreasing);
  EXPECT_EQ(guard.Check(2 * kSecond, 51 * kSecond), StampGuard::Verdict::kNotIncreasing);
  EXPECT_EQ(guard.Check(3 * kSecond, 51 * kSecond), StampGuard::Verdict::kAcceptAfterResync);
  EXPECT_EQ(guard.last_ns(), 3 * kSecond);
  EXPECT_EQ(guard.Check(4 * kSecond, 51 * kSecond), StampGuard::Verdict::kAccept);
  // One late sample is refused and the count starts again after an accept.
  EXPECT_EQ(guard.Check(3 * kSecond, 51 * kSecond), StampGuard::Verdict::kNotIncreasing);
  EXPECT_EQ(guard.Check(5 * kSecond, 51 * kSecond), StampGuard::Verdict::kAccept);
  EXPECT_EQ(guard.Check(4 * kSecond, 51 * kSecond), StampGuard::Verdict::kNotIncreasing);
  EXPECT_EQ(guard.Check(4 * kSecond, 51 * kSecond), StampGuard::Verdict::kNotIncreasing);
}

}  // namespace
}  // namespace sigmaplan::nodes
