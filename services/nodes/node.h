// What every sigmaplan process shares: the command line (--config, --help),
// SIGINT/SIGTERM handling, one-line event logs, clocks and named counters.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "services/config/pipeline_config.h"
#include "services/tools/cli.h"
#include "services/transport/messages.h"
#include "services/transport/transport.h"

namespace sigmaplan::nodes {

/// Set by SIGINT or SIGTERM (after InstallSignalHandlers).
extern std::atomic<bool> g_stop;
void InstallSignalHandlers();

/// System clock [ns]: stamps that other processes (and hosts with
/// synchronised clocks) can compare.
std::int64_t WallNs();
/// Monotonic clock [ns]: ages and periods within one process.
std::int64_t SteadyNs();

/// One event per line on stderr: "<UTC time> <role> <event> <detail>"; in
/// the detail, control bytes are written as \xHH (a peer's frame or worker
/// id cannot start a line of its own) and only the first 1024 bytes are
/// shown.
void Log(const std::string& role, const std::string& event, const std::string& detail = "");

/// The q-quantile (0 < q <= 1) of `values`, nearest rank; NaN if empty.
double Percentile(std::vector<double> values, double q);

/// Thread-safe named counters (published in status messages).
class Counters {
 public:
  /// Returns the new count.
  std::uint64_t Add(const std::string& name, std::uint64_t n = 1);
  std::uint64_t Get(const std::string& name) const;
  std::vector<msgs::Counter> Snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> counts_;
};

/// The most recent kCapacity values of a timing, for percentiles: a
/// process that runs for days keeps a bounded window (1000 s at 20 Hz).
class RecentValues {
 public:
  static constexpr std::size_t kCapacity = 20'000;
  void push_back(double v) {
    if (values_.size() < kCapacity) {
      values_.push_back(v);
    } else {
      values_[count_ % kCapacity] = v;
    }
    ++count_;
  }
  const std::vector<double>& values() const { return values_; }  ///< in no order
  std::uint64_t count() const { return count_; }                 ///< ever pushed
  bool empty() const { return count_ == 0; }

 private:
  std::vector<double> values_;
  std::uint64_t count_{0};
};

/// Reports loudly when a topic has more writers on the domain than this
/// deployment puts there (two planners driving one robot, two simulators,
/// two deployments sharing a domain): logs each change of the count while
/// it is too high ("duplicate_writers"), counts it under
/// duplicate_writers:<topic>, and logs when it is back.
class WriterWatch {
 public:
  /// `reader` of `topic` (any callback; it may be the role's own reader).
  WriterWatch(const transport::Reader* reader, std::string topic, int expected)
      : reader_(reader), topic_(std::move(topic)), expected_(expected) {}
  /// Call now and then (about once a second).
  void Check(const std::string& role, Counters* counters);

