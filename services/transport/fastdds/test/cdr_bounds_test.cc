// fastdds::CheckSequenceLengths against the generated serialiser: every
// message type with every sequence and string filled passes, and is walked
// to its last byte (cut one byte short, it fails: the layouts have every
// field of idl/dds); a sequence claiming one element per byte left is
// refused before the deserialiser sizes it, for every sequence of structs.
#include "services/transport/fastdds/cdr_bounds.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "services/transport/fastdds/fastdds_participant.h"

namespace sigmaplan::transport::fastdds {
namespace {

using Bytes = std::vector<std::uint8_t>;

msgs::Header H(const std::string& frame = "map") { return {1'700'000'000'123'456'789, frame}; }

/// A message of each type with every sequence and string non-empty (odd
/// lengths, so that padding is exercised).
template <class T>
T Filled();
template <>
msgs::Twist Filled() {
  msgs::Twist t;
  t.linear = {1, 2, 3};
  t.angular = {4, 5, 6};
  return t;
}
template <>
msgs::PoseStamped Filled() {
  return {H("odd"), {1, 2, 0.5}};
}
template <>
msgs::Odometry Filled() {
  msgs::Odometry o;
  o.header = H("odom");
  o.child_frame_id = "base";
  o.pose = {1, 2, 3};
  o.twist = Filled<msgs::Twist>();
  return o;
}
template <>
msgs::Path Filled() {
  return {H("m"), {{H("a"), {1, 2, 3}}, {H("bcdef"), {4, 5, 6}}, {H(""), {7, 8, 9}}}};
}
template <>
msgs::Clock Filled() {
  return {42};
}
template <>
msgs::MarkerArray Filled() {
  msgs::Marker m;
  m.header = H("abc");
  m.ns = "ns1";
  m.id = 3;
  m.points = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)};
  msgs::Marker n = m;
  n.ns = "x";
  n.points.clear();
  return {{m, n, m}};
}
template <>
msgs::AgentDetections Filled() {
  return {H("map1"),
          {{1, {1, 2}, true, Eigen::Matrix2d::Identity()},
           {2, {3, 4}, false, Eigen::Matrix2d::Zero()}}};
}
template <>
msgs::AgentBeliefs Filled() {
  msgs::AgentBeliefs b;
  b.header = H("mapxy");
  b.detection_stamp_ns = 5;
  b.agents = {{1, {1, 2}, Eigen::Matrix2d::Identity(), {0.1, 0.2}, 7},
              {2, {3, 4}, Eigen::Matrix2d::Identity(), {0.3, 0.4}, 8}};
  return b;
}
template <>
msgs::RolloutRequest Filled() {
  msgs::RolloutRequest r;
  r.header = H("abcde");
  r.iteration = 3;
  r.seed = 4;
  r.params_hash = 5;
  r.deadline_ns = 6;
  r.samples = 64;
  r.robot_state = {1, 2, 3};
  r.goal = {4, 5};
  r.nominal = Eigen::Matrix2Xd::Ones(2, 3);
  r.agents = Filled<msgs::AgentBeliefs>().agents;
  r.shards = {{"w1", 0, 32}, {"w22", 32, 64}};
  r.path = Eigen::Matrix2Xd::Ones(2, 2);
  return r;
}
template <>
msgs::RolloutCosts Filled() {
  msgs::RolloutCosts c;
  c.header = H("m");
  c.iteration = 1;
  c.worker_id = "w123";
  c.params_hash = 2;
  c.begin = 0;
  c.end = 3;
  c.costs = {1, 2, 3};
  c.jittered = 1;
  c.non_finite = 2;
  c.compute_ns = 3;
  return c;
}
template <>
msgs::AgentForecast Filled() {
  msgs::AgentForecast f;
  f.header = H("ma");
  f.iteration = 2;
  f.dt = 0.05;
  msgs::ForecastStep s{{1, 2}, Eigen::Matrix2d::Identity(), {{1, 2}, {3, 4}}, 0.5};
  msgs::ForecastStep empty = s;
  empty.sigma_points.clear();
  f.agents = {{1, {s, empty, s}}, {2, {s}}};
  return f;
}
template <>
msgs::PlanMsg Filled() {
  msgs::PlanMsg p;
  p.header = H("plan");
  p.iteration = 9;
  p.detection_stamp_ns = 8;
  p.dt = 0.05;
  p.robot_state = {1, 2, 3};
  p.controls = Eigen::Matrix2Xd::Ones(2, 3);
  p.states = Eigen::Matrix3Xd::Ones(3, 4);
  p.min_cost = 1;
  p.effective_samples = 2;
  return p;
}
template <>
msgs::PlannerStatus Filled() {
  msgs::PlannerStatus s;
  s.header = H("p");
  s.iteration = 1;
  s.state = msgs::PlannerStatus::kStopped;
  s.reason = "stale";
  s.workers = {{"w1", true, 1, 2, 3}, {"w22", false, 4, 5, 6}};
  s.counters = {{"rejected_x", 1}, {"y", 2}};
  return s;
}
template <>
msgs::WorkerStatus Filled() {
  msgs::WorkerStatus w;
  w.header = H("wx");
  w.worker_id = "w1";
  w.params_hash = 1;
  w.threads = 2;
  w.shards_evaluated = 3;
  w.samples_evaluated = 4;
  w.counters = {{"a", 1}, {"bcd", 2}};
  return w;
}
template <>
msgs::EstimatorStatus Filled() {
  msgs::EstimatorStatus e;
  e.header = H("e");
  e.tracks = 1;
  e.detections_accepted = 2;
  e.counters = {{"abc", 1}};
  return e;
}
template <>
msgs::AgentStates Filled() {
  return {H("gt"), {{1, {1, 2}, {3, 4}}, {2, {5, 6}, {7, 8}}}};
}
template <>
msgs::ParticipantEntitiesInfo Filled() {
  msgs::ParticipantEntitiesInfo p;
  p.gid.fill(1);
  msgs::NodeEntitiesInfo n{"/", "node_a", {p.gid, p.gid}, {p.gid}};
  msgs::NodeEntitiesInfo m{"/ns", "b", {}, {p.gid}};
  p.nodes = {n, m};
  return p;
}
template <>
msgs::TfMessage Filled() {
  return {{{H("map"), "odom", {1, 2, 3}}, {H("odom"), "base_link", {4, 5, 6}}}};
}

