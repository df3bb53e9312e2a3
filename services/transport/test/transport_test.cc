// Every backend pair (Fast DDS and Cyclone DDS, each way and with itself)
// between participants of one process, on the loopback configurations and a
// domain of its own (SIGMAPLAN_TEST_DOMAIN): every message type makes the
// round trip field for field; wire names follow ROS 2.
#include "services/transport/transport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace sigmaplan::transport {
namespace {

// Matching a new writer and reader between participants already known to
// each other takes milliseconds; between Fast DDS and Cyclone DDS on a loaded
// machine a lost endpoint announcement waits for the next heartbeat (seen
// once in CI: no match within 10 s).
constexpr auto kMatchTimeout = std::chrono::seconds(30);
constexpr auto kReceiveTimeout = std::chrono::seconds(10);

ParticipantOptions Options(const std::string& backend, const std::string& name) {
  ParticipantOptions o;
  o.backend = backend;
  o.domain_id = SIGMAPLAN_TEST_DOMAIN;
  o.name = name;
  o.profiles_file = SIGMAPLAN_LOOPBACK_PROFILE;
  o.participant_profile = "sigmaplan_loopback";
  o.cyclonedds_config = SIGMAPLAN_CYCLONEDDS_LOOPBACK;
  return o;
}

/// Two participants per backend ("a" writes, "b" reads), made on first use
/// and deleted after the last test, before the vendors' own static state.
class Participants : public testing::Environment {
 public:
  static Participant& Get(const std::string& backend, const std::string& role) {
    auto& p = map_[backend + role];
    if (!p) p = CreateParticipant(Options(backend, "transport_test_" + role + "_" + backend));
    return *p;
  }
  void TearDown() override { map_.clear(); }

