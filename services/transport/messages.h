// Domain forms of every message the services exchange. Processes use only
// these; each transport backend converts them to and from its generated
// wire types (idl/dds) at its edge, so no vendor type leaks past it.
//
// Stamps are int64 nanoseconds; the ROS 2 standard types carry them as
// builtin_interfaces/Time (sec, nanosec) on the wire.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sigmaplan::msgs {

struct Header {
  std::int64_t stamp_ns{0};
  std::string frame_id;
};

// ---- ROS 2 standard types (the fields the services use) ----

/// geometry_msgs/Twist.
struct Twist {
  Eigen::Vector3d linear{Eigen::Vector3d::Zero()};   ///< [m/s]
  Eigen::Vector3d angular{Eigen::Vector3d::Zero()};  ///< [rad/s]
};

/// A planar pose: geometry_msgs/Pose with z = 0 and a yaw-only quaternion.
struct Pose2 {
  double x{0.0};    ///< [m]
  double y{0.0};    ///< [m]
  double yaw{0.0};  ///< [rad]
};

/// geometry_msgs/PoseStamped (planar).
struct PoseStamped {
  Header header;
  Pose2 pose;
};

/// nav_msgs/Odometry (planar; covariances are not used and sent as zeros).
struct Odometry {
  Header header;
  std::string child_frame_id;
  Pose2 pose;
  Twist twist;  ///< in child_frame_id
};

/// nav_msgs/Path (planar poses).
struct Path {
  Header header;
  std::vector<PoseStamped> poses;
};

/// nav_msgs/OccupancyGrid with its nav_msgs/MapMetaData (planar origin:
/// z, roll and pitch are dropped). Cell (i, j), column i along x and row j
/// along y from the origin, is data[j * width + i]: 0 (free) to 100
/// (occupied), -1 unknown. The converters refuse a sample whose data does
/// not hold width x height cells; values are checked by the services
/// (nodes::CheckMap).
struct OccupancyGrid {
  Header header;
  std::int64_t map_load_time_ns{0};
  float resolution{0.0f};   ///< [m/cell]
  std::uint32_t width{0};   ///< [cells] along x
  std::uint32_t height{0};  ///< [cells] along y
  Pose2 origin;             ///< [m, m, rad] the corner of cell (0, 0)
  std::vector<std::int8_t> data;
};

/// The largest map a reader accepts: 4096 x 4096 cells (16 MiB of cells;
/// 204.8 m square at 5 cm, 819 m at 20 cm). The hospital map is 506 x 1097.
inline constexpr std::uint64_t kMaxMapTopicCells = 4096ull * 4096ull;

/// rosgraph_msgs/Clock.
struct Clock {
  std::int64_t clock_ns{0};
};

/// geometry_msgs/TransformStamped (planar): the pose of child_frame_id in
/// header.frame_id, a translation in the plane and a rotation about z.
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Pose2 transform;
};

/// tf2_msgs/TFMessage: what /tf and /tf_static carry.
struct TfMessage {
  std::vector<TransformStamped> transforms;
};

/// visualization_msgs/Marker (the fields RViz needs for the shapes used here).
struct Marker {
  enum Type : std::int32_t {
    kArrow = 0,
    kCube = 1,
    kSphere = 2,
    kCylinder = 3,
    kLineStrip = 4,
    kLineList = 5,
    kSphereList = 7,
    kPoints = 8
  };
  enum Action : std::int32_t { kAdd = 0, kDelete = 2, kDeleteAll = 3 };
  Header header;
  std::string ns;
  std::int32_t id{0};
  std::int32_t type{kSphere};
  std::int32_t action{kAdd};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  double yaw{0.0};  ///< [rad] about z
  Eigen::Vector3d scale{Eigen::Vector3d::Ones()};
  std::array<float, 4> color{1.0f, 1.0f, 1.0f, 1.0f};  ///< r, g, b, a in [0, 1]
  std::int64_t lifetime_ns{0};                         ///< 0: forever
  std::vector<Eigen::Vector3d> points;
};

/// visualization_msgs/MarkerArray.
struct MarkerArray {
  std::vector<Marker> markers;
};

// ---- rmw_dds_common (ROS 2 graph presence) ----

/// rmw_dds_common/Gid (Humble): an entity's 16-byte RTPS GUID as on the
/// wire, then 8 zero bytes.
using Gid = std::array<std::uint8_t, 24>;

/// rmw_dds_common/NodeEntitiesInfo's bound on a node's name and namespace.
inline constexpr std::size_t kMaxNodeNameLength = 256;

/// rmw_dds_common/NodeEntitiesInfo: one ROS 2 node and the GIDs of its
/// readers and writers.
struct NodeEntitiesInfo {
  std::string node_namespace;
  std::string node_name;
  std::vector<Gid> reader_gids;
  std::vector<Gid> writer_gids;
};

/// rmw_dds_common/ParticipantEntitiesInfo: what a ROS 2 process publishes
/// on ros_discovery_info (the nodes of its participant).
struct ParticipantEntitiesInfo {
  Gid gid{};
  std::vector<NodeEntitiesInfo> nodes;
};