template <>
msgs::OccupancyGrid Filled() {
  msgs::OccupancyGrid m;
  m.header = H("map");
  m.map_load_time_ns = 5;
  m.resolution = 0.05f;
  m.width = 3;
  m.height = 1;
  m.origin = {1, 2, 0};
  m.data = {0, 100, -1};
  return m;
}

template <class T>
Bytes Encode(const T& m) {
  return EncodeFastDdsSample(msgs::MessageTypeOf<T>::kValue, &m);
}

/// The first 4-byte aligned word (after the encapsulation) where a and b differ.
long FirstDifferentWord(const Bytes& a, const Bytes& b) {
  for (size_t i = 4; i + 4 <= std::min(a.size(), b.size()); i += 4) {
    if (std::memcmp(a.data() + i, b.data() + i, 4) != 0) return static_cast<long>(i);
  }
  return -1;
}

template <class T>
void CheckType(const char* name) {
  SCOPED_TRACE(name);
  const msgs::MessageType type = msgs::MessageTypeOf<T>::kValue;
  const Bytes valid = Encode(Filled<T>());
  std::string why;
  EXPECT_EQ(CheckSequenceLengths(type, valid.data(), valid.size(), &why), CdrCheck::kPasses) << why;
  std::string error;
  EXPECT_TRUE(DecodeFastDdsSample(type, valid.data(), valid.size(), &error)) << error;
  // The walk reaches the last byte: one byte short, it fails (truncated, or
  // a last sequence that no longer fits).
  EXPECT_NE(CheckSequenceLengths(type, valid.data(), valid.size() - 1, &why), CdrCheck::kPasses);
  // Big endian: the same layout, the lengths read the other way round.
  Bytes big = valid;
  big[1] = 0x00;
  // (Only the encapsulation is changed: lengths become huge and are refused,
  // unless every length is a palindrome; either way the walk must not crash.)
  CheckSequenceLengths(type, big.data(), big.size(), &why);
}

TEST(CdrBounds, EveryTypeFilledPassesAndIsWalkedToItsEnd) {
#define SIGMAPLAN_CHECK(domain, pkg, wire) CheckType<msgs::domain>(#domain);
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CHECK)
#undef SIGMAPLAN_CHECK
}

TEST(CdrBounds, EmptyDefaultsPass) {
  for (int t = 0; t <= static_cast<int>(msgs::MessageType::kOccupancyGrid); ++t) {
    const auto type = static_cast<msgs::MessageType>(t);
    const Bytes b = EncodeDefaultFastDdsSample(type);
    std::string why;
    EXPECT_EQ(CheckSequenceLengths(type, b.data(), b.size(), &why), CdrCheck::kPasses)
        << t << ": " << why;
  }
}

/// A sample at the type's ceiling whose sequence (found as the word where
/// `empty` and `one` differ) claims one element per byte left: refused by
/// the walk, and so by the reader's decoding. The decoding time is printed,
/// not asserted (docs/FAULTS.md has the measured figures).
template <class T>
void OnePerByteLeft(const char* name, const T& empty, const T& one) {
  SCOPED_TRACE(name);
  const msgs::MessageType type = msgs::MessageTypeOf<T>::kValue;
  Bytes b = Encode(empty);
  const long at = FirstDifferentWord(b, Encode(one));
  ASSERT_GT(at, 0);
  b.resize(msgs::MaxSampleBytes(type), 0);
  const auto n = static_cast<std::uint32_t>(b.size() - static_cast<size_t>(at) - 4);
  std::memcpy(b.data() + at, &n, 4);  // little endian, as encoded
  std::string why;
  EXPECT_EQ(CheckSequenceLengths(type, b.data(), b.size(), &why), CdrCheck::kSequenceTooLong);
  EXPECT_NE(why.find("bytes left"), std::string::npos) << why;
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  EXPECT_FALSE(DecodeFastDdsSample(type, b.data(), b.size(), &error));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Most of it is the copy into the payload (64 MiB for the largest types);
  // sizing the sequence first took 2.4-2.7 s for a 16 MiB Path.
  std::printf("%s: refused in %.1f ms: %s\n", name, ms, error.c_str());
}

