// A fake ROS 2 node for the wire-level interoperability test
// (tests/wire/ros2_wire_test.sh): what both vendor programs share. The
// messages here are plain C++ mirrors of the ROS 2 Humble fields the test
// uses; each vendor program
// (ros2_wire_fastdds.cc, ros2_wire_cyclonedds.cc) moves them to and from
// its own generated types (tests/wire/humble/*.idl) and implements Endpoints
// with the raw vendor API. Options, the three modes and every check live
// here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sigmaplan::wire {

struct Vec3 {
  double x{0.0}, y{0.0}, z{0.0};
};
struct Quat {
  double x{0.0}, y{0.0}, z{0.0}, w{1.0};
};
struct Header {
  std::int64_t stamp_ns{0};  ///< builtin_interfaces/Time as nanoseconds
  std::string frame_id;
};
/// nav_msgs/Odometry without the covariances.
struct Odom {
  Header header;
  std::string child_frame_id;
  Vec3 position;
  Quat orientation;
  Vec3 linear, angular;  ///< twist.twist
};
/// nav_msgs/OccupancyGrid (its MapMetaData's origin as a pose).
struct OccupancyGrid {
  Header header;
  std::int64_t map_load_time_ns{0};
  float resolution{0.0f};
  std::uint32_t width{0}, height{0};
  Vec3 origin_position;
  Quat origin_orientation;
  std::vector<std::int8_t> data;
};
/// geometry_msgs/Twist.
struct Twist {
  Vec3 linear, angular;
};
/// geometry_msgs/PoseStamped.
struct PoseStamped {
  Header header;
  Vec3 position;
  Quat orientation;
};

/// An RTPS GUID, its 16 bytes in wire order: the 12-byte prefix (the
/// participant's) then the 4-byte entity id.
struct Guid {
  std::array<std::uint8_t, 16> bytes{};
  bool operator<(const Guid& o) const { return bytes < o.bytes; }
  bool operator==(const Guid& o) const { return bytes == o.bytes; }
};
/// A remote DataWriter or DataReader as DDS discovery (SEDP) reports it.
struct DiscoveredEndpoint {
  Guid guid;
  std::string topic;  ///< the DDS topic name, e.g. "rt/cmd_vel"
  std::string type;   ///< the DDS type name
  bool writer{false};
};
/// What DDS discovery knows now: remote participants and their endpoints.
struct Discovery {
  std::vector<Guid> participants;
  std::vector<DiscoveredEndpoint> endpoints;
};
/// rmw_dds_common/Gid (Humble): char[24], a GUID's 16 bytes then 8 zeros.
using Gid = std::array<std::uint8_t, 24>;
/// rmw_dds_common/NodeEntitiesInfo.
struct NodeEntitiesInfo {
  std::string node_namespace;
  std::string node_name;
  std::vector<Gid> reader_gid_seq;
  std::vector<Gid> writer_gid_seq;
};
/// rmw_dds_common/ParticipantEntitiesInfo: one participant's ROS 2 nodes.
struct ParticipantEntitiesInfo {
  Gid gid{};
  std::vector<NodeEntitiesInfo> node_entities_info_seq;
};

enum class Mode { kSim, kPlanner, kGraph, kMap };
const char* ModeName(Mode mode);

/// --expect-writer / --expect-reader NODE=TOPIC.
struct EntityExpectation {
  std::string node;
  std::string topic;  ///< the DDS topic name
};