 private:
  static inline std::map<std::string, std::unique_ptr<Participant>> map_;
};
const testing::Environment* const kParticipants =
    testing::AddGlobalTestEnvironment(new Participants);

Participant& Get(const std::string& backend, const std::string& role) {
  return Participants::Get(backend, role);
}

/// Waits up to kMatchTimeout for `writer` and `reader` to match each other;
/// whether they did.
template <class W, class R>
bool WaitForMatch(const W& writer, const R& reader) {
  const auto give_up = std::chrono::steady_clock::now() + kMatchTimeout;
  while ((writer.matched() < 1 || reader.matched() < 1) &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return writer.matched() >= 1 && reader.matched() >= 1;
}

/// Sends `message` from a to b and returns what b received. It is written
/// again every kRewritePeriod until it arrives: right after both sides
/// report the match, a Fast DDS writer's first sample to a Cyclone DDS
/// reader was seen lost on a loaded machine (once in a CI run), and what
/// this checks is the types' mapping, not one-shot delivery.
template <class T>
T RoundTripBetween(Participant& a, Participant& b, const std::string& topic, const T& message) {
  constexpr auto kRewritePeriod = std::chrono::seconds(1);
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<T> received;
  auto reader = b.CreateReader<T>(topic, kRos2Default, [&](const T& m) {
    std::lock_guard<std::mutex> lock(mutex);
    received = m;
    cv.notify_all();
  });
  auto writer = a.CreateWriter<T>(topic, kRos2Default);
  EXPECT_TRUE(WaitForMatch(*writer, *reader)) << "no match on " << topic;
  std::unique_lock<std::mutex> lock(mutex);
  const auto give_up = std::chrono::steady_clock::now() + kReceiveTimeout;
  while (!received.has_value() && std::chrono::steady_clock::now() < give_up) {
    lock.unlock();
    EXPECT_TRUE(writer->Write(message));
    lock.lock();
    cv.wait_for(lock, kRewritePeriod, [&] { return received.has_value(); });
  }
  EXPECT_TRUE(received.has_value()) << "nothing received on " << topic;
  return received.value_or(T{});
}

struct Pair {
  std::string writer;  ///< backend of the writing participant
  std::string reader;
};

std::vector<Pair> AllPairs() {
  std::vector<Pair> pairs;
  for (const std::string& w : Backends()) {
    for (const std::string& r : Backends()) pairs.push_back({w, r});
  }
  return pairs;
}

std::string PairName(const testing::TestParamInfo<Pair>& info) {
  return info.param.writer + "_to_" + info.param.reader;
}

void PrintTo(const Pair& p, std::ostream* os) { *os << p.writer << " -> " << p.reader; }

class Transport : public testing::TestWithParam<Pair> {
 protected:
  /// Sends `message` from one participant and returns what the other received.
  template <class T>
  T RoundTrip(const std::string& topic, const T& message) {
    return RoundTripBetween(Get(GetParam().writer, "a"), Get(GetParam().reader, "b"), topic,
                            message);
  }
};

TEST(TransportNames, WireNamesFollowRos2) {
  EXPECT_STREQ(msgs::MessageTypeOf<msgs::TfMessage>::kDdsName, "tf2_msgs::msg::dds_::TFMessage_");
  EXPECT_STREQ(msgs::MessageTypeOf<msgs::ParticipantEntitiesInfo>::kDdsName,
               "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  EXPECT_STREQ(msgs::MessageTypeOf<msgs::Twist>::kDdsName, "geometry_msgs::msg::dds_::Twist_");
  EXPECT_STREQ(msgs::MessageTypeOf<msgs::PlanMsg>::kDdsName, "sigmaplan_msgs::msg::dds_::Plan_");
  EXPECT_EQ(RosTopic("/cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(RosTopic("odom"), "rt/odom");
}

// As rcl resolves a node's topic names: relative ones in its namespace,
// absolute ones as they are.
TEST(TransportNames, NamespacesResolveRelativeTopicNames) {
  EXPECT_EQ(ResolveRosName("/", "cmd_vel"), "/cmd_vel");
  EXPECT_EQ(ResolveRosName("/robot1", "cmd_vel"), "/robot1/cmd_vel");
  EXPECT_EQ(ResolveRosName("/fleet/robot1", "sigmaplan/beliefs"),
            "/fleet/robot1/sigmaplan/beliefs");
  EXPECT_EQ(ResolveRosName("/robot1", "/clock"), "/clock");
  for (const char* good : {"/", "/robot1", "/fleet/robot_1", "/_a/b2"}) {
    EXPECT_TRUE(IsRosNamespace(good)) << good;
  }
  for (const char* bad : {"", "robot1", "/robot1/", "//", "/a//b", "/1robot", "/a/2b", "/ro-bot"}) {
    EXPECT_FALSE(IsRosNamespace(bad)) << bad;
  }
  ParticipantOptions o = Options(kDefaultBackend, "transport_test_namespace");
  o.ros_namespace = "/robot1";
  auto p = CreateParticipant(o);
  EXPECT_EQ(p->ros_namespace(), "/robot1");
  EXPECT_EQ(p->Topic("cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(p->Topic("/clock"), "rt/clock");
  o.ros_namespace = "/robot1/";
  try {
    CreateParticipant(o);
    ADD_FAILURE() << "a participant in the namespace /robot1/";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/robot1/' is not a ROS 2 namespace"), std::string::npos)
        << e.what();
  }
}

TEST_P(Transport, TwistAndOdometry) {
  msgs::Twist t{{0.5, -0.25, 0.0}, {0.0, 0.0, 1.5}};
  const msgs::Twist t2 = RoundTrip("rt/test_cmd_vel", t);
  EXPECT_EQ(t2.linear, t.linear);
  EXPECT_EQ(t2.angular, t.angular);

  msgs::Odometry o;
  o.header = {-1'500'000'001, "map"};  // before the epoch: sec -2, nanosec 499999999
  o.child_frame_id = "base_link";
  o.pose = {1.0, -2.0, 0.75};
  o.twist = t;
  const msgs::Odometry o2 = RoundTrip("rt/test_odom", o);
  EXPECT_EQ(o2.header.stamp_ns, o.header.stamp_ns);
  EXPECT_EQ(o2.header.frame_id, "map");
  EXPECT_EQ(o2.child_frame_id, "base_link");
  EXPECT_EQ(o2.pose.x, 1.0);
  EXPECT_NEAR(o2.pose.yaw, 0.75, 1e-15);
  EXPECT_EQ(o2.twist.linear, t.linear);
}

TEST_P(Transport, RolloutRequestAndCosts) {
  msgs::RolloutRequest r;
  r.header.stamp_ns = 123;
  r.iteration = 7;
  r.seed = 0xffffffffffffffffull;
  r.params_hash = 42;
  r.deadline_ns = 99;
  r.samples = 500;
  r.robot_state = {1.0, 2.0, 3.0};
  r.goal = {-3.0, -2.0};
  r.nominal = Eigen::Matrix2Xd::Random(2, 40);
  msgs::AgentBeliefMsg b;
  b.id = 3;
  b.position = {0.1, 0.2};
  b.covariance << 0.05, 0.01, 0.01, 0.06;
  b.velocity = {3.0, 0.0};
  b.last_seen_ns = 120;
  r.agents = {b, b};
  r.shards = {{"w1", 0, 248}, {"w2", 248, 496}};
  r.path = Eigen::Matrix2Xd::Random(2, 8);
  r.obstruction_scale = 25.0;
  const msgs::RolloutRequest r2 = RoundTrip("rt/test_request", r);
  ASSERT_EQ(r2.nominal.cols(), r.nominal.cols());
  EXPECT_EQ(r2.seed, r.seed);
  EXPECT_EQ(r2.nominal, r.nominal);  // bit for bit
  ASSERT_EQ(r2.agents.size(), 2u);
  EXPECT_EQ(r2.agents[1].covariance, b.covariance);
  EXPECT_EQ(r2.agents[1].last_seen_ns, 120);
  ASSERT_EQ(r2.shards.size(), 2u);
  EXPECT_EQ(r2.shards[1].worker_id, "w2");
  EXPECT_EQ(r2.shards[1].end, 496u);
  EXPECT_EQ(r2.path, r.path);
  EXPECT_EQ(r2.obstruction_scale, 25.0);

  msgs::RolloutCosts c;
  c.iteration = 7;
  c.worker_id = "w1";
  c.begin = 8;
  c.end = 2008;
  c.costs = {1.0 / 3.0, 2.5e300, -0.0};
  c.costs.resize(2000, 7.0);  // beyond fastddsgen's nominal bound of 100 per sequence
  const msgs::RolloutCosts c2 = RoundTrip("rt/test_costs", c);
  EXPECT_EQ(c2.costs, c.costs);
  EXPECT_EQ(c2.worker_id, "w1");
}

TEST_P(Transport, DetectionsForecastAndStatus) {
  msgs::AgentDetections d;
  d.header = {5'000'000'000, "map"};
  d.detections.push_back({4, {1.0, 2.0}, true, Eigen::Matrix2d::Identity() * 0.01});
  const msgs::AgentDetections d2 = RoundTrip("rt/test_detections", d);
  ASSERT_EQ(d2.detections.size(), 1u);
  EXPECT_EQ(d2.detections[0].id, 4u);
  EXPECT_TRUE(d2.detections[0].has_covariance);
  EXPECT_EQ(d2.detections[0].covariance, d.detections[0].covariance);

  msgs::AgentForecast f;
  f.iteration = 2;
  f.dt = 0.05;
  msgs::ForecastStep s;
  s.mean = {1.0, 1.0};
  s.covariance = Eigen::Matrix2d::Identity();
  s.sigma_points = {{1.0, 2.0}, {3.0, 4.0}};
  s.min_lcb = 0.5;
  f.agents.push_back({9, {s, s}});
  const msgs::AgentForecast f2 = RoundTrip("rt/test_forecast", f);
  ASSERT_EQ(f2.agents.size(), 1u);
  ASSERT_EQ(f2.agents[0].steps.size(), 2u);
  EXPECT_EQ(f2.agents[0].steps[1].sigma_points[1], Eigen::Vector2d(3.0, 4.0));

  msgs::PlannerStatus p;
  p.state = msgs::PlannerStatus::kStopped;
  p.reason = "beliefs stale";
  p.workers.push_back({"w1", true, 3, 2, 1});
  p.counters.push_back({"rejected_odometry_non_finite", 2});
  const msgs::PlannerStatus p2 = RoundTrip("rt/test_status", p);
  EXPECT_EQ(p2.state, msgs::PlannerStatus::kStopped);
  EXPECT_EQ(p2.reason, p.reason);
  ASSERT_EQ(p2.workers.size(), 1u);
  EXPECT_EQ(p2.workers[0].shards_late, 1u);
  ASSERT_EQ(p2.counters.size(), 1u);
  EXPECT_EQ(p2.counters[0].count, 2u);
}

TEST_P(Transport, PathsMarkersPlansAndTheRest) {
  msgs::PoseStamped goal{{7, "map"}, {3.0, -1.0, -2.5}};
  const msgs::PoseStamped goal2 = RoundTrip("rt/test_goal", goal);
  EXPECT_EQ(goal2.header.stamp_ns, 7);
  EXPECT_EQ(goal2.pose.x, 3.0);
  EXPECT_NEAR(goal2.pose.yaw, -2.5, 1e-15);

  msgs::Path path;
  path.header = {8, "map"};
  path.poses = {goal, goal, goal};
  path.poses[2].header.frame_id = "odom";
  path.poses[2].pose.y = 1.0;
  const msgs::Path path2 = RoundTrip("rt/test_path", path);
  ASSERT_EQ(path2.poses.size(), 3u);
  EXPECT_EQ(path2.poses[2].header.frame_id, "odom");
  EXPECT_EQ(path2.poses[2].pose.y, 1.0);

  EXPECT_EQ(RoundTrip("rt/test_clock", msgs::Clock{1'234'567'890'123}).clock_ns, 1'234'567'890'123);

  msgs::MarkerArray markers;
  msgs::Marker m;
  m.header = {10, "map"};
  m.ns = "forecast";
  m.id = 5;
  m.type = msgs::Marker::kLineStrip;
  m.position = {1.0, 2.0, 0.1};
  m.yaw = 0.3;
  m.scale = {0.05, 0.0, 0.0};
  m.color = {0.25f, 0.5f, 0.75f, 1.0f};
  m.lifetime_ns = 250'000'000;
  m.points = {{0.0, 0.0, 0.0}, {1.0, 1.0, 0.0}};
  markers.markers = {m, msgs::Marker{}};
  markers.markers[1].action = msgs::Marker::kDeleteAll;
  const msgs::MarkerArray markers2 = RoundTrip("rt/test_markers", markers);
  ASSERT_EQ(markers2.markers.size(), 2u);
  const msgs::Marker& m2 = markers2.markers[0];
  EXPECT_EQ(m2.ns, "forecast");
  EXPECT_EQ(m2.type, msgs::Marker::kLineStrip);
  EXPECT_EQ(m2.position, m.position);
  EXPECT_NEAR(m2.yaw, 0.3, 1e-15);
  EXPECT_EQ(m2.color, m.color);
  EXPECT_EQ(m2.lifetime_ns, m.lifetime_ns);
  EXPECT_EQ(m2.points, m.points);
  EXPECT_EQ(markers2.markers[1].action, msgs::Marker::kDeleteAll);

  msgs::PlanMsg plan;
  plan.iteration = 3;
  plan.detection_stamp_ns = -5;
  plan.dt = 0.05;
  plan.robot_state = {1.0, 2.0, 0.5};
  plan.controls = Eigen::Matrix2Xd::Random(2, 40);
  plan.states = Eigen::Matrix3Xd::Random(3, 41);
  plan.min_cost = 12.5;
  plan.effective_samples = 33.0;
  const msgs::PlanMsg plan2 = RoundTrip("rt/test_plan", plan);
  EXPECT_EQ(plan2.controls, plan.controls);
  EXPECT_EQ(plan2.states, plan.states);
  EXPECT_EQ(plan2.detection_stamp_ns, -5);
  EXPECT_EQ(plan2.effective_samples, 33.0);

  msgs::AgentBeliefs beliefs;
  beliefs.detection_stamp_ns = 11;
  msgs::AgentBeliefMsg b;
  b.id = 2;
  b.covariance << 0.1, 0.02, 0.02, 0.2;
  beliefs.agents = {b};
  const msgs::AgentBeliefs beliefs2 = RoundTrip("rt/test_beliefs", beliefs);
  ASSERT_EQ(beliefs2.agents.size(), 1u);
  EXPECT_EQ(beliefs2.agents[0].covariance, b.covariance);
  EXPECT_EQ(beliefs2.detection_stamp_ns, 11);

  msgs::WorkerStatus w;
  w.worker_id = "w2";
  w.params_hash = 0xabcdef0123456789ull;
  w.threads = 2;
  w.counters = {{"shards_stale", 4}};
  const msgs::WorkerStatus w2 = RoundTrip("rt/test_worker_status", w);
  EXPECT_EQ(w2.worker_id, "w2");
  EXPECT_EQ(w2.params_hash, w.params_hash);
  ASSERT_EQ(w2.counters.size(), 1u);
  EXPECT_EQ(w2.counters[0].name, "shards_stale");

  msgs::EstimatorStatus e;
  e.tracks = 10;
  e.detections_accepted = 99;
  e.counters = {{"rejected_nan", 1}, {"rejected_frame", 2}};
  const msgs::EstimatorStatus e2 = RoundTrip("rt/test_estimator_status", e);
  EXPECT_EQ(e2.tracks, 10u);
  ASSERT_EQ(e2.counters.size(), 2u);
  EXPECT_EQ(e2.counters[1].count, 2u);

  msgs::AgentStates truth;
  truth.agents = {{1, {1.0, 2.0}, {0.5, 0.0}}};
  const msgs::AgentStates truth2 = RoundTrip("rt/test_truth", truth);
  ASSERT_EQ(truth2.agents.size(), 1u);
  EXPECT_EQ(truth2.agents[0].velocity, Eigen::Vector2d(0.5, 0.0));
}

/// A worker id one byte longer than msgs::kMaxWorkerIdLength is refused by
/// the reader's conversion (on_error), on every backend; one at the bound
/// arrives.
template <class T>
void RefusesLongWorkerIds(Participant& a, Participant& b, const std::string& topic,
                          const std::function<T(const std::string&)>& make) {
  SCOPED_TRACE(topic);
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::string> ids, errors;
  auto reader = b.CreateReader<T>(
      topic, kRos2Default,
      [&](const T& m) {
        std::lock_guard<std::mutex> lock(mutex);
        ids.push_back(m.worker_id);
        cv.notify_all();
      },
      [&](const std::string& what) {
        std::lock_guard<std::mutex> lock(mutex);
        errors.push_back(what);
        cv.notify_all();
      });
  auto writer = a.CreateWriter<T>(topic, kRos2Default);
  ASSERT_TRUE(WaitForMatch(*writer, *reader)) << "no match on " << topic;
  const std::string longest(msgs::kMaxWorkerIdLength, 'w');
  EXPECT_TRUE(writer->Write(make(longest + "w")));
  EXPECT_TRUE(writer->Write(make(longest)));
  std::unique_lock<std::mutex> lock(mutex);
  EXPECT_TRUE(cv.wait_for(lock, kReceiveTimeout, [&] { return !ids.empty() && !errors.empty(); }));
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], longest);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("worker id of 257 bytes, at most 256"), std::string::npos) << errors[0];
}

TEST_P(Transport, WorkerIdsAreBounded) {
  Participant& a = Get(GetParam().writer, "a");
  Participant& b = Get(GetParam().reader, "b");
  RefusesLongWorkerIds<msgs::WorkerStatus>(a, b, "rt/test_long_worker_status",
                                           [](const std::string& id) {
                                             msgs::WorkerStatus w;
                                             w.worker_id = id;
                                             return w;
                                           });
  RefusesLongWorkerIds<msgs::RolloutCosts>(a, b, "rt/test_long_costs", [](const std::string& id) {
    msgs::RolloutCosts c;
    c.worker_id = id;
    return c;
  });
}

INSTANTIATE_TEST_SUITE_P(Backends, Transport, testing::ValuesIn(AllPairs()), PairName);

/// The message of the exception `make` throws; "" if none.
template <class F>
std::string ErrorOf(F make) {
  try {
    make();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(TransportErrors, BadDomainMissingProfileOrConfigUnknownBackend) {
  for (const std::string& backend : Backends()) {
    ParticipantOptions o = Options(backend, "bad");
    o.domain_id = 300;
    EXPECT_NE(ErrorOf([&] { CreateParticipant(o); }).find("domain_id must be in [0, 232]"),
              std::string::npos);
  }
  ParticipantOptions o = Options("fastdds", "bad");
  o.participant_profile = "no_such_profile";
  EXPECT_NE(ErrorOf([&] { CreateParticipant(o); }).find("no Fast DDS participant profile"),
            std::string::npos);
  o = Options("fastdds", "bad");
  o.backend = "opendds";
  EXPECT_NE(ErrorOf([&] { CreateParticipant(o); }).find("unknown transport backend 'opendds'"),
            std::string::npos);
}

TEST(TransportErrors, CycloneConfigMissingOrDifferentInOneProcess) {
  if (Backends().size() < 2) GTEST_SKIP() << "built without Cyclone DDS";
  ParticipantOptions o = Options("cyclonedds", "bad");
  o.domain_id = SIGMAPLAN_TEST_DOMAIN + 1;  // a domain no participant here uses
  o.cyclonedds_config = "/nonexistent/cyclonedds.xml";
  EXPECT_NE(ErrorOf([&] { CreateParticipant(o); }).find("cannot create Cyclone DDS domain"),
            std::string::npos);
  // This process runs the test domain with the loopback configuration.
  Get("cyclonedds", "a");
  o.domain_id = SIGMAPLAN_TEST_DOMAIN;
  o.cyclonedds_config = SIGMAPLAN_CYCLONEDDS_LOOPBACK + std::string(".other");
  EXPECT_NE(ErrorOf([&] { CreateParticipant(o); }).find("already runs here with configuration"),
            std::string::npos);
}

// Each sample names the writer that sent it (Cyclone DDS: looked up from
// the sample's publication handle).
TEST_P(Transport, SamplesNameTheirWriter) {
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<SampleInfo> got;
  auto reader =
      Get(GetParam().reader, "b")
          .CreateReaderWithInfo<msgs::Twist>("rt/test_sample_info", kRos2Default,
                                             [&](const msgs::Twist&, const SampleInfo& info) {
                                               std::lock_guard<std::mutex> lock(mutex);
                                               got = info;
                                               cv.notify_all();
                                             });
  auto writer =
      Get(GetParam().writer, "a").CreateWriter<msgs::Twist>("rt/test_sample_info", kRos2Default);
  const auto give_up = std::chrono::steady_clock::now() + kMatchTimeout;
  while ((writer->matched() < 1 || reader->matched() < 1) &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(writer->Write(msgs::Twist{}));
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(cv.wait_until(lock, give_up, [&] { return got.has_value(); }));
  EXPECT_EQ(got->writer, writer->guid());
  EXPECT_TRUE(std::equal(got->writer.begin(), got->writer.begin() + 12,
                         Get(GetParam().writer, "a").guid().begin()));
}

TEST_P(Transport, TfMessage) {
  msgs::TfMessage tf;
  msgs::TransformStamped map_odom;
  map_odom.header = {5, "map"};
  map_odom.child_frame_id = "odom";
  map_odom.transform = {1.0, -2.0, 0.5};
  msgs::TransformStamped odom_base;
  odom_base.header = {6, "odom"};
  odom_base.child_frame_id = "base_link";
  odom_base.transform = {3.0, 4.0, -3.0};
  tf.transforms.push_back(map_odom);
  tf.transforms.push_back(odom_base);
  const msgs::TfMessage tf2 = RoundTrip("rt/test_tf", tf);
  ASSERT_EQ(tf2.transforms.size(), 2u);
  EXPECT_EQ(tf2.transforms[0].header.frame_id, "map");
  EXPECT_EQ(tf2.transforms[0].child_frame_id, "odom");
  EXPECT_EQ(tf2.transforms[1].header.stamp_ns, 6);
  EXPECT_EQ(tf2.transforms[1].transform.x, 3.0);
  EXPECT_EQ(tf2.transforms[1].transform.y, 4.0);
  EXPECT_NEAR(tf2.transforms[1].transform.yaw, -3.0, 1e-15);
  EXPECT_NEAR(tf2.transforms[0].transform.yaw, 0.5, 1e-15);
}

msgs::OccupancyGrid SmallMap() {
  msgs::OccupancyGrid m;
  m.header = {11, "map"};
  m.map_load_time_ns = -1'500'000'000;  // before 1970: sec -2, nanosec 5e8
  m.resolution = 0.05f;
  m.width = 3;
  m.height = 2;
  m.origin = {-1.5, 2.25, 0.0};
  m.data = {0, 100, -1, 50, 0, 100};
  return m;
}

TEST_P(Transport, OccupancyGrid) {
  const msgs::OccupancyGrid m = SmallMap();
  const msgs::OccupancyGrid m2 = RoundTrip("rt/test_map", m);
  EXPECT_EQ(m2.header.stamp_ns, 11);
  EXPECT_EQ(m2.header.frame_id, "map");
  EXPECT_EQ(m2.map_load_time_ns, -1'500'000'000);
  EXPECT_EQ(m2.resolution, 0.05f);
  EXPECT_EQ(m2.width, 3u);
  EXPECT_EQ(m2.height, 2u);
  EXPECT_EQ(m2.origin.x, -1.5);
  EXPECT_EQ(m2.origin.y, 2.25);
  EXPECT_EQ(m2.origin.yaw, 0.0);
  EXPECT_EQ(m2.data, m.data);
}

// A map whose data does not hold width x height cells is refused by the
// reader's converter (on_error), whichever backend wrote it.
TEST_P(Transport, OccupancyGridOfTheWrongShapeIsRefused) {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<msgs::OccupancyGrid> maps;
  std::vector<std::string> errors;
  auto reader = Get(GetParam().reader, "b")
                    .CreateReader<msgs::OccupancyGrid>(
                        "rt/test_map_shape", kRos2Default,
                        [&](const msgs::OccupancyGrid& m) {
                          std::lock_guard<std::mutex> lock(mutex);
                          maps.push_back(m);
                          cv.notify_all();
                        },
                        [&](const std::string& what) {
                          std::lock_guard<std::mutex> lock(mutex);
                          errors.push_back(what);
                          cv.notify_all();
                        });
  auto writer = Get(GetParam().writer, "a")
                    .CreateWriter<msgs::OccupancyGrid>("rt/test_map_shape", kRos2Default);
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  msgs::OccupancyGrid bad = SmallMap();
  bad.data.pop_back();
  EXPECT_TRUE(writer->Write(bad));
  EXPECT_TRUE(writer->Write(SmallMap()));
  std::unique_lock<std::mutex> lock(mutex);
  EXPECT_TRUE(cv.wait_for(lock, kReceiveTimeout, [&] { return !maps.empty() && !errors.empty(); }));
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].data.size(), 6u);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("occupancy grid of 3 x 2 cells has 5 values"), std::string::npos)
      << errors[0];
}

// A path of more than msgs::kMaxPathPoses poses is refused on both backends
// (within Fast DDS's byte ceiling, which Cyclone DDS does not apply), one at
// the bound is delivered. Each vendor with itself: these 14 MB samples, of
// about 220 UDP fragments each, did not cross between the vendors within
// 10 s (docs/DDS.md, "Large samples").
TEST_P(Transport, PathOfTooManyPosesIsRefused) {
  if (GetParam().writer != GetParam().reader) GTEST_SKIP() << "14 MB samples across vendors";
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::size_t> paths;  // poses of each path received
  std::vector<std::string> errors;
  auto reader = Get(GetParam().reader, "b")
                    .CreateReader<msgs::Path>(
                        "rt/test_path_poses", kRos2Default,
                        [&](const msgs::Path& m) {
                          std::lock_guard<std::mutex> lock(mutex);
                          paths.push_back(m.poses.size());
                          cv.notify_all();
                        },
                        [&](const std::string& what) {
                          std::lock_guard<std::mutex> lock(mutex);
                          errors.push_back(what);
                          cv.notify_all();
                        });
  auto writer =
      Get(GetParam().writer, "a").CreateWriter<msgs::Path>("rt/test_path_poses", kRos2Default);
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  msgs::Path path;
  path.poses.resize(msgs::kMaxPathPoses + 1);
  EXPECT_TRUE(writer->Write(path));
  path.poses.pop_back();
  EXPECT_TRUE(writer->Write(path));
  std::unique_lock<std::mutex> lock(mutex);
  EXPECT_TRUE(
      cv.wait_for(lock, kReceiveTimeout, [&] { return !paths.empty() && !errors.empty(); }));
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(paths[0], msgs::kMaxPathPoses);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("path of 200001 poses, at most 200000"), std::string::npos) << errors[0];
}

// Transient local, keep last 1 (a map server's QoS): a reader made after the
// map was written gets it, and only the newest.
// On a reader's own thread too: there the first samples can arrive while
// the reader is being made.
TEST_P(Transport, LateReaderGetsTheTransientLocalMap) {
  constexpr Qos kMap{Reliability::kReliable, Durability::kTransientLocal, 1};
  for (const Qos& reader_qos : {kMap, OnOwnThread(kMap, 1)}) {
    const std::string topic = reader_qos.delivery == Delivery::kOwnThread
                                  ? "rt/test_map_late_own_thread"
                                  : "rt/test_map_late";
    auto writer = Get(GetParam().writer, "a").CreateWriter<msgs::OccupancyGrid>(topic, kMap);
    msgs::OccupancyGrid old_map = SmallMap();
    old_map.data[0] = 100;
    EXPECT_TRUE(writer->Write(old_map));
    EXPECT_TRUE(writer->Write(SmallMap()));
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<msgs::OccupancyGrid> maps;
    auto on_map = [&](const msgs::OccupancyGrid& m) {
      std::lock_guard<std::mutex> lock(mutex);
      maps.push_back(m);
      cv.notify_all();
    };
    auto reader =
        Get(GetParam().reader, "b").CreateReader<msgs::OccupancyGrid>(topic, reader_qos, on_map);
    std::unique_lock<std::mutex> lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, kMatchTimeout, [&] { return !maps.empty(); })) << topic;
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // nothing else comes
    lock.lock();
    ASSERT_EQ(maps.size(), 1u) << topic;
    EXPECT_EQ(maps[0].data, SmallMap().data) << topic;
  }
}

// A reader on its own thread whose callback does not return (a sample that
// takes long to handle) holds up no other reader of the participant: the
// other topic's sample is delivered while it waits. Had both been on the
// receive thread, the second sample would have waited for the first
// callback (checked: the test then fails on every pair of backends).
TEST_P(Transport, AReaderOnItsOwnThreadHoldsUpNoOtherTopic) {
  std::mutex mutex;
  std::condition_variable cv;
  bool slow_entered = false, fast_received = false, slow_done = false;
  bool fast_during_slow = false;  // the fast sample came while the slow callback ran
  auto on_slow = [&](const msgs::Twist&) {
    std::unique_lock<std::mutex> lock(mutex);
    slow_entered = true;
    cv.notify_all();
    cv.wait_for(lock, kReceiveTimeout, [&] { return fast_received; });
    fast_during_slow = fast_received;
    slow_done = true;
    cv.notify_all();
  };
  auto on_fast = [&](const msgs::Twist&) {
    std::lock_guard<std::mutex> lock(mutex);
    fast_received = true;
    cv.notify_all();
  };
  Participant& b = Get(GetParam().reader, "b");
  auto slow =
      b.CreateReader<msgs::Twist>("rt/test_own_thread_slow", OnOwnThread(kRos2Default, 1), on_slow);
  auto fast = b.CreateReader<msgs::Twist>("rt/test_own_thread_fast", kRos2Default, on_fast);
  Participant& a = Get(GetParam().writer, "a");
  auto slow_writer = a.CreateWriter<msgs::Twist>("rt/test_own_thread_slow", kRos2Default);
  auto fast_writer = a.CreateWriter<msgs::Twist>("rt/test_own_thread_fast", kRos2Default);
  ASSERT_TRUE(WaitForMatch(*slow_writer, *slow));
  ASSERT_TRUE(WaitForMatch(*fast_writer, *fast));
  std::unique_lock<std::mutex> lock(mutex);
  const auto give_up = std::chrono::steady_clock::now() + kReceiveTimeout;
  while (!slow_entered && std::chrono::steady_clock::now() < give_up) {
    lock.unlock();
    EXPECT_TRUE(slow_writer->Write(msgs::Twist{}));
    lock.lock();
    cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return slow_entered; });
  }
  ASSERT_TRUE(slow_entered) << "nothing received on the slow topic";
  lock.unlock();
  EXPECT_TRUE(fast_writer->Write(msgs::Twist{}));
  lock.lock();
  cv.wait_for(lock, kReceiveTimeout, [&] { return slow_done; });
  EXPECT_TRUE(fast_during_slow) << "the fast topic waited for the slow topic's callback";
}

TEST_P(Transport, ParticipantEntitiesInfo) {
  msgs::ParticipantEntitiesInfo info;
  info.gid[0] = 1;
  info.gid[15] = 2;
  msgs::NodeEntitiesInfo node{"/robots", "planner", {info.gid}, {info.gid, info.gid}};
  node.writer_gids[1][23] = 3;
  info.nodes = {node, {"/", "other", {}, {}}};
  const msgs::ParticipantEntitiesInfo info2 = RoundTrip("test_discovery_info", info);
  EXPECT_EQ(info2.gid, info.gid);
  ASSERT_EQ(info2.nodes.size(), 2u);
  EXPECT_EQ(info2.nodes[0].node_namespace, "/robots");
  EXPECT_EQ(info2.nodes[0].node_name, "planner");
  EXPECT_EQ(info2.nodes[0].reader_gids, node.reader_gids);
  EXPECT_EQ(info2.nodes[0].writer_gids, node.writer_gids);
  EXPECT_EQ(info2.nodes[1].node_name, "other");
  EXPECT_TRUE(info2.nodes[1].writer_gids.empty());
}

/// A participant announced as a ROS 2 node publishes, on ros_discovery_info,
/// its own GID and exactly the GIDs of the writers and readers made through
/// it, before and after the announcement (not the announcement's writer);
/// each GID is its entity's GUID, which starts with the participant's prefix.
TEST_P(Transport, AnnouncesTheRosNodeWithItsEntities) {
  auto node = CreateParticipant(Options(GetParam().writer, "transport_test_node"));
  auto before = node->CreateWriter<msgs::Twist>("rt/test_graph_cmd", kRos2Default);
  node->AnnounceRosNode("graph_test_node");
  auto after = node->CreateReader<msgs::Odometry>("rt/test_graph_odom", kRos2Default,
                                                  [](const msgs::Odometry&) {});
  const msgs::Gid gid = GidOf(node->guid());

  std::mutex mutex;
  std::condition_variable cv;
  std::optional<msgs::ParticipantEntitiesInfo> latest;
  auto reader =
      Get(GetParam().reader, "b")
          .CreateReader<msgs::ParticipantEntitiesInfo>(
              kRosDiscoveryTopic, {Reliability::kReliable, Durability::kTransientLocal, 1},
              [&](const msgs::ParticipantEntitiesInfo& m) {
                std::lock_guard<std::mutex> lock(mutex);
                if (m.gid == gid) latest = m;
                cv.notify_all();
              });
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, kMatchTimeout, [&] {
    return latest.has_value() && latest->nodes.size() == 1 &&
           latest->nodes[0].reader_gids.size() == 1;
  })) << "no announcement with the reader";
  const msgs::NodeEntitiesInfo& info = latest->nodes[0];
  EXPECT_EQ(info.node_namespace, "/");
  EXPECT_EQ(info.node_name, "graph_test_node");
  EXPECT_EQ(info.writer_gids, std::vector<msgs::Gid>{GidOf(before->guid())});
  EXPECT_EQ(info.reader_gids, std::vector<msgs::Gid>{GidOf(after->guid())});
  for (const msgs::Gid& entity : {info.writer_gids[0], info.reader_gids[0]}) {
    EXPECT_TRUE(std::equal(gid.begin(), gid.begin() + 12, entity.begin())) << "prefix";
    EXPECT_NE(entity, gid);
    EXPECT_TRUE(
        std::all_of(entity.begin() + 16, entity.end(), [](std::uint8_t b) { return b == 0; }));
  }
}