// ---- sigmaplan_msgs ----

struct Counter {
  std::string name;
  std::uint64_t count{0};
};

struct AgentDetection {
  std::uint32_t id{0};
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};  ///< [m]
  bool has_covariance{false};
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Zero()};  ///< [m²]
};

struct AgentDetections {
  Header header;
  std::vector<AgentDetection> detections;
};

struct AgentBeliefMsg {
  std::uint32_t id{0};
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};        ///< [m]
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Identity()};  ///< [m²]
  Eigen::Vector2d velocity{Eigen::Vector2d::Zero()};        ///< [m/s]
  std::int64_t last_seen_ns{0};
};

struct AgentBeliefs {
  Header header;
  std::int64_t detection_stamp_ns{0};
  std::vector<AgentBeliefMsg> agents;
};

/// The most poses a path (nav_msgs/Path on `plan`) may have, on either
/// backend: 200 m at a millimetre apart, a hundred times a real global
/// plan's. Fast DDS refuses larger samples by their size (MaxSampleBytes);
/// Cyclone DDS delivers up to kMaxAnySampleBytes, so the conversion of both
/// checks the count too.
inline constexpr std::size_t kMaxPathPoses = 200'000;

/// The longest worker id [bytes] a reader accepts (WorkerStatus, a request's
/// shards, RolloutCosts, a planner's WorkerHealth): the planner keeps up to
/// 64 ids and lists them in every PlannerStatus, which a 1 MiB id from a
/// peer pushed above that type's size ceiling (every Fast DDS reader then
/// refused the planner's status).
inline constexpr std::size_t kMaxWorkerIdLength = 256;

struct RolloutShard {
  std::string worker_id;
  std::uint32_t begin{0};
  std::uint32_t end{0};
};

struct RolloutRequest {
  Header header;
  std::uint32_t iteration{0};
  std::uint64_t seed{0};
  std::uint64_t params_hash{0};
  std::int64_t deadline_ns{0};  ///< system clock
  std::uint32_t samples{0};
  Eigen::Vector3d robot_state{Eigen::Vector3d::Zero()};
  Eigen::Vector2d goal{Eigen::Vector2d::Zero()};
  Eigen::Matrix2Xd nominal;  ///< 2 x H
  std::vector<AgentBeliefMsg> agents;
  std::vector<RolloutShard> shards;
  Eigen::Matrix2Xd path;  ///< 2 x n local path to follow (goal its last point); n = 0: none
  /// RolloutInput::obstruction_scale: 1, or cost.standoff.obstruction_gain.
  double obstruction_scale{1.0};
};

struct RolloutCosts {
  Header header;
  std::uint32_t iteration{0};
  std::string worker_id;
  std::uint64_t params_hash{0};
  std::uint32_t begin{0};
  std::uint32_t end{0};
  std::vector<double> costs;
  std::uint32_t jittered{0};
  std::uint32_t non_finite{0};
  std::int64_t compute_ns{0};
};

struct ForecastStep {
  Eigen::Vector2d mean{Eigen::Vector2d::Zero()};
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Zero()};
  std::vector<Eigen::Vector2d> sigma_points;
  double min_lcb{0.0};
};

struct AgentPrediction {
  std::uint32_t id{0};
  std::vector<ForecastStep> steps;
};

struct AgentForecast {
  Header header;
  std::uint32_t iteration{0};
  double dt{0.0};
  std::vector<AgentPrediction> agents;
};

struct PlanMsg {
  Header header;
  std::uint32_t iteration{0};
  std::int64_t detection_stamp_ns{0};
  double dt{0.0};
  Eigen::Vector3d robot_state{Eigen::Vector3d::Zero()};
  Eigen::Matrix2Xd controls;  ///< 2 x H
  Eigen::Matrix3Xd states;    ///< 3 x (H + 1)
  double min_cost{0.0};
  double effective_samples{0.0};
};

struct WorkerHealth {
  std::string worker_id;
  bool alive{false};
  std::uint64_t shards_assigned{0};
  std::uint64_t shards_returned{0};
  std::uint64_t shards_late{0};
};

struct PlannerStatus {
  enum State : std::uint8_t { kPlanning = 0, kWaiting = 1, kStopped = 2, kGoalReached = 3 };
  Header header;
  std::uint32_t iteration{0};
  std::uint8_t state{kWaiting};
  std::string reason;
  std::int64_t detection_stamp_ns{0};
  std::int64_t iteration_ns{0};
  std::uint32_t samples{0};
  std::uint32_t samples_local{0};
  std::uint32_t samples_remote{0};
  std::uint64_t missed_periods{0};
  std::vector<WorkerHealth> workers;
  std::vector<Counter> counters;
};

struct WorkerStatus {
  Header header;
  std::string worker_id;
  std::uint64_t params_hash{0};
  std::uint32_t threads{0};
  std::uint64_t shards_evaluated{0};
  std::uint64_t samples_evaluated{0};
  std::vector<Counter> counters;
};

