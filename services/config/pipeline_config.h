// The services' configuration (idl/config/pipeline.proto): one text-format
// file shared by every process of a deployment — the scenario (world, robot,
// models, planner), the transport, and each role's options. Every role reads
// the same file, so the planner and its workers agree on the parameters
// (checked at run time by a hash, ParamsHash).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "services/config/scenario_config.h"
#include "services/transport/transport.h"
#include "simulator/scenario.h"

namespace sigmaplan {

struct EstimatorConfig {
  /// 0: beliefs after every detections batch; > 0: at this rate, predicted to now.
  double publish_rate_hz{0.0};
  std::string frame_id{"map"};                    ///< detections in another frame are rejected
  bool detections_best_effort{false};             ///< reader QoS: true accepts best-effort trackers
  std::int64_t max_future_stamp_ns{500'000'000};  ///< detections stamped further ahead: refused
  int stamp_resync_after{20};  ///< stamps back this often in a row: the tracker restarts
};

struct PlannerServiceConfig {
  std::int64_t max_input_age_ns{100'000'000};   ///< beliefs/odometry older: stop
  std::int64_t worker_timeout_ns{500'000'000};  ///< no WorkerStatus for this long: dead
  /// After the request: a shard still missing is waited for only if its
  /// worker usually answers before this process could evaluate it.
  std::int64_t shard_deadline_ns{30'000'000};
  bool evaluate_locally{true};  ///< the planner takes one share of the samples itself
  /// false: idle (WAITING) until a goal arrives on goal_pose or plan; true:
  /// the scenario's goal from the start (the simulator's pipelines).
  bool goal_from_scenario{false};
  std::int64_t max_future_stamp_ns{500'000'000};  ///< beliefs stamped further ahead: refused
  int stamp_resync_after{20};  ///< beliefs back this often in a row: followed from there
  std::string frame_id{"map"};
  /// Samples of every returned shard evaluated again here (a random run of
  /// them); a worker whose costs differ in any bit is kept out for
  /// worker_backoff_ns. 0: workers are trusted.
  int verify_samples{32};
  std::int64_t worker_backoff_ns{10'000'000'000};
  std::optional<std::uint64_t> verify_seed;  ///< unset: drawn at start
  /// Beliefs' detections or odometry stamped longer ago (this host's clock):
  /// stop. 0: off; not used in lockstep (simulated time).
  std::int64_t max_stamp_age_ns{300'000'000};
  /// Dynamic transforms taking odometry into frame_id: stamped within this of it.
  std::int64_t transform_tolerance_ns{500'000'000};
  /// > 0: each cmd_vel is sent again this long after it unless a newer one
  /// went out first (lossy links); below the period. 0: off.
  std::int64_t cmd_vel_repeat_ns{0};
  /// true: WAITING ("no map") until a map arrives on `map`; false: the
  /// scenario's map until then. Either way a map there replaces it.
  bool map_from_topic{false};
};

struct WorkerConfig {
  int threads{1};
  std::int64_t status_period_ns{100'000'000};
};

struct SimulatorConfig {
  bool lockstep{false};  ///< next step when the planner answered (deterministic)
  std::int64_t lockstep_timeout_ns{2'000'000'000};  ///< give up waiting: zero command
  std::uint64_t seed{1};
  int steps{0};  ///< 0: the scenario's episode_steps
  std::string frame_id{"map"};
  std::string odom_frame{"odom"};  ///< odometry's frame; frame_id: no odom frame
  Eigen::Vector3d odom_offset{Eigen::Vector3d::Zero()};  ///< odom_frame in frame_id [x, y, yaw]
};

struct PipelineConfig {
  std::string source;  ///< the file it came from
  /// From the scenario file, or with simulated false from the robot file
  /// (no people, no goal: LoadRobotFile).
  Scenario scenario;
  bool simulated{true};
  transport::ParticipantOptions transport;
  /// DDS Security: the SROS2 keystore, absolute; empty: none. Each role's
  /// participant takes its enclave from it (nodes::MakeParticipant).
  std::string security_keystore;
  /// ROS 2 graph presence: each role announces itself as the ROS 2 node
  /// node_prefix + its name (nodes::RosNodeName).
  bool ros_graph{true};
  std::string node_prefix{"sigmaplan_"};
  EstimatorConfig estimator;
  PlannerServiceConfig planner;
  WorkerConfig worker;
  SimulatorConfig simulator;
  std::uint64_t params_hash{0};  ///< of everything that changes a rollout cost
};

/// Reads a pipeline file; scenario and profile paths are relative to it.
/// Throws ConfigError ("file:line:col: field: what").
PipelineConfig LoadPipelineFile(const std::string& path);

}  // namespace sigmaplan