/// A peer whose QoS cannot match is reported by the side that notices it: a
/// best-effort writer to our reliable reader (requested), a transient-local
/// reader of our volatile writer (offered), each naming the policy.
TEST_P(Transport, IncompatibleQosIsReported) {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<QosEvent> events;
  ParticipantOptions options = Options(GetParam().writer, "transport_test_qos");
  options.on_qos_event = [&](const QosEvent& e) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back(e);
    cv.notify_all();
  };
  auto ours = CreateParticipant(options);
  auto reader = ours->CreateReader<msgs::Twist>("rt/test_qos_reliable", kRos2Default,
                                                [](const msgs::Twist&) {});
  auto writer = ours->CreateWriter<msgs::Twist>("rt/test_qos_volatile", kRos2Default);
  Participant& peer = Get(GetParam().reader, "b");
  auto best_effort = peer.CreateWriter<msgs::Twist>("rt/test_qos_reliable", kSensorData);
  auto transient = peer.CreateReader<msgs::Twist>(
      "rt/test_qos_volatile", {Reliability::kReliable, Durability::kTransientLocal, 1},
      [](const msgs::Twist&) {});
  auto has = [&](QosEvent::Kind kind, const char* topic, const char* policy) {
    return std::any_of(events.begin(), events.end(), [&](const QosEvent& e) {
      return e.kind == kind && e.topic == topic && e.policy == policy && e.total >= 1;
    });
  };
  std::unique_lock<std::mutex> lock(mutex);
  EXPECT_TRUE(cv.wait_for(lock, kMatchTimeout,
                          [&] {
                            return has(QosEvent::Kind::kRequestedIncompatibleQos,
                                       "rt/test_qos_reliable", "RELIABILITY") &&
                                   has(QosEvent::Kind::kOfferedIncompatibleQos,
                                       "rt/test_qos_volatile", "DURABILITY");
                          }))
      << events.size() << " events";
  EXPECT_EQ(reader->matched(), 0);
  EXPECT_EQ(writer->matched(), 0);
}

TEST(TransportNames, QosPoliciesAndEvents) {
  EXPECT_EQ(QosPolicyName(2), "DURABILITY");
  EXPECT_EQ(QosPolicyName(11), "RELIABILITY");
  EXPECT_EQ(QosPolicyName(23), "DATA_REPRESENTATION");
  EXPECT_EQ(QosPolicyName(99), "policy 99");
  EXPECT_STREQ(QosEventName(QosEvent::Kind::kRequestedIncompatibleQos),
               "requested_incompatible_qos");
}

/// Two participants of one backend share its domain; deleting one keeps the
/// other working (Cyclone: the domain lives until its last participant).
TEST(TransportLifetime, AParticipantMayGoWhileAnotherStays) {
  for (const std::string& backend : Backends()) {
    auto extra = CreateParticipant(Options(backend, "transport_test_extra"));
    extra.reset();
    const msgs::Twist t{{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}};
    EXPECT_EQ(RoundTripBetween(Get(backend, "a"), Get(backend, "b"), "rt/test_lifetime", t).linear,
              t.linear)
        << backend;
  }
}

}  // namespace
}  // namespace sigmaplan::transport
