// A campaign of malformed and adversarial samples on every topic of a
// running pipeline, from a peer that is no sigmaplan process.
//
// Raw bytes go out through a Fast DDS writer of a byte-copying type
// registered under each real type name ("sigmaplan_msgs::msg::dds_::Plan_",
// "geometry_msgs::msg::dds_::Twist_", ...), so that they reach the readers of
// either vendor as any peer's samples would: random bytes, valid samples cut
// short, valid samples with bits flipped, unknown encapsulations, boolean
// bytes other than 0 and 1, sequence and string lengths of 2^31, 2^32 - 1 and
// "all the bytes left", strings without their terminator, well-formed
// samples just under and just over their type's size ceiling, and samples
// whose first sequence claims one element per byte left (the most a CDR
// reader lets through before it allocates). Each sample is first decoded
// here as a Fast DDS reader would (DecodeFastDdsSample): one that does not
// decode is sent and must be counted; one that decodes is sent only where
// every reader of the pipeline refuses it on its content (a frame of ours, a
// parameter hash that is not the deployment's, a value that is not finite),
// else it is skipped, so the campaign cannot steer the robot. Next to the
// raw bytes, typed extremes through a normal writer of --backend: NaN,
// infinite and 1e308 values, stamps in 2038 and before 1970, frames of
// nobody, empty and shapeless plans.
//
// Every --period-ms one small sample on each topic, of a kind drawn at
// random; every --big-period-ms one big sample, from a writer of its own and
// acknowledged before the next, each big kind on each topic that is read
// once (the campaign lasts until they all went, at least --seconds); every
// --typed-period-ms one typed extreme in turn.
//
// Every random choice comes from --seed (printed). The campaign starts when
// the planner reports PLANNING (exit 1 if it does not within 30 s); then the
// tool prints what it sent per topic and kind, the planner's planning rate
// during the campaign (its PLANNING statuses per second) and what the
// planner, the estimator and the workers counted (their status messages),
// and checks: each process named in --expect-malformed (those reading with
// Fast DDS) counted rejected_malformed:<topic> for every topic it reads, at
// least half of the undecodable samples sent there, and each refusal reason
// of the typed extremes was counted. Exit 0 if all were.
//   raw_inject --config FILE --domain ID [--backend NAME] [--seconds S]
//              [--seed N] [--workers w1,w2] [--expect-malformed planner,w1,...]
//              [--period-ms MS] [--big-period-ms MS] [--typed-period-ms MS]
//              [--dry-run]
#include <algorithm>
#include <any>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "services/nodes/node.h"
#include "services/transport/fastdds/fastdds_participant.h"
#include "services/transport/fastdds/raw_bytes_type.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;
using Bytes = std::vector<std::uint8_t>;
using Clock = std::chrono::steady_clock;

/// Frames, worker ids and namespaces of the campaign: no process uses them.
const std::string kOurs = "raw_inject";
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// 2038-01-19T03:14:07Z, the last second builtin_interfaces/Time can hold.
constexpr std::int64_t k2038Ns =
    std::int64_t{std::numeric_limits<std::int32_t>::max()} * 1'000'000'000;
/// 1901-12-13T20:45:52Z, the first.
constexpr std::int64_t kBefore1970Ns =
    std::int64_t{std::numeric_limits<std::int32_t>::min()} * 1'000'000'000;

bool Ours(const std::string& s) { return s.rfind(kOurs, 0) == 0; }
bool Finite(double v) { return std::isfinite(v); }
bool Far(double v) { return !std::isfinite(v) || std::abs(v) > 1e6; }

using RawType = transport::fastdds::RawBytesType;

/// What the campaign needs to know of the deployment.
struct Deployment {
  std::string frame;             ///< the planning frame
  std::uint64_t params_hash{0};  ///< the deployment's: a sample with another is refused
  int samples{0}, horizon{0};
  /// The stamp of the base samples: fixed, so that two grown samples differ
  /// only where their element count does.
  std::int64_t stamp_ns{0};
  std::uint64_t other_hash() const { return params_hash ^ 0x5a5a5a5a5a5a5a5aULL; }
};

// ---- per type: a base sample every reader refuses by content, a grown one
// (its main sequence or string of n elements), and whether a decoded sample
// is refused by every reader of the pipeline ("harmless") ----

template <class T>
struct Spec;

template <>
struct Spec<msgs::Twist> {
  // No frame: only a non-finite command is refused (by the simulator).
  static msgs::Twist Base(const Deployment&) {
    msgs::Twist t;
    t.linear = Eigen::Vector3d::Constant(kNan);
    t.angular = Eigen::Vector3d::Constant(kNan);
    return t;
  }
  static constexpr bool kGrows = false;
  static msgs::Twist Grown(const Deployment& d, long) { return Base(d); }
  static bool Harmless(const Deployment&, const msgs::Twist& m) {
    return !m.linear.allFinite() || !m.angular.allFinite();
  }
};

template <>
struct Spec<msgs::PoseStamped> {
  static msgs::PoseStamped Base(const Deployment& d) {
    return {{d.stamp_ns, kOurs}, {1.0, 1.0, 0.0}};
  }
  static constexpr bool kGrows = true;  // the frame id
  static msgs::PoseStamped Grown(const Deployment& d, long n) {
    msgs::PoseStamped m = Base(d);
    m.header.frame_id += std::string(static_cast<size_t>(n), 'x');
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::PoseStamped& m) {
    // An empty frame is the planning frame: only ours is refused as a frame.
    return Ours(m.header.frame_id) || Far(m.pose.x) || Far(m.pose.y);
  }
};

template <>
struct Spec<msgs::Odometry> {
  static msgs::Odometry Base(const Deployment& d) {
    msgs::Odometry m;
    m.header = {d.stamp_ns, kOurs};
    m.child_frame_id = kOurs + "_base";
    m.pose = {1.0, 1.0, 0.0};
    return m;
  }
  static constexpr bool kGrows = true;  // the child frame id
  static msgs::Odometry Grown(const Deployment& d, long n) {
    msgs::Odometry m = Base(d);
    m.child_frame_id += std::string(static_cast<size_t>(n), 'x');
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::Odometry& m) {
    // In a frame of ours, odometry has no transform to the planning frame
    // (our transforms never name another frame: Spec<TfMessage>).
    return Ours(m.header.frame_id) || Far(m.pose.x) || Far(m.pose.y) || !Finite(m.pose.yaw);
  }
};