 private:
  const transport::Reader* reader_;
  std::string topic_;
  int expected_;
  int reported_{0};  ///< the count last logged as too high; 0: none
};

/// The pose (x, y, yaw) of `odom` `seconds` after its stamp, moving at its
/// twist (given in the robot's frame) all the while: the pose to plan from
/// when odometry is late.
Eigen::Vector3d ExtrapolatedPose(const msgs::Odometry& odom, double seconds);

/// Whether `count` is 1, 10, 100, ...: the counts at which a repeated event
/// is logged, so that one that keeps coming cannot flood the log.
inline bool IsPowerOfTen(std::uint64_t count) {
  while (count >= 10 && count % 10 == 0) count /= 10;
  return count == 1;
}

/// Counts a rejected input under `counter` and logs it ("rejected counter:
/// what") the 1st, 10th, 100th, ... time, so a source that keeps sending bad
/// data cannot flood the log; the count is in the role's status message.
void CountRejection(const std::string& role, Counters* counters, const std::string& counter,
                    const std::string& what);

/// The on_error of a reader of `topic`: counts every sample it dropped as
/// malformed under rejected_malformed (logged as CountRejection does) and
/// under rejected_malformed:<topic>, so the status says which topic.
transport::ErrorCallback MalformedCounter(const std::string& role, Counters* counters,
                                          const std::string& topic);

/// Parsed command line of a role: the pipeline file plus role flags.
struct NodeArgs {
  PipelineConfig config;
  tools::ParsedFlags flags;  ///< every flag, the role's own ones included
};

/// Environment variable naming the DDS backend of every process started
/// with it ("fastdds" or "cyclonedds"); --backend overrides it, and it
/// overrides the pipeline file's transport.backend.
inline constexpr const char* kBackendEnv = "SIGMAPLAN_DDS_BACKEND";
/// [m] Odometry, beliefs, tf and maps further out (any axis) are refused by
/// the planner and its workers alike: no robot or person is there, and every
/// cost would be meaningless (float rollouts).
inline constexpr double kMaxPositionCoordinate = 1e6;

/// Parses argv for `role`: --config FILE, --domain ID, --backend NAME and
/// the role's `extra` flags; "sim" also refuses a pipeline file naming a
/// robot file (there is no world to simulate). On --help prints usage and
/// exits 0; on bad input prints one line and exits 2. `example_args`
/// completes the usage example.
NodeArgs ParseNodeArgs(int argc, char** argv, const std::string& role,
                       const std::string& description,
                       const std::vector<tools::FlagSpec>& extra = {},
                       const std::string& example_args = "");

/// The body of a role's main(): installs the signal handlers and runs
/// `body`; an exception is logged as "fatal" and gives exit status 1.
int RunRole(const std::string& role, const std::function<int()>& body);

/// The DDS Security keystore of this process: ROS_SECURITY_KEYSTORE when
/// ROS_SECURITY_ENABLE is "true" (as for ROS 2 nodes), else the pipeline
/// file's transport.security_keystore; empty: no security.
std::string SecurityKeystore(const PipelineConfig& config);

/// The SROS2 enclave of a role: "/sigmaplan/simulator" for "sim",
/// "/sigmaplan/worker_<id>" for "predictor_<id>", else "/sigmaplan/<role>"
/// (deploy/security/make_keystore.sh makes them).
std::string EnclaveName(const std::string& role);

/// The ROS 2 node name of a role: `prefix` + "simulator", "estimator",
/// "planner", "worker_<id>" (any other role: its name), with every
/// character other than a letter, digit or '_' made '_'.
std::string RosNodeName(const std::string& prefix, const std::string& role);

/// The on_qos_event of a role's participant: counts each event under
/// qos_<event>:<topic> (e.g. qos_requested_incompatible_qos:rt/odom, in the
/// role's status) and logs it with the policy that failed, the first ten
/// times and then every power of ten.
transport::QosEventCallback QosEventCounter(const std::string& role, Counters* counters);

/// The participant of a role, named "sigmaplan_<role>"; with a keystore
/// (SecurityKeystore), authenticated as the role's enclave in it; unless
/// transport.ros_graph is false, announced as the ROS 2 node
/// RosNodeName(transport.node_prefix, role). Its QoS events go to
/// QosEventCounter(role, counters); `counters` must outlive it.
std::unique_ptr<transport::Participant> MakeParticipant(const PipelineConfig& config,
                                                        const std::string& role,
                                                        Counters* counters);

/// tf2_ros's QoS: /tf reliable, volatile, keep last 100; /tf_static
/// reliable, transient local (a late listener gets the static tree), keep
/// last 1 on the broadcaster and 100 on the listener (tf2_ros/qos.hpp).
inline constexpr transport::Qos kTfQos{transport::Reliability::kReliable,
                                       transport::Durability::kVolatile, 100};
inline constexpr transport::Qos kTfStaticWriterQos{transport::Reliability::kReliable,
                                                   transport::Durability::kTransientLocal, 1};
inline constexpr transport::Qos kTfStaticReaderQos{transport::Reliability::kReliable,
                                                   transport::Durability::kTransientLocal, 100};

/// nav2_map_server's QoS for `map`: reliable, transient local (a planner
/// or RViz started later gets the map), keep last 1; readers and writers alike.
inline constexpr transport::Qos kMapQos{transport::Reliability::kReliable,
                                        transport::Durability::kTransientLocal, 1};

/// Topic names (ROS 2 names, relative unless they start with '/'; the wire
/// name is Participant::Topic(name): resolved in transport.ros_namespace).
namespace topics {
inline constexpr const char* kCmdVel = "cmd_vel";
inline constexpr const char* kOdom = "odom";
inline constexpr const char* kGoalPose = "goal_pose";
inline constexpr const char* kGlobalPlan = "plan";
inline constexpr const char* kLocalPlan = "local_plan";
inline constexpr const char* kClock = "/clock";  // one clock per domain, in every namespace
inline constexpr const char* kTf = "tf";
inline constexpr const char* kTfStatic = "tf_static";
inline constexpr const char* kMap = "map";
inline constexpr const char* kDetections = "sigmaplan/detections";
inline constexpr const char* kBeliefs = "sigmaplan/beliefs";
inline constexpr const char* kEstimatorStatus = "sigmaplan/estimator_status";
inline constexpr const char* kRolloutRequest = "sigmaplan/rollout_request";
inline constexpr const char* kRolloutCosts = "sigmaplan/rollout_costs";
inline constexpr const char* kWorkerStatus = "sigmaplan/worker_status";
inline constexpr const char* kPlan = "sigmaplan/plan";
inline constexpr const char* kPlannerStatus = "sigmaplan/planner_status";
inline constexpr const char* kForecast = "sigmaplan/forecast";
inline constexpr const char* kForecastMarkers = "sigmaplan/forecast_markers";
inline constexpr const char* kSampleMarkers = "sigmaplan/sample_markers";
inline constexpr const char* kGroundTruth = "sigmaplan/ground_truth";
}  // namespace topics

}  // namespace sigmaplan::nodes