struct EstimatorStatus {
  Header header;
  std::uint32_t tracks{0};
  std::uint64_t detections_accepted{0};
  std::vector<Counter> counters;
};

struct AgentState {
  std::uint32_t id{0};
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};
  Eigen::Vector2d velocity{Eigen::Vector2d::Zero()};
};

struct AgentStates {
  Header header;
  std::vector<AgentState> agents;
};

/// Every message type: X(domain type, ROS package, wire type name).
#define SIGMAPLAN_MESSAGE_TYPES(X)                    \
  X(Twist, geometry_msgs, Twist)                      \
  X(PoseStamped, geometry_msgs, PoseStamped)          \
  X(Odometry, nav_msgs, Odometry)                     \
  X(Path, nav_msgs, Path)                             \
  X(Clock, rosgraph_msgs, Clock)                      \
  X(MarkerArray, visualization_msgs, MarkerArray)     \
  X(AgentDetections, sigmaplan_msgs, AgentDetections) \
  X(AgentBeliefs, sigmaplan_msgs, AgentBeliefs)       \
  X(RolloutRequest, sigmaplan_msgs, RolloutRequest)   \
  X(RolloutCosts, sigmaplan_msgs, RolloutCosts)       \
  X(AgentForecast, sigmaplan_msgs, AgentForecast)     \
  X(PlanMsg, sigmaplan_msgs, Plan)                    \
  X(PlannerStatus, sigmaplan_msgs, PlannerStatus)     \
  X(WorkerStatus, sigmaplan_msgs, WorkerStatus)       \
  X(EstimatorStatus, sigmaplan_msgs, EstimatorStatus) \
  X(AgentStates, sigmaplan_msgs, AgentStates)         \
  X(ParticipantEntitiesInfo, rmw_dds_common, ParticipantEntitiesInfo) \
  X(TfMessage, tf2_msgs, TFMessage)                   \
  X(OccupancyGrid, nav_msgs, OccupancyGrid)

/// One id per message type, for the type-erased backend interface.
enum class MessageType {
#define SIGMAPLAN_ENUM(domain, pkg, wire) k##domain,
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_ENUM)
#undef SIGMAPLAN_ENUM
};

template <class T>
struct MessageTypeOf;
#define SIGMAPLAN_TYPE_OF(domain, pkg, wire)                                \
  template <>                                                               \
  struct MessageTypeOf<domain> {                                            \
    static constexpr MessageType kValue = MessageType::k##domain;           \
    static constexpr const char* kRosName = #pkg "/msg/" #wire;             \
    static constexpr const char* kDdsName = #pkg "::msg::dds_::" #wire "_"; \
  };
SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_TYPE_OF)
#undef SIGMAPLAN_TYPE_OF

/// The largest serialised sample [bytes] a reader of `type` accepts: a
/// bigger one is refused before it is deserialised and counted as malformed
/// (Fast DDS; Cyclone DDS drops samples above the largest of these, see
/// kMaxAnySampleBytes). Each is the natural bound of the type with room to
/// spare: a person, belief or detection takes < 100 bytes and a process
/// takes at most 10 000 of them (tracker.max_agents), a plan 2 x H + 3 x
/// (H + 1) doubles with H <= 1000, a shard's costs <= 1e6 doubles, a path
/// ~100 bytes a pose, a map one byte a cell (kMaxMapTopicCells) and 64 KiB
/// for its header; fixed-size types get a few KiB for the frame id.
inline std::uint32_t MaxSampleBytes(MessageType type) {
  constexpr std::uint32_t kKiB = 1024, kMiB = 1024 * 1024;
  switch (type) {
    case MessageType::kTwist:
    case MessageType::kClock:
      return 4 * kKiB;
    case MessageType::kPoseStamped:
    case MessageType::kOdometry:
      return 64 * kKiB;
    case MessageType::kParticipantEntitiesInfo:  // ~48 bytes an endpoint
    case MessageType::kTfMessage:                // ~100 bytes a transform
      return 1 * kMiB;
    case MessageType::kPlanMsg:
    case MessageType::kPlannerStatus:
    case MessageType::kWorkerStatus:
    case MessageType::kEstimatorStatus:
      return 1 * kMiB;
    case MessageType::kAgentDetections:
    case MessageType::kAgentBeliefs:
    case MessageType::kAgentStates:
      return 2 * kMiB;
    case MessageType::kRolloutRequest:
      return 4 * kMiB;
    case MessageType::kOccupancyGrid:  // kMaxMapTopicCells bytes of cells, a header's KiB
      return 16 * kMiB + 64 * kKiB;
    case MessageType::kPath:  // ~230 000 poses of 72 bytes (kMaxPathPoses)
    case MessageType::kRolloutCosts:
      return 16 * kMiB;
    case MessageType::kMarkerArray:
    case MessageType::kAgentForecast:
      return 64 * kMiB;
  }
  return 64 * kMiB;
}

/// The largest of MaxSampleBytes: Cyclone DDS's per-process limit.
inline constexpr std::uint32_t kMaxAnySampleBytes = 64 * 1024 * 1024;

}  // namespace sigmaplan::msgs