TEST(CdrBounds, OneElementPerByteLeftIsRefusedBeforeAllocating) {
  msgs::Path path{H(), {}};
  msgs::Path path1 = path;
  path1.poses.push_back({H(), {0.0, 0.0, 0.0}});
  OnePerByteLeft("Path", path, path1);  // 2.4-2.7 s before the walk
  msgs::TfMessage tf, tf1;
  tf1.transforms.push_back({H(), "c", {}});
  OnePerByteLeft("TfMessage", tf, tf1);
  msgs::AgentDetections d{H(), {}}, d1 = d;
  d1.detections.push_back({});
  OnePerByteLeft("AgentDetections", d, d1);
  msgs::AgentBeliefs b{H(), 0, {}}, b1 = b;
  b1.agents.push_back({});
  OnePerByteLeft("AgentBeliefs", b, b1);
  msgs::RolloutCosts c, c1;
  c1.costs = {1.0};
  OnePerByteLeft("RolloutCosts", c, c1);  // doubles: 8 bytes each
  msgs::RolloutRequest r, r1;
  r1.nominal = Eigen::Matrix2Xd::Zero(2, 1);
  OnePerByteLeft("RolloutRequest", r, r1);
  msgs::MarkerArray m, m1{{msgs::Marker{}}};
  OnePerByteLeft("MarkerArray", m, m1);
  msgs::AgentForecast f, f1;
  f1.agents.push_back({});
  OnePerByteLeft("AgentForecast", f, f1);
  msgs::PlannerStatus s, s1;
  s1.workers.push_back({});
  OnePerByteLeft("PlannerStatus", s, s1);
  msgs::WorkerStatus w, w1;
  w1.counters.push_back({});
  OnePerByteLeft("WorkerStatus", w, w1);
  msgs::ParticipantEntitiesInfo p, p1;
  p1.nodes.push_back({});
  OnePerByteLeft("ParticipantEntitiesInfo", p, p1);
}

// A map's cells are bytes: a length of one per byte left fits (and the
// converter refuses the shape); one more than the bytes left is refused
// by the walk.
TEST(CdrBounds, MapCellsBeyondTheSampleAreRefused) {
  msgs::OccupancyGrid m = Filled<msgs::OccupancyGrid>();
  msgs::OccupancyGrid m1 = m;
  m.data.clear();
  m1.data = {0};
  Bytes b = Encode(m);
  const long at = FirstDifferentWord(b, Encode(m1));
  ASSERT_GT(at, 0);
  b.resize(msgs::MaxSampleBytes(msgs::MessageType::kOccupancyGrid), 0);
  const auto left = static_cast<std::uint32_t>(b.size() - static_cast<size_t>(at) - 4);
  std::string why, error;
  std::memcpy(b.data() + at, &left, 4);
  EXPECT_EQ(CheckSequenceLengths(msgs::MessageType::kOccupancyGrid, b.data(), b.size(), &why),
            CdrCheck::kPasses)
      << why;
  EXPECT_FALSE(DecodeFastDdsSample(msgs::MessageType::kOccupancyGrid, b.data(), b.size(), &error));
  EXPECT_NE(error.find("cells has"), std::string::npos) << error;
  const std::uint32_t more = left + 1;
  std::memcpy(b.data() + at, &more, 4);
  EXPECT_EQ(CheckSequenceLengths(msgs::MessageType::kOccupancyGrid, b.data(), b.size(), &why),
            CdrCheck::kSequenceTooLong);
}

TEST(CdrBounds, LengthsOf2p31And2p32m1AndTruncationsAreRefused) {
  const Bytes valid = Encode(Filled<msgs::RolloutRequest>());
  for (std::uint32_t v : {0x80000000u, 0xffffffffu}) {
    int refused = 0;
    for (size_t at = 4; at + 4 <= valid.size(); at += 4) {
      Bytes b = valid;
      std::memcpy(b.data() + at, &v, 4);
      std::string why;
      refused += CheckSequenceLengths(msgs::MessageType::kRolloutRequest, b.data(), b.size(),
                                      &why) != CdrCheck::kPasses;
    }
    EXPECT_GT(refused, 0);
  }
  for (size_t n = 4; n < valid.size(); ++n) {
    std::string why;
    EXPECT_NE(CheckSequenceLengths(msgs::MessageType::kRolloutRequest, valid.data(), n, &why),
              CdrCheck::kPasses)
        << n;
  }
}

}  // namespace
}  // namespace sigmaplan::transport::fastdds