struct Options {
  int domain{-1};
  Mode mode{Mode::kSim};
  double match_timeout_s{30.0};  ///< discovery of the service's endpoints
  // --mode sim
  double vx{0.6}, vy{-0.4};  ///< [m/s] cmd_vel linear (body frame = map frame at yaw 0)
  double drive_s{4.0};       ///< cmd_vel published this long at 20 Hz
  double settle_s{1.0};      ///< the first part of driving is left out of the speed fit
  double observe_s{2.5};     ///< odom watched this long after the last cmd_vel
  double expect_yaw{0.0};    ///< [rad] the robot's (constant) heading
  std::string frame_id{"map"};
  std::string child_frame_id{"base_link"};
  // --mode planner
  double robot_x{-4.0}, robot_y{4.0};  ///< [m] the odometry published (clear of obstacles)
  /// [m] goal A at robot + (dx, dy), B at robot - (dx, dy). Along an axis:
  /// the planner clips each axis to u_max, so off the axes its commands lean
  /// towards the diagonal (seen 14 deg off at (3, 1.5)).
  double goal_dx{3.0}, goal_dy{0.0};
  double phase_timeout_s{30.0};  ///< per goal
  // --mode map: the map expected on map (its frame: frame_id)
  std::uint32_t map_width{0}, map_height{0};  ///< 0: any
  // --mode graph (match_timeout_s: until every expectation holds)
  std::vector<std::string> expect_nodes;  ///< node names, namespace "/"
  std::vector<EntityExpectation> expect_writers, expect_readers;
  bool verbose{false};  ///< print every discovered participant and endpoint
};

/// Parses the command line; prints usage and exits 2 on an error, 0 on --help.
Options ParseOptions(int argc, char** argv, const char* program);

/// The endpoints of one mode, made by a vendor program with its raw API:
/// sim mode: writer cmd_vel, reader odom; planner mode: writers odom,
/// goal_pose and sigmaplan/detections, reader cmd_vel. Every one with
/// rclcpp::QoS(10): reliable, volatile, keep last 10. Graph mode: a reader
/// of ros_discovery_info (reliable, transient local, keep last 1, as rmw's)
/// and DDS discovery of the domain. Map mode: a reader of map (reliable,
/// transient local, keep last 1: nav2_map_server's), made after the
/// simulator published its map (ros2_wire_test.sh waits for it). A call for an endpoint the mode
/// does not have is a programming error (throws).
class Endpoints {
 public:
  virtual ~Endpoints() = default;
  /// Remote endpoints matched with ours on that topic.
  virtual int CmdVelMatched() = 0;
  virtual int OdomMatched() = 0;
  virtual int GoalMatched() = 0;
  virtual int DetectionsMatched() = 0;
  virtual void WriteCmdVel(const Twist& m) = 0;
  virtual void WriteOdom(const Odom& m) = 0;
  virtual void WriteGoal(const PoseStamped& m) = 0;
  /// An empty sigmaplan_msgs/AgentDetections batch (a tracker seeing nobody).
  virtual void WriteNoDetections(const Header& h) = 0;
  /// The next received sample, false when none is waiting.
  virtual bool TakeOdom(Odom* m) = 0;
  virtual bool TakeCmdVel(Twist* m) = 0;
  /// Map mode: the map's writers matched, and the next map received (false
  /// when none is waiting).
  virtual int MapMatched() = 0;
  virtual bool TakeMap(OccupancyGrid* m) = 0;
  /// Graph mode: the next ros_discovery_info sample received (a vendor
  /// program takes them as they arrive: on an unkeyed topic keep last 1
  /// keeps one sample of all writers together), false when none is waiting.
  virtual bool TakeParticipantInfo(ParticipantEntitiesInfo* m) = 0;
  /// Graph mode: the remote participants and endpoints discovered so far
  /// and not gone, this process's own left out.
  virtual Discovery Discovered() = 0;
};

/// Runs the mode; prints what it saw and "PASS: ..." or "FAIL: reason".
/// Returns the exit status: 0 pass, 1 fail.
int Run(const Options& options, Endpoints* endpoints);

/// System clock [ns since the epoch]: ROS time of a stamp.
std::int64_t WallNs();

/// builtin_interfaces/Time <-> ns.
void SplitStamp(std::int64_t ns, std::int32_t* sec, std::uint32_t* nanosec);
std::int64_t JoinStamp(std::int32_t sec, std::uint32_t nanosec);

/// The participant's user_data, as a ROS 2 node (rmw) sets it.
inline constexpr const char* kRosUserData = "enclave=/;";
inline constexpr int kRosHistoryDepth = 10;  ///< rclcpp::QoS(10)

}  // namespace sigmaplan::wire