template <>
struct Spec<msgs::Path> {
  static msgs::Path Base(const Deployment& d) { return Grown(d, 3); }
  static constexpr bool kGrows = true;
  static msgs::Path Grown(const Deployment& d, long n) {
    msgs::Path m;
    m.header = {d.stamp_ns, kOurs};
    for (long i = 0; i < n; ++i) {
      m.poses.push_back({{m.header.stamp_ns, kOurs}, {1.0 + 1e-3 * i, 1.0, 0.0}});
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::Path& m) {
    if (m.poses.empty()) return true;
    for (const msgs::PoseStamped& p : m.poses) {
      if (Far(p.pose.x) || Far(p.pose.y)) return true;
    }
    const std::string& end = m.poses.back().header.frame_id;
    return Ours(end.empty() ? m.header.frame_id : end);
  }
};

template <>
struct Spec<msgs::OccupancyGrid> {
  static msgs::OccupancyGrid Base(const Deployment& d) {
    msgs::OccupancyGrid m;
    m.header = {d.stamp_ns, kOurs};
    m.resolution = 0.05f;
    m.width = 2;
    m.height = 2;
    m.data = {0, 100, -1, 0};
    return m;
  }
  static constexpr bool kGrows = true;  // the frame id (the cells must match the width)
  static msgs::OccupancyGrid Grown(const Deployment& d, long n) {
    msgs::OccupancyGrid m = Base(d);
    m.header.frame_id += std::string(static_cast<size_t>(n), 'x');
    return m;
  }
  static bool Harmless(const Deployment& d, const msgs::OccupancyGrid& m) {
    return m.header.frame_id != d.frame;  // refused by the planner and the workers
  }
};

template <>
struct Spec<msgs::Clock> {
  static msgs::Clock Base(const Deployment&) { return {kBefore1970Ns}; }
  static constexpr bool kGrows = false;
  static msgs::Clock Grown(const Deployment& d, long) { return Base(d); }
  static bool Harmless(const Deployment&, const msgs::Clock&) { return true; }  // not read
};

template <>
struct Spec<msgs::MarkerArray> {
  static msgs::MarkerArray Base(const Deployment& d) { return Grown(d, 2); }
  static constexpr bool kGrows = true;
  static msgs::MarkerArray Grown(const Deployment& d, long n) {
    msgs::MarkerArray m;
    for (long i = 0; i < n; ++i) {
      msgs::Marker k;
      k.header = {d.stamp_ns, kOurs};
      k.ns = kOurs;
      k.id = static_cast<std::int32_t>(i);
      k.points = {Eigen::Vector3d(kNan, kInf, 1e308)};
      m.markers.push_back(k);
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::MarkerArray&) { return true; }  // not read
};

template <>
struct Spec<msgs::AgentDetections> {
  static msgs::AgentDetections Base(const Deployment& d) { return Grown(d, 2); }
  static constexpr bool kGrows = true;
  static msgs::AgentDetections Grown(const Deployment& d, long n) {
    msgs::AgentDetections m;
    m.header = {d.stamp_ns, kOurs};
    for (long i = 0; i < n; ++i) {
      m.detections.push_back({static_cast<std::uint32_t>(7000 + i),
                              {1.0, 2.0},
                              i % 2 == 0,
                              Eigen::Matrix2d::Identity()});
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::AgentDetections& m) {
    return Ours(m.header.frame_id);  // refused by frame before anything else
  }
};

template <>
struct Spec<msgs::AgentBeliefs> {
  static msgs::AgentBeliefs Base(const Deployment& d) { return Grown(d, 2); }
  static constexpr bool kGrows = true;
  static msgs::AgentBeliefs Grown(const Deployment& d, long n) {
    msgs::AgentBeliefs m;
    m.header = {d.stamp_ns, kOurs};
    m.detection_stamp_ns = m.header.stamp_ns;
    for (long i = 0; i < n; ++i) {
      m.agents.push_back({static_cast<std::uint32_t>(7000 + i),
                          {1.0, 2.0},
                          Eigen::Matrix2d::Identity(),
                          {0.5, 0.0},
                          m.header.stamp_ns});
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::AgentBeliefs& m) {
    return Ours(m.header.frame_id);
  }
};

template <>
struct Spec<msgs::RolloutRequest> {
  static msgs::RolloutRequest Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;  // the agents
  static msgs::RolloutRequest Grown(const Deployment& d, long n) {
    msgs::RolloutRequest m;
    m.header = {d.stamp_ns, kOurs};
    m.iteration = 0xffffffffu;
    m.seed = 1;
    m.params_hash = d.other_hash();
    m.deadline_ns = k2038Ns;
    m.samples = static_cast<std::uint32_t>(d.samples);
    m.nominal = Eigen::Matrix2Xd::Zero(2, d.horizon);
    for (long i = 0; i < n; ++i) {
      m.agents.push_back(
          {static_cast<std::uint32_t>(i), {1.0, 2.0}, Eigen::Matrix2d::Identity(), {0.0, 0.0}, 0});
    }
    m.shards.push_back({"w1", 0, static_cast<std::uint32_t>(d.samples)});
    m.path = Eigen::Matrix2Xd::Zero(2, 2);
    return m;
  }
  static bool Harmless(const Deployment& d, const msgs::RolloutRequest& m) {
    return m.params_hash != d.params_hash;  // refused first
  }
};

template <>
struct Spec<msgs::RolloutCosts> {
  static msgs::RolloutCosts Base(const Deployment& d) { return Grown(d, 4); }
  static constexpr bool kGrows = true;
  static msgs::RolloutCosts Grown(const Deployment& d, long n) {
    msgs::RolloutCosts m;
    m.header = {d.stamp_ns, kOurs};
    m.iteration = 0xffffffffu;
    m.worker_id = kOurs;
    m.params_hash = d.other_hash();
    m.begin = 0;
    m.end = 4;  // fixed: grown samples differ first in the length of costs
    for (long i = 0; i < n; ++i) m.costs.push_back(i % 3 == 0 ? kNan : i % 3 == 1 ? kInf : -1e308);
    return m;
  }
  static bool Harmless(const Deployment& d, const msgs::RolloutCosts& m) {
    return m.params_hash != d.params_hash;  // old iteration or refused costs
  }
};

template <>
struct Spec<msgs::AgentForecast> {
  static msgs::AgentForecast Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;
  static msgs::AgentForecast Grown(const Deployment& d, long n) {
    msgs::AgentForecast m;
    m.header = {d.stamp_ns, kOurs};
    m.dt = kNan;
    for (long i = 0; i < n; ++i) {
      msgs::AgentPrediction p;
      p.id = static_cast<std::uint32_t>(i);
      p.steps.push_back({{kNan, 1e308}, Eigen::Matrix2d::Identity(), {{1.0, 2.0}}, kInf});
      m.agents.push_back(p);
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::AgentForecast&) { return true; }  // not read
};

template <>
struct Spec<msgs::PlanMsg> {
  static msgs::PlanMsg Base(const Deployment& d) { return Grown(d, 3); }
  static constexpr bool kGrows = true;  // the horizon
  static msgs::PlanMsg Grown(const Deployment&, long n) {
    msgs::PlanMsg m;
    m.header = {0, kOurs};      // stamped at 0: the simulator's latency match drops it at once
    m.iteration = 0xffffffffu;  // no worker's request
    m.dt = 0.05;
    m.controls = Eigen::Matrix2Xd::Constant(2, n, kNan);
    m.states = Eigen::Matrix3Xd::Constant(3, n + 1, 1e308);
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::PlanMsg& m) {
    return m.iteration == 0xffffffffu && m.header.stamp_ns <= 0;
  }
};

template <>
struct Spec<msgs::PlannerStatus> {
  static msgs::PlannerStatus Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;  // the workers
  static msgs::PlannerStatus Grown(const Deployment&, long n) {
    msgs::PlannerStatus m;
    m.header = {0, kOurs};
    m.state = msgs::PlannerStatus::kWaiting;
    m.reason = kOurs;
    m.detection_stamp_ns = -1;
    for (long i = 0; i < n; ++i) m.workers.push_back({kOurs, true, 1, 1, 1});
    m.counters.push_back({kOurs, 1});
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::PlannerStatus& m) {
    // The simulator keeps the last status for its summary: one that is
    // WAITING adds nothing to it (no samples, no stop), and the planner's
    // next one replaces it.
    return m.state == msgs::PlannerStatus::kWaiting && m.detection_stamp_ns < 0 &&
           Ours(m.header.frame_id);
  }
};

template <>
struct Spec<msgs::WorkerStatus> {
  static msgs::WorkerStatus Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;  // the counters
  static msgs::WorkerStatus Grown(const Deployment& d, long n) {
    msgs::WorkerStatus m;
    m.header = {d.stamp_ns, kOurs};
    m.worker_id = kOurs;
    m.params_hash = d.other_hash();
    for (long i = 0; i < n; ++i) m.counters.push_back({kOurs, static_cast<std::uint64_t>(i)});
    return m;
  }
  static bool Harmless(const Deployment& d, const msgs::WorkerStatus& m) {
    // Another hash: known to the planner (a table of at most 64), never alive.
    return m.params_hash != d.params_hash;
  }
};

template <>
struct Spec<msgs::EstimatorStatus> {
  static msgs::EstimatorStatus Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;
  static msgs::EstimatorStatus Grown(const Deployment&, long n) {
    msgs::EstimatorStatus m;
    m.header = {k2038Ns, kOurs};
    for (long i = 0; i < n; ++i) m.counters.push_back({kOurs, 1});
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::EstimatorStatus& m) {
    return Ours(m.header.frame_id);  // read by this tool only, which ignores ours
  }
};

template <>
struct Spec<msgs::AgentStates> {
  static msgs::AgentStates Base(const Deployment& d) { return Grown(d, 2); }
  static constexpr bool kGrows = true;
  static msgs::AgentStates Grown(const Deployment&, long n) {
    msgs::AgentStates m;
    m.header = {kBefore1970Ns, kOurs};
    for (long i = 0; i < n; ++i)
      m.agents.push_back({static_cast<std::uint32_t>(i), {kNan, kInf}, {1e308, 0}});
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::AgentStates&) { return true; }  // not read
};

template <>
struct Spec<msgs::ParticipantEntitiesInfo> {
  static msgs::ParticipantEntitiesInfo Base(const Deployment& d) { return Grown(d, 1); }
  static constexpr bool kGrows = true;
  static msgs::ParticipantEntitiesInfo Grown(const Deployment&, long n) {
    msgs::ParticipantEntitiesInfo m;
    m.gid.fill(0xee);
    for (long i = 0; i < n; ++i) {
      msgs::NodeEntitiesInfo node;
      node.node_namespace = "/";
      node.node_name = kOurs;
      node.reader_gids.push_back(m.gid);
      m.nodes.push_back(node);
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::ParticipantEntitiesInfo&) {
    return true;  // no process reads ros_discovery_info
  }
};

template <>
struct Spec<msgs::TfMessage> {
  static msgs::TfMessage Base(const Deployment& d) { return Grown(d, 2); }
  static constexpr bool kGrows = true;
  static msgs::TfMessage Grown(const Deployment& d, long n) {
    msgs::TfMessage m;
    for (long i = 0; i < n; ++i) {
      // Not finite: refused, never kept (a flood of new frames cannot fill
      // the planner's tree).
      m.transforms.push_back({{d.stamp_ns, kOurs + "_parent"}, kOurs + "_child", {kNan, 1.0, 0.0}});
    }
    return m;
  }
  static bool Harmless(const Deployment&, const msgs::TfMessage& m) {
    for (const msgs::TransformStamped& t : m.transforms) {
      const bool refused = !Finite(t.transform.x) || !Finite(t.transform.y) ||
                           !Finite(t.transform.yaw) || Far(t.transform.x) || Far(t.transform.y);
      // A transform that is kept must stay among our own frames.
      if (!refused && !(Ours(t.header.frame_id) && Ours(t.child_frame_id))) return false;
    }
    return true;
  }
};

// ---- the mutations ----

enum class Kind {
  kRandomBytes,
  kTruncated,
  kBitFlips,
  kBadEncapsulation,
  kBadBoolean,
  kLength2p31,
  kLength2p32m1,
  kLengthRemaining,
  kNoTerminator,
  kNearBoundUnder,
  kNearBoundOver,
  kOnePerByteLeft,
  kCount
};

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kRandomBytes:
      return "random_bytes";
    case Kind::kTruncated:
      return "truncated";
    case Kind::kBitFlips:
      return "bit_flips";
    case Kind::kBadEncapsulation:
      return "bad_encapsulation";
    case Kind::kBadBoolean:
      return "bad_boolean";
    case Kind::kLength2p31:
      return "length_2^31";
    case Kind::kLength2p32m1:
      return "length_2^32-1";
    case Kind::kLengthRemaining:
      return "length_remaining";
    case Kind::kNoTerminator:
      return "no_terminator";
    case Kind::kNearBoundUnder:
      return "near_bound_under";
    case Kind::kNearBoundOver:
      return "near_bound_over";
    case Kind::kOnePerByteLeft:
      return "one_per_byte_left";
    case Kind::kCount:
      break;
  }
  return "?";
}

/// Whether a kind is big (sent now and then, not every round).
bool Big(Kind k) {
  return k == Kind::kNearBoundUnder || k == Kind::kNearBoundOver || k == Kind::kOnePerByteLeft;
}

/// The first 4-byte aligned word (after the encapsulation) where a and b differ.
long FirstDifferentWord(const Bytes& a, const Bytes& b) {
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 4; i + 4 <= n; i += 4) {
    if (std::memcmp(a.data() + i, b.data() + i, 4) != 0) return static_cast<long>(i);
  }
  return -1;
}

void PutWord(Bytes* b, size_t at, std::uint32_t v) {
  // Little endian, as the encapsulation of every base sample says (CDR_LE).
  for (int i = 0; i < 4; ++i) (*b)[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

/// One topic of the campaign, type-erased.
struct Target {
  std::string topic;  ///< ROS name
  std::string wire;   ///< DDS topic name
  msgs::MessageType type{};
  std::string type_name;
  bool transient_local{false};       ///< its readers ask for it (tf_static)
  std::vector<std::string> readers;  ///< processes of the pipeline reading it
  std::uint32_t max_bytes{0};
  Bytes valid;                       ///< the base sample, serialised
  std::vector<long> bool_at;         ///< offsets of boolean bytes in `valid`
  long terminator_at{-1};            ///< the 0 after our frame string in `valid`
  long length_at{-1};                ///< the main sequence's (or string's) length word in `grown0`
  Bytes grown0;                      ///< the grown sample with no element
  std::function<Bytes(long)> grown;  ///< serialised, with n elements
  std::function<bool(const std::any&)> harmless;
  std::vector<Kind> kinds;  ///< the small kinds that apply
  // Filled while running.
  fdds::DataWriter* writer{nullptr};      ///< the small samples, one a round
  fdds::DataWriter* big_writer{nullptr};  ///< the big ones, each acknowledged before the next
  /// "<kind> malformed", "<kind> refused_by_content", "skipped (...)", ...
  std::map<std::string, std::uint64_t> sent;
};

template <class T>
Bytes Encode(const T& m) {
  return transport::EncodeFastDdsSample(msgs::MessageTypeOf<T>::kValue, &m);
}

template <class T>
Target MakeTarget(const std::string& topic, const std::string& wire, const Deployment& d,
                  std::vector<std::string> readers, bool transient_local = false) {
  Target t;
  t.topic = topic;
  t.wire = wire;
  t.type = msgs::MessageTypeOf<T>::kValue;
  t.type_name = msgs::MessageTypeOf<T>::kDdsName;
  t.transient_local = transient_local;
  t.readers = std::move(readers);
  t.max_bytes = msgs::MaxSampleBytes(t.type);
  t.valid = Encode(Spec<T>::Base(d));
  t.harmless = [d](const std::any& m) { return Spec<T>::Harmless(d, std::any_cast<const T&>(m)); };
  t.grown = [d](long n) { return Encode(Spec<T>::Grown(d, n)); };
  if (Spec<T>::kGrows) {
    t.grown0 = t.grown(0);
    t.length_at = FirstDifferentWord(t.grown0, t.grown(1));
  }
  const std::string needle = kOurs + std::string(1, '\0');
  auto at = std::search(t.valid.begin(), t.valid.end(), needle.begin(), needle.end());
  if (at != t.valid.end())
    t.terminator_at = static_cast<long>(at - t.valid.begin()) + static_cast<long>(kOurs.size());
  for (Kind k = Kind::kRandomBytes; k != Kind::kCount;
       k = static_cast<Kind>(static_cast<int>(k) + 1)) {
    if (Big(k)) continue;
    if (k == Kind::kNoTerminator && t.terminator_at < 0) continue;
    t.kinds.push_back(k);
  }
  return t;
}

/// Offsets of boolean bytes: where two samples differing in one boolean differ.
long BoolOffset(const Bytes& without, const Bytes& with) {
  if (without.size() != with.size()) return -1;
  for (size_t i = 4; i < with.size(); ++i) {
    if (without[i] != with[i]) return static_cast<long>(i);
  }
  return -1;
}

std::vector<Target> MakeTargets(const Deployment& d, const std::vector<std::string>& workers) {
  using transport::RosTopic;
  std::vector<std::string> all_workers = workers;
  std::vector<std::string> sim_and_workers = workers;
  sim_and_workers.insert(sim_and_workers.begin(), "sim");
  std::vector<Target> t;
  t.push_back(
      MakeTarget<msgs::Twist>(topics::kCmdVel, RosTopic(topics::kCmdVel), d, {"sim", "planner"}));
  t.push_back(
      MakeTarget<msgs::Odometry>(topics::kOdom, RosTopic(topics::kOdom), d, {"planner", "sim"}));
  t.push_back(MakeTarget<msgs::TfMessage>(topics::kTf, RosTopic(topics::kTf), d, {"planner"}));
  t.push_back(MakeTarget<msgs::TfMessage>(topics::kTfStatic, RosTopic(topics::kTfStatic), d,
                                          {"planner"},
                                          /*transient_local=*/true));
  t.push_back(MakeTarget<msgs::PoseStamped>(topics::kGoalPose, RosTopic(topics::kGoalPose), d,
                                            {"planner"}));
  std::vector<std::string> planner_and_workers = workers;
  planner_and_workers.insert(planner_and_workers.begin(), "planner");
  t.push_back(MakeTarget<msgs::OccupancyGrid>(topics::kMap, RosTopic(topics::kMap), d,
                                              planner_and_workers,
                                              /*transient_local=*/true));
  t.push_back(
      MakeTarget<msgs::Path>(topics::kGlobalPlan, RosTopic(topics::kGlobalPlan), d, {"planner"}));
  t.push_back(MakeTarget<msgs::AgentDetections>(topics::kDetections, RosTopic(topics::kDetections),
                                                d, {"estimator"}));
  t.push_back(
      MakeTarget<msgs::AgentBeliefs>(topics::kBeliefs, RosTopic(topics::kBeliefs), d, {"planner"}));
  t.push_back(MakeTarget<msgs::RolloutRequest>(topics::kRolloutRequest,
                                               RosTopic(topics::kRolloutRequest), d, all_workers));
  t.push_back(MakeTarget<msgs::RolloutCosts>(topics::kRolloutCosts, RosTopic(topics::kRolloutCosts),
                                             d, {"planner"}));
  t.push_back(MakeTarget<msgs::WorkerStatus>(topics::kWorkerStatus, RosTopic(topics::kWorkerStatus),
                                             d, {"planner"}));
  t.push_back(
      MakeTarget<msgs::PlanMsg>(topics::kPlan, RosTopic(topics::kPlan), d, sim_and_workers));
  t.push_back(MakeTarget<msgs::PlannerStatus>(topics::kPlannerStatus,
                                              RosTopic(topics::kPlannerStatus), d, {"sim"}));
  // Written by the pipeline, read by none of its processes.
  t.push_back(MakeTarget<msgs::Path>(topics::kLocalPlan, RosTopic(topics::kLocalPlan), d, {}));
  t.push_back(MakeTarget<msgs::Clock>(topics::kClock, RosTopic(topics::kClock), d, {}));
  t.push_back(MakeTarget<msgs::EstimatorStatus>(topics::kEstimatorStatus,
                                                RosTopic(topics::kEstimatorStatus), d, {}));
  t.push_back(
      MakeTarget<msgs::AgentForecast>(topics::kForecast, RosTopic(topics::kForecast), d, {}));
  t.push_back(MakeTarget<msgs::MarkerArray>(topics::kForecastMarkers,
                                            RosTopic(topics::kForecastMarkers), d, {}));
  t.push_back(MakeTarget<msgs::MarkerArray>(topics::kSampleMarkers,
                                            RosTopic(topics::kSampleMarkers), d, {}));
  t.push_back(
      MakeTarget<msgs::AgentStates>(topics::kGroundTruth, RosTopic(topics::kGroundTruth), d, {}));
  t.push_back(MakeTarget<msgs::ParticipantEntitiesInfo>(transport::kRosDiscoveryTopic,
                                                        transport::kRosDiscoveryTopic, d, {}));
  // Boolean bytes: has_covariance of a detection, alive of a worker's health.
  for (Target& x : t) {
    if (x.type == msgs::MessageType::kAgentDetections) {
      msgs::AgentDetections m = Spec<msgs::AgentDetections>::Base(d);
      m.detections[0].has_covariance = false;
      m.detections[1].has_covariance = false;
      const Bytes without = Encode(m);
      m.detections[1].has_covariance = true;
      x.bool_at.push_back(BoolOffset(without, Encode(m)));
      m.detections[0].has_covariance = true;
      x.valid = Encode(m);
      x.bool_at.push_back(BoolOffset(without, Encode(m)));
    } else if (x.type == msgs::MessageType::kPlannerStatus) {
      msgs::PlannerStatus m = Spec<msgs::PlannerStatus>::Base(d);
      m.workers[0].alive = false;
      const Bytes without = Encode(m);
      m.workers[0].alive = true;
      x.bool_at.push_back(BoolOffset(without, Encode(m)));
    }
    x.bool_at.erase(std::remove(x.bool_at.begin(), x.bool_at.end(), -1L), x.bool_at.end());
    if (x.bool_at.empty())
      x.kinds.erase(std::remove(x.kinds.begin(), x.kinds.end(), Kind::kBadBoolean), x.kinds.end());
  }
  return t;
}

/// A sample of `kind` for target `t`; *ok false when the kind does not apply
/// to it.
Bytes Mutate(const Target& t, Kind kind, std::mt19937_64& rng, bool* ok) {
  *ok = true;
  auto pick = [&](size_t n) { return static_cast<size_t>(rng() % std::max<size_t>(n, 1)); };
  Bytes b = t.valid;
  const size_t body = b.size() > 4 ? b.size() - 4 : 0;
  switch (kind) {
    case Kind::kRandomBytes: {
      Bytes r(pick(2 * t.valid.size() + 64));
      for (auto& x : r) x = static_cast<std::uint8_t>(rng());
      // Half of them past the encapsulation check: into the deserialiser.
      if (r.size() >= 4 && rng() % 2 == 0) {
        r[0] = 0x00;
        r[1] = 0x01;
        r[2] = r[3] = 0x00;
      }
      return r;
    }
    case Kind::kTruncated:
      b.resize(pick(b.size()));
      return b;
    case Kind::kBitFlips: {
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int i = 0; i < flips && body > 0; ++i)
        b[4 + pick(body)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      return b;
    }
    case Kind::kBadEncapsulation: {
      // Not CDR_BE (0x0000) nor CDR_LE (0x0001): parameter lists, XCDR2, junk.
      static const std::uint16_t kinds[] = {0x0002, 0x0003, 0x0006, 0x0007, 0x0008,
                                            0x0009, 0x000a, 0x000b, 0x7f7f, 0xffff};
      const std::uint16_t e = kinds[pick(std::size(kinds))];
      b[0] = static_cast<std::uint8_t>(e >> 8);
      b[1] = static_cast<std::uint8_t>(e);
      return b;
    }
    case Kind::kBadBoolean:
      if (t.bool_at.empty()) break;
      b[static_cast<size_t>(t.bool_at[pick(t.bool_at.size())])] =
          static_cast<std::uint8_t>(2 + pick(254));
      return b;
    case Kind::kLength2p31:
    case Kind::kLength2p32m1:
    case Kind::kLengthRemaining: {
      // A 4-byte aligned word: where it is a length, the length lies.
      if (b.size() < 8) break;
      const size_t at = 4 + 4 * pick((b.size() - 4) / 4);
      const std::uint32_t v = kind == Kind::kLength2p31 ? 0x80000000u
                              : kind == Kind::kLength2p32m1
                                  ? 0xffffffffu
                                  : static_cast<std::uint32_t>(b.size() - at - 4 + pick(2));
      PutWord(&b, at, v);
      return b;
    }
    case Kind::kNoTerminator:
      if (t.terminator_at < 0) break;
      b[static_cast<size_t>(t.terminator_at)] = 'X';
      return b;
    case Kind::kNearBoundUnder:
    case Kind::kNearBoundOver: {
      if (t.length_at < 0) {
        // Fixed size: the sample, then zeros (CDR readers ignore trailing bytes).
        b.resize(kind == Kind::kNearBoundUnder ? t.max_bytes : t.max_bytes + 1, 0);
        return b;
      }
      // Well formed, with as many elements as bring it just under (or over)
      // the ceiling: size(n) is affine in n for every grown type here.
      const Bytes one = t.grown(1), two = t.grown(2);
      const long per =
          std::max<long>(1, static_cast<long>(two.size()) - static_cast<long>(one.size()));
      long n = (static_cast<long>(t.max_bytes) - static_cast<long>(one.size())) / per + 1;
      if (kind == Kind::kNearBoundOver) n += 2;
      Bytes g = t.grown(n);
      while (kind == Kind::kNearBoundUnder && g.size() > t.max_bytes && n > 0) g = t.grown(--n);
      return g;
    }
    case Kind::kOnePerByteLeft: {
      // The main sequence claims one element per byte left in a sample at
      // the ceiling: what a CDR reader accepts before it sizes the sequence.
      if (t.length_at < 0) break;
      Bytes g = t.grown0;
      g.resize(t.max_bytes, 0);
      PutWord(&g, static_cast<size_t>(t.length_at),
              static_cast<std::uint32_t>(g.size() - t.length_at - 4));
      return g;
    }
    case Kind::kCount:
      break;
  }
  *ok = false;
  return {};
}

/// What a Fast DDS reader of the pipeline would do with `b`.
enum class Verdict { kMalformed, kRefusedByContent, kWouldBeTaken };

Verdict Classify(const Target& t, const Bytes& b, std::string* why) {
  std::any m;
  if (!transport::DecodeFastDdsSample(t.type, b.data(), b.size(), &m, why))
    return Verdict::kMalformed;
  return t.harmless(m) ? Verdict::kRefusedByContent : Verdict::kWouldBeTaken;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// Prints the local decoding of every kind for every target: how many
/// decode, and the slowest decode (no DDS).
int DryRun(std::vector<Target>& targets, std::mt19937_64& rng, int per_kind) {
  for (Target& t : targets) {
    std::vector<Kind> kinds = t.kinds;
    for (Kind k : {Kind::kNearBoundUnder, Kind::kNearBoundOver, Kind::kOnePerByteLeft})
      kinds.push_back(k);
    for (Kind k : kinds) {
      int counts[3] = {0, 0, 0};
      double slowest_ms = 0.0;
      size_t bytes = 0;
      std::string why;
      const int n = Big(k) ? 1 : per_kind;
      for (int i = 0; i < n; ++i) {
        bool ok = false;
        const Bytes b = Mutate(t, k, rng, &ok);
        if (!ok) break;
        bytes = std::max(bytes, b.size());
        const auto t0 = Clock::now();
        ++counts[static_cast<int>(Classify(t, b, &why))];
        slowest_ms = std::max(slowest_ms,
                              std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      if (counts[0] + counts[1] + counts[2] == 0) continue;
      std::printf(
          "%-28s %-18s malformed %3d refused %3d taken %3d  max %8zu bytes  slowest %8.2f ms%s%s\n",
          t.topic.c_str(), KindName(k), counts[0], counts[1], counts[2], bytes, slowest_ms,
          why.empty() ? "" : "  last: ", why.substr(0, 60).c_str());
    }
  }
  return 0;
}

/// The latest counters of each process of the pipeline (from its status).
struct Observed {
  std::mutex mutex;
  std::map<std::string, std::map<std::string, std::uint64_t>> counters;  ///< by process
  bool planning{false};
  /// During the campaign: the planner's statuses by state.
  bool campaign{false};
  std::map<int, int> states;
};

}  // namespace

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(
      argc, argv, "raw-inject", "Test tool: malformed and adversarial samples on every topic.",
      {{"seconds", "S", "how long the campaign runs", "15"},
       {"seed", "N", "seed of every random choice (printed)", "0"},
       {"workers", "IDS", "the pipeline's worker ids, comma-separated", "w1"},
       {"expect-malformed", "ROLES",
        "processes that must count rejected_malformed:<topic> per topic "
        "they read (those reading with Fast DDS), comma-separated",
        ""},
       {"period-ms", "MS", "between two rounds of small samples (one per topic)", "100"},
       {"big-period-ms", "MS",
        "between two big samples (near the ceilings; each kind on each topic read once before any "
        "again)",
        "250"},
       {"typed-period-ms", "MS", "between two typed extremes", "150"},
       {"dry-run", "", "no DDS: decode every kind of sample here and print the verdicts", "",
        false}});
  const double seconds = std::stod(args.flags.Get("seconds", "15"));
  std::uint64_t seed = std::stoull(args.flags.Get("seed", "0"));
  if (seed == 0) seed = std::random_device{}();
  std::printf("raw_inject seed %llu (rerun with --seed %llu)\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed));
  std::fflush(stdout);
  std::mt19937_64 rng(seed);
  const std::vector<std::string> workers = Split(args.flags.Get("workers", "w1"));
  const std::vector<std::string> expect = Split(args.flags.Get("expect-malformed", ""));
  Deployment d;
  d.frame = args.config.planner.frame_id;
  d.params_hash = args.config.params_hash;
  d.samples = args.config.scenario.planner.mppi.samples;
  d.horizon = args.config.scenario.planner.mppi.horizon;
  d.stamp_ns = WallNs();
  std::vector<Target> targets = MakeTargets(d, workers);
  if (args.flags.Has("dry-run")) return DryRun(targets, rng, 200);

  // The big samples (each kind on each topic someone reads), made first: a
  // grown sample of 16 MiB takes a while to make.
  struct BigSample {
    size_t target;
    Kind kind;
    Bytes bytes;
  };
  std::vector<BigSample> big;
  for (size_t i = 0; i < targets.size(); ++i) {
    if (targets[i].readers.empty()) continue;  // only where someone reads
    for (Kind k : {Kind::kNearBoundUnder, Kind::kNearBoundOver, Kind::kOnePerByteLeft}) {
      bool ok = false;
      Bytes b = Mutate(targets[i], k, rng, &ok);
      if (ok) big.push_back({i, k, std::move(b)});
    }
  }
  std::shuffle(big.begin(), big.end(), rng);

  // The typed side: a participant of --backend, also reading the statuses.
  Counters qos_events;
  auto participant = MakeParticipant(args.config, "raw_inject", &qos_events);
  transport::Guid own_guid = participant->guid();

  // The raw side: a plain Fast DDS participant on the deployment's profile.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();
  const transport::ParticipantOptions& to = args.config.transport;
  if (!to.profiles_file.empty() &&
      factory->load_XML_profiles_file(to.profiles_file) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "raw_inject: cannot load " << to.profiles_file << "\n";
    return 2;
  }
  fdds::DomainParticipantQos pqos;
  if (!to.participant_profile.empty()) {
    if (factory->get_participant_qos_from_profile(to.participant_profile, pqos) !=
        ReturnCode_t::RETCODE_OK) {
      std::cerr << "raw_inject: no profile " << to.participant_profile << "\n";
      return 2;
    }
  } else {
    factory->get_default_participant_qos(pqos);
  }
  pqos.name("sigmaplan_raw_inject_bytes");
  fdds::DomainParticipant* raw = factory->create_participant(to.domain_id, pqos);
  if (raw == nullptr) {
    std::cerr << "raw_inject: cannot create the raw participant\n";
    return 2;
  }
  fdds::Publisher* publisher = raw->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  std::array<std::uint8_t, 12> raw_prefix{};
  std::memcpy(raw_prefix.data(), raw->guid().guidPrefix.value, raw_prefix.size());
  for (Target& t : targets) {
    if (raw->find_type(t.type_name).empty()) {
      // Room for the samples just over the ceiling; allocated per sample
      // (dynamic history memory below), not up front.
      fdds::TypeSupport(new RawType(t.type_name, t.max_bytes + 64 * 1024)).register_type(raw);
    }
    fdds::Topic* topic = raw->create_topic(t.wire, t.type_name, fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind =
        t.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 16;
    q.data_sharing().off();
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    t.writer = publisher->create_datawriter(topic, q);
    // Big samples from a writer of their own: behind a stream of small ones
    // in a keep-last history, a sample of hundreds of fragments would be
    // replaced before a reader had every fragment.
    if (!t.readers.empty()) t.big_writer = publisher->create_datawriter(topic, q);
    if (t.writer == nullptr || (!t.readers.empty() && t.big_writer == nullptr)) {
      std::cerr << "raw_inject: cannot create a raw writer on " << t.wire << "\n";
      return 2;
    }
  }

  // The statuses of the pipeline (ours, raw or typed, are not theirs).
  Observed seen;
  auto theirs = [&](const transport::SampleInfo& info, const msgs::Header& h) {
    return !Ours(h.frame_id) &&
           !std::equal(raw_prefix.begin(), raw_prefix.end(), info.writer.begin()) &&
           !std::equal(own_guid.begin(), own_guid.begin() + 12, info.writer.begin());
  };
  auto keep = [&](const std::string& who, const std::vector<msgs::Counter>& counters) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const msgs::Counter& c : counters) seen.counters[who][c.name] = c.count;
  };
  using transport::RosTopic;
  auto planner_reader = participant->CreateReaderWithInfo<msgs::PlannerStatus>(
      RosTopic(topics::kPlannerStatus), transport::kRos2Default,
      [&](const msgs::PlannerStatus& s, const transport::SampleInfo& info) {
        if (!theirs(info, s.header)) return;
        keep("planner", s.counters);
        std::lock_guard<std::mutex> lock(seen.mutex);
        if (s.state == msgs::PlannerStatus::kPlanning) seen.planning = true;
        if (seen.campaign) ++seen.states[s.state];
      });
  auto estimator_reader = participant->CreateReaderWithInfo<msgs::EstimatorStatus>(
      RosTopic(topics::kEstimatorStatus), transport::kRos2Default,
      [&](const msgs::EstimatorStatus& s, const transport::SampleInfo& info) {
        if (theirs(info, s.header)) keep("estimator", s.counters);
      });
  auto worker_reader = participant->CreateReaderWithInfo<msgs::WorkerStatus>(
      RosTopic(topics::kWorkerStatus), transport::kRos2Default,
      [&](const msgs::WorkerStatus& s, const transport::SampleInfo& info) {
        if (theirs(info, s.header) && std::count(workers.begin(), workers.end(), s.worker_id) > 0) {
          keep(s.worker_id, s.counters);
        }
      });

  // Typed writers of --backend for the extremes.
  const auto& q = transport::kRos2Default;
  auto cmd_vel = participant->CreateWriter<msgs::Twist>(RosTopic(topics::kCmdVel), q);
  auto odom = participant->CreateWriter<msgs::Odometry>(RosTopic(topics::kOdom), q);
  auto goal = participant->CreateWriter<msgs::PoseStamped>(RosTopic(topics::kGoalPose), q);
  auto path = participant->CreateWriter<msgs::Path>(RosTopic(topics::kGlobalPlan), q);
  auto beliefs = participant->CreateWriter<msgs::AgentBeliefs>(RosTopic(topics::kBeliefs), q);
  auto detections =
      participant->CreateWriter<msgs::AgentDetections>(RosTopic(topics::kDetections), q);
  auto tf = participant->CreateWriter<msgs::TfMessage>(RosTopic(topics::kTf), kTfQos);
  auto tf_static =
      participant->CreateWriter<msgs::TfMessage>(RosTopic(topics::kTfStatic), kTfStaticWriterQos);
  auto request = participant->CreateWriter<msgs::RolloutRequest>(RosTopic(topics::kRolloutRequest),
                                                                 transport::kRollout);
  auto costs = participant->CreateWriter<msgs::RolloutCosts>(RosTopic(topics::kRolloutCosts),
                                                             transport::kRollout);
  auto plan = participant->CreateWriter<msgs::PlanMsg>(RosTopic(topics::kPlan), q);
  auto worker_status =
      participant->CreateWriter<msgs::WorkerStatus>(RosTopic(topics::kWorkerStatus), q);

  // Matched: every reader of the pipeline (and our own status readers).
  auto matched = [](fdds::DataWriter* w) {
    fdds::PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    return s.current_count;
  };
  auto wanted = [&](const Target& t) {
    int n = static_cast<int>(t.readers.size());
    if (t.topic == topics::kPlannerStatus || t.topic == topics::kWorkerStatus) ++n;  // ours
    return n;
  };
  const auto match_by = Clock::now() + std::chrono::seconds(30);
  auto all_matched = [&] {
    for (const Target& t : targets) {
      if (matched(t.writer) < wanted(t)) return false;
      if (t.big_writer != nullptr && matched(t.big_writer) < wanted(t)) return false;
    }
    return cmd_vel->matched() >= 2 && odom->matched() >= 2 &&
           plan->matched() >= 1 + static_cast<int>(workers.size()) &&
           request->matched() >= static_cast<int>(workers.size()) && detections->matched() >= 1 &&
           beliefs->matched() >= 1 && goal->matched() >= 1 && path->matched() >= 1 &&
           tf->matched() >= 1 && tf_static->matched() >= 1 && costs->matched() >= 1;
  };
  while (!all_matched() && Clock::now() < match_by)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (const Target& t : targets) {
    if (matched(t.writer) < wanted(t)) {
      std::printf("raw writer on %s: %d readers matched, expected %d\n", t.wire.c_str(),
                  matched(t.writer), wanted(t));
    }
  }
  // The campaign starts once the robot is driven.
  while (Clock::now() < match_by) {
    {
      std::lock_guard<std::mutex> lock(seen.mutex);
      if (seen.planning) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    std::printf("campaign: %.0f s from now, the planner %s\n", seconds,
                seen.planning ? "planning" : "NOT seen planning");
    if (!seen.planning) return 1;
    seen.campaign = true;
  }
  std::fflush(stdout);

  // ---- the typed extremes: (name, process, counter it must raise, send) ----
  struct Extreme {
    std::string name, process, counter;
    std::function<void()> send;
    int sent{0};
  };
  const std::string frame = d.frame;
  auto now = [] { return WallNs(); };
  auto odometry = [&](double x, double y, double yaw, const std::string& f) {
    msgs::Odometry m;
    m.header = {now(), f};
    m.child_frame_id = "base_link";
    m.pose = {x, y, yaw};
    return m;
  };
  auto belief = [&](double x, std::int64_t stamp, const std::string& f) {
    msgs::AgentBeliefs m;
    m.header = {stamp, f};
    m.detection_stamp_ns = stamp;
    m.agents.push_back({9000, {x, -x}, Eigen::Matrix2d::Identity(), {0.0, 0.0}, stamp});
    return m;
  };
  auto batch = [&](std::int64_t stamp, const std::string& f) {
    msgs::AgentDetections m;
    m.header = {stamp, f};
    m.detections.push_back({9000, {kNan, 1e308}, true, Eigen::Matrix2d::Constant(kInf)});
    return m;
  };
  auto transform = [&](double x, const std::string& child) {
    return msgs::TfMessage{{{{now(), kOurs + "_parent"}, child, {x, 0.0, 0.0}}}};
  };
  std::vector<Extreme> extremes = {
      {"cmd_vel NaN", "sim", "",
       [&] {
         msgs::Twist t;
         t.linear.x() = kNan;
         cmd_vel->Write(t);
       }},
      {"cmd_vel inf", "sim", "",
       [&] {
         msgs::Twist t;
         t.angular.z() = -kInf;
         cmd_vel->Write(t);
       }},
      {"odom NaN", "planner", "rejected_odometry_non_finite",
       [&] { odom->Write(odometry(kNan, 0, 0, frame)); }},
      {"odom yaw inf", "planner", "rejected_odometry_non_finite",
       [&] { odom->Write(odometry(0, 0, kInf, frame)); }},
      {"odom 1e308", "planner", "rejected_odometry_out_of_range",
       [&] { odom->Write(odometry(1e308, -1e308, 0, frame)); }},
      {"odom frame of nobody", "planner", "rejected_odometry_no_transform",
       [&] { odom->Write(odometry(1, 1, 0, kOurs)); }},
      {"goal NaN", "planner", "rejected_goal_non_finite",
       [&] {
         goal->Write({{now(), frame}, {kNan, 1.0, 0.0}});
       }},
      {"goal 1e308", "planner", "rejected_goal_out_of_range",
       [&] {
         goal->Write({{now(), frame}, {1e308, 1e308, 0.0}});
       }},
      {"goal frame of nobody", "planner", "rejected_goal_frame",
       [&] {
         goal->Write({{now(), kOurs}, {1.0, 1.0, 0.0}});
       }},
      {"plan empty", "planner", "rejected_plan_empty",
       [&] {
         path->Write(msgs::Path{{now(), frame}, {}});
       }},
      {"plan inf pose", "planner", "rejected_plan_point",
       [&] {
         path->Write(
             msgs::Path{{now(), frame},
                        {{{now(), frame}, {1.0, 1.0, 0.0}}, {{now(), frame}, {kInf, 0.0, 0.0}}}});
       }},
      {"plan 1e308 pose", "planner", "rejected_plan_point",
       [&] {
         path->Write(msgs::Path{{now(), frame}, {{{now(), frame}, {1e308, 0.0, 0.0}}}});
       }},
      {"beliefs 1e308", "planner", "rejected_beliefs_out_of_range",
       [&] { beliefs->Write(belief(1e308, now(), frame)); }},
      {"beliefs inf", "planner", "rejected_beliefs_out_of_range",
       [&] { beliefs->Write(belief(kInf, now(), frame)); }},
      {"beliefs frame of nobody", "planner", "rejected_beliefs_frame",
       [&] { beliefs->Write(belief(1.0, now(), kOurs)); }},
      {"beliefs stamped 2038", "planner", "rejected_beliefs_stamp_in_future",
       [&] { beliefs->Write(belief(1.0, k2038Ns, frame)); }},
      {"beliefs stamped 1901", "planner", "rejected_beliefs_stamp_backwards",
       [&] { beliefs->Write(belief(1.0, kBefore1970Ns, frame)); }},
      {"tf NaN", "planner", "rejected_tf", [&] { tf->Write(transform(kNan, kOurs + "_child")); }},
      {"tf 1e308", "planner", "rejected_tf",
       [&] { tf->Write(transform(1e308, kOurs + "_child")); }},
      {"tf_static inf", "planner", "rejected_tf_static",
       [&] { tf_static->Write(transform(-kInf, kOurs + "_child")); }},
      // Finite, among our frames, but a name of 512 KiB: not kept (a
      // thousand of them would hold half a gigabyte).
      {"tf frame id of 512 KiB", "planner", "rejected_tf",
       [&] { tf->Write(transform(1.0, kOurs + std::string(512 * 1024, 'x'))); }},
      // A worker id of a megabyte, in a status within its ceiling: refused
      // (kept, it made every PlannerStatus larger than its ceiling, refused
      // by every Fast DDS reader: the planner's status rate checks it).
      {"worker id of 1 MiB", "planner", "",
       [&] {
         msgs::WorkerStatus w;
         w.header = {now(), frame};
         w.worker_id =
             std::string(msgs::MaxSampleBytes(msgs::MessageType::kWorkerStatus) - 200, 'w');
         w.params_hash = d.other_hash();
         worker_status->Write(w);
       }},
      {"detections stamped 2038", "estimator", "rejected_stamp_in_future",
       [&] { detections->Write(batch(k2038Ns, d.frame)); }},
      {"detections stamped 1901", "estimator", "rejected_stamp_not_increasing",
       [&] { detections->Write(batch(kBefore1970Ns, d.frame)); }},
      {"detections frame of nobody", "estimator", "rejected_unknown_frame",
       [&] { detections->Write(batch(now(), kOurs)); }},
      {"request of other parameters", "workers", "rejected_params_hash",
       [&] {
         msgs::RolloutRequest r = Spec<msgs::RolloutRequest>::Base(d);
         r.robot_state = Eigen::Vector3d(kNan, kInf, 1e308);
         request->Write(r);
       }},
      {"request of a forged obstruction scale", "workers", "rejected_request_obstruction_scale",
       [&] {
         msgs::RolloutRequest r = Spec<msgs::RolloutRequest>::Base(d);
         r.params_hash = d.params_hash;  // the right parameters, without a standoff
         r.obstruction_scale = 1e6;
         request->Write(r);
       }},
      {"costs NaN of other parameters", "planner", "",
       [&] { costs->Write(Spec<msgs::RolloutCosts>::Base(d)); }},
      {"plan of no controls", "workers", "rejected_malformed",
       [&] {
         msgs::PlanMsg p = Spec<msgs::PlanMsg>::Base(d);
         p.controls.resize(2, 0);
         p.states.resize(3, 1);
         plan->Write(p);
       }},
  };

  // ---- the campaign ----
  std::mutex sent_mutex;  // of every Target::sent
  auto send = [&](Target& t, Kind k, const Bytes& b, fdds::DataWriter* writer) {
    std::string why;
    const Verdict v = Classify(t, b, &why);
    std::string what = std::string(KindName(k)) +
                       (v == Verdict::kMalformed ? " malformed" : " refused_by_content");
    if (v == Verdict::kWouldBeTaken) {
      what = "skipped (decodes; could be taken)";
    } else {
      Bytes copy = b;
      if (!writer->write(&copy)) what = "write refused";
    }
    std::lock_guard<std::mutex> lock(sent_mutex);
    ++t.sent[what];
  };
  const auto period = std::chrono::milliseconds(std::stol(args.flags.Get("period-ms", "100")));
  const auto big_period =
      std::chrono::milliseconds(std::stol(args.flags.Get("big-period-ms", "250")));
  const auto typed_period =
      std::chrono::milliseconds(std::stol(args.flags.Get("typed-period-ms", "150")));
  const auto start = Clock::now();
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto next_round = start, next_typed = start;
  size_t typed_i = 0;
  // The big samples in turn, each acknowledged by every reader (or 5 s
  // past) before the next; every one once, then again while the campaign
  // lasts.
  std::thread big_sender([&] {
    auto next = start + big_period / 2;
    for (size_t i = 0; !big.empty() && (i < big.size() || Clock::now() < end); ++i) {
      std::this_thread::sleep_until(next);
      const BigSample& b = big[i % big.size()];
      Target& t = targets[b.target];
      send(t, b.kind, b.bytes, t.big_writer);
      if (t.big_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) !=
          ReturnCode_t::RETCODE_OK) {
        std::lock_guard<std::mutex> lock(sent_mutex);
        ++t.sent[std::string(KindName(b.kind)) + " not acknowledged in 5 s"];
      }
      next = std::max(next + big_period, Clock::now());
    }
  });
  while (Clock::now() < end) {
    const auto t_now = Clock::now();
    if (t_now >= next_round) {
      for (Target& t : targets) {
        const Kind k = t.kinds[static_cast<size_t>(rng() % t.kinds.size())];
        bool ok = false;
        const Bytes b = Mutate(t, k, rng, &ok);
        if (ok) send(t, k, b, t.writer);
      }
      next_round += period;
    }
    if (t_now >= next_typed) {
      Extreme& e = extremes[typed_i++ % extremes.size()];
      e.send();
      ++e.sent;
      next_typed += typed_period;
    }
    std::this_thread::sleep_until(std::min(next_round, next_typed));
  }
  big_sender.join();
  const double ran_s = std::chrono::duration<double>(Clock::now() - start).count();
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.campaign = false;
    // The planner publishes one status a period: PLANNING ones per second
    // are its planning rate while under attack.
    std::printf(
        "planner during the campaign: %.1f Hz planning (%d PLANNING, %d STOPPED, %d other "
        "statuses in %.1f s)\n",
        seen.states[msgs::PlannerStatus::kPlanning] / ran_s,
        seen.states[msgs::PlannerStatus::kPlanning], seen.states[msgs::PlannerStatus::kStopped],
        seen.states[msgs::PlannerStatus::kWaiting] + seen.states[msgs::PlannerStatus::kGoalReached],
        ran_s);
  }
  // The last statuses (a worker every 100 ms, the estimator and planner
  // faster) and every reliable sample acknowledged.
  for (Target& t : targets)
    t.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  std::unique_lock<std::mutex> sent_lock(sent_mutex);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));

  // ---- report ----
  std::uint64_t total = 0;
  std::printf("campaign ran %.1f s (seed %llu)\n", ran_s, static_cast<unsigned long long>(seed));
  for (const Target& t : targets) {
    std::uint64_t n = 0;
    for (const auto& [what, count] : t.sent) n += what.rfind("skipped", 0) == 0 ? 0 : count;
    total += n;
    std::string readers;
    for (const std::string& r : t.readers) readers += (readers.empty() ? "" : ",") + r;
    std::printf("sent %-28s %5llu raw samples (%s; read by %s)\n", t.wire.c_str(),
                static_cast<unsigned long long>(n), t.type_name.c_str(),
                readers.empty() ? "none" : readers.c_str());
    for (const auto& [what, count] : t.sent) {
      std::printf("     %-28s   %-40s %5llu\n", "", what.c_str(),
                  static_cast<unsigned long long>(count));
    }
  }
  std::printf("sent %llu raw samples in all\n", static_cast<unsigned long long>(total));
  for (const Extreme& e : extremes) std::printf("typed %-32s x%d\n", e.name.c_str(), e.sent);
  std::unique_lock<std::mutex> lock(seen.mutex);
  for (const auto& [who, counters] : seen.counters) {
    for (const auto& [name, count] : counters) {
      if (name.rfind("rejected", 0) == 0 || name.rfind("costs_for_old", 0) == 0 ||
          name.rfind("requests_superseded", 0) == 0 || name.rfind("duplicate_writers", 0) == 0 ||
          name.rfind("qos_", 0) == 0) {
        std::printf("%s %s: %llu\n", who.c_str(), name.c_str(),
                    static_cast<unsigned long long>(count));
      }
    }
  }
  bool ok = true;
  auto count_of = [&](const std::string& who, const std::string& name) -> std::uint64_t {
    auto p = seen.counters.find(who);
    if (p == seen.counters.end()) return 0;
    auto c = p->second.find(name);
    return c == p->second.end() ? 0 : c->second;
  };
  for (const std::string& who : {std::string("planner"), std::string("estimator")}) {
    if (seen.counters.count(who) == 0) {
      std::printf("NO STATUS from %s\n", who.c_str());
      ok = false;
    }
  }
  for (const std::string& w : workers) {
    if (seen.counters.count(w) == 0) {
      std::printf("NO STATUS from worker %s\n", w.c_str());
      ok = false;
    }
  }
  // Raw bytes: every topic a Fast DDS reader reads, counted by that reader,
  // at least half of the samples sent that do not decode (the rest: lost on
  // the way, or replaced in a keep-last history before they were taken). The
  // counter also holds the typed plans with no controls.
  for (const std::string& who : expect) {
    if (who == "sim") continue;  // no status message: the test reads its log
    for (const Target& t : targets) {
      if (std::count(t.readers.begin(), t.readers.end(), who) == 0) continue;
      std::uint64_t malformed = 0;
      for (const auto& [what, count] : t.sent) {
        if (what.size() > 10 && what.compare(what.size() - 10, 10, " malformed") == 0)
          malformed += count;
      }
      const std::uint64_t n = count_of(who, "rejected_malformed:" + t.topic);
      std::printf("%s counted %llu of the %llu undecodable samples sent on %s\n", who.c_str(),
                  static_cast<unsigned long long>(n), static_cast<unsigned long long>(malformed),
                  t.topic.c_str());
      if (n == 0 || 2 * n < malformed) {
        std::printf("NOT COUNTED: %s counted %llu of %llu undecodable samples of %s\n", who.c_str(),
                    static_cast<unsigned long long>(n), static_cast<unsigned long long>(malformed),
                    t.topic.c_str());
        ok = false;
      }
    }
  }
  // Typed extremes: each reason, on either vendor.
  std::set<std::string> checked;
  for (const Extreme& e : extremes) {
    if (e.counter.empty() || !checked.insert(e.process + " " + e.counter).second) continue;
    std::vector<std::string> who =
        e.process == "workers" ? workers : std::vector<std::string>{e.process};
    for (const std::string& w : who) {
      if (count_of(w, e.counter) == 0) {
        std::printf("NOT COUNTED: %s has no %s (%s)\n", w.c_str(), e.counter.c_str(),
                    e.name.c_str());
        ok = false;
      }
    }
  }
  std::printf("%s\n", ok ? "every refusal counted" : "MISSING counts");
  std::fflush(stdout);
  // Unlocked before the readers go: deleting a reader waits for its
  // callback, which may be waiting for seen.mutex (held here, that was a
  // deadlock whenever a status arrived during the teardown).
  lock.unlock();
  sent_lock.unlock();
  // The typed endpoints before their participant, the raw one last.
  planner_reader.reset();
  estimator_reader.reset();
  worker_reader.reset();
  cmd_vel.reset();
  odom.reset();
  goal.reset();
  path.reset();
  beliefs.reset();
  detections.reset();
  tf.reset();
  tf_static.reset();
  request.reset();
  costs.reset();
  plan.reset();
  worker_status.reset();
  participant.reset();
  raw->delete_contained_entities();
  factory->delete_participant(raw);
  return ok ? 0 : 1;
}
