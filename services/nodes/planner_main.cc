// sigmaplan-planner: the MPPI coordinator (docs/ARCHITECTURE.md). Plans on every
// new beliefs message; shards the samples over live workers with a deadline,
// evaluates its own share and every missing shard itself in the same period.
#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include "planner/goal_checker.h"
#include "planner/mppi.h"
#include "planner/robot_model.h"
#include "services/nodes/map_topic.h"
#include "services/nodes/markers.h"
#include "services/nodes/node.h"
#include "services/nodes/shard_coordinator.h"
#include "services/nodes/stamp_guard.h"
#include "services/nodes/tf_buffer.h"
#include "simulator/scenario.h"

namespace sigmaplan::nodes {
namespace {

constexpr const char* kRole = "planner";
/// Goals further out than this [m] on either axis are refused.
constexpr double kMaxGoalCoordinate = 1e6;

/// sigmaplan/sample_markers: how many sampled trajectories, how often.
struct SampleMarkerFlags {
  int count{30};  ///< 0: not published
  int every{5};   ///< iterations between two arrays (5: 4 Hz at 20 Hz)
};

ParticipantId ParticipantOf(const transport::SampleInfo& info) {
  ParticipantId p;
  std::copy(info.writer.begin(), info.writer.begin() + p.size(), p.begin());
  return p;
}

/// "01.0f.78.fd.0b.22.39.4b.00.00.00.00", as DDS tools print GUID prefixes.
std::string HexPrefix(const ParticipantId& p) {
  std::string s;
  char byte[4];
  for (std::uint8_t b : p) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    s += (s.empty() ? "" : ".") + std::string(byte);
  }
  return s;
}

/// Whether two costs are the same bits (NaN included).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class PlannerNode {
 public:
  PlannerNode(const PipelineConfig& config, const SampleMarkerFlags& sample_markers)
      : config_(config),
        sample_flags_(sample_markers),
        base_scenario_(config.scenario),
        base_params_hash_(config.params_hash),
        planner_(std::make_unique<MppiPlanner>(
            config.scenario.planner, config.scenario.predictor_model, config.scenario.obstacles)),
        goal_checker_(config.scenario.goal_checker),
        path_follower_(config.scenario.planner.path_following,
                       config.scenario.planner.cost.robot_radius, config.scenario.obstacles,
                       config.scenario.planner.cost.map.get()),
        verify_seed_(config.planner.verify_seed ? *config.planner.verify_seed
                                                : std::random_device{}()),
        verify_rng_(verify_seed_),
        participant_(MakeParticipant(config, kRole, &counters_)) {
    std::copy_n(participant_->guid().begin(), own_prefix_.size(), own_prefix_.begin());
    if (config.planner.goal_from_scenario) {
      goal_ = Goal{config.scenario.planner.cost.goal, {}};
      own_path_pending_ = following();
    }
    const auto& q = transport::kRos2Default;
    cmd_vel_ = participant_->CreateWriter<msgs::Twist>(participant_->Topic(topics::kCmdVel), q);
    plan_ = participant_->CreateWriter<msgs::PlanMsg>(participant_->Topic(topics::kPlan), q);
    local_plan_ =
        participant_->CreateWriter<msgs::Path>(participant_->Topic(topics::kLocalPlan), q);
    if (following()) {
      global_plan_ =
          participant_->CreateWriter<msgs::Path>(participant_->Topic(topics::kGlobalPlan), q);
    }
    status_ = participant_->CreateWriter<msgs::PlannerStatus>(
        participant_->Topic(topics::kPlannerStatus), q);
    request_ = participant_->CreateWriter<msgs::RolloutRequest>(
        participant_->Topic(topics::kRolloutRequest), transport::kRollout);
    if (sample_flags_.count > 0) {
      sample_markers_ = participant_->CreateWriter<msgs::MarkerArray>(
          participant_->Topic(topics::kSampleMarkers), q);
      // Lifetime: a few periods of the array, so a stopped planner's vanish
      // and a live planner's never flicker.
      sample_options_.count = sample_flags_.count;
      sample_options_.lifetime_ns = std::max<std::int64_t>(
          1'000'000'000, 3 * static_cast<std::int64_t>(sample_flags_.every) * period_ns_);
    }
    auto error = [this](const char* topic) { return MalformedCounter(kRole, &counters_, topic); };
    // Best effort, like odometry: only the newest beliefs matter, and a
    // reliable reader would hold every later sample back while a lost one
    // is sent again (docs/FAULTS.md, lossy links). Matches any writer.
    readers_.push_back(participant_->CreateReader<msgs::AgentBeliefs>(
        participant_->Topic(topics::kBeliefs), transport::kSensorData,
        [this](const msgs::AgentBeliefs& m) { OnBeliefs(m); }, error(topics::kBeliefs)));
    // Best effort: matches the reliable and the best-effort odometry of
    // robot drivers (docs/ROS2.md, QoS).
    readers_.push_back(participant_->CreateReader<msgs::Odometry>(
        participant_->Topic(topics::kOdom), transport::kSensorData,
        [this](const msgs::Odometry& m) { OnOdometry(m); }, error(topics::kOdom)));
    readers_.push_back(participant_->CreateReader<msgs::TfMessage>(
        participant_->Topic(topics::kTf), kTfQos,
        [this](const msgs::TfMessage& m) { OnTf(m, false); }, error(topics::kTf)));
    readers_.push_back(participant_->CreateReader<msgs::TfMessage>(
        participant_->Topic(topics::kTfStatic), kTfStaticReaderQos,
        [this](const msgs::TfMessage& m) { OnTf(m, true); }, error(topics::kTfStatic)));
    readers_.push_back(participant_->CreateReader<msgs::PoseStamped>(
        participant_->Topic(topics::kGoalPose), q,
        [this](const msgs::PoseStamped& m) { OnGoal(m); }, error(topics::kGoalPose)));
    // Global paths and maps can be megabytes: taken on their own threads,
    // they delay no beliefs, odometry or costs; only the newest counts.
    readers_.push_back(participant_->CreateReaderWithInfo<msgs::Path>(
        participant_->Topic(topics::kGlobalPlan), transport::OnOwnThread(q, 1),
        [this](const msgs::Path& m, const transport::SampleInfo& info) { OnGlobalPlan(m, info); },
        error(topics::kGlobalPlan)));
    readers_.push_back(participant_->CreateReaderWithInfo<msgs::RolloutCosts>(
        participant_->Topic(topics::kRolloutCosts), transport::kRollout,
        [this](const msgs::RolloutCosts& m, const transport::SampleInfo& info) {
          OnCosts(m, info);
        },
        error(topics::kRolloutCosts)));
    readers_.push_back(participant_->CreateReaderWithInfo<msgs::WorkerStatus>(
        participant_->Topic(topics::kWorkerStatus), q,
        [this](const msgs::WorkerStatus& m, const transport::SampleInfo& info) {
          OnWorker(m, info);
        },
        error(topics::kWorkerStatus)));
    // Our own cmd_vel writer matches it: one writer expected.
    cmd_vel_watch_reader_ = participant_->CreateReader<msgs::Twist>(
        participant_->Topic(topics::kCmdVel), q, [](const msgs::Twist&) {}, error(topics::kCmdVel));
    cmd_vel_watch_.emplace(cmd_vel_watch_reader_.get(), topics::kCmdVel, 1);
    // The map of the scenario, if any: the same one from `map` (the
    // simulator's) changes nothing.
    if (config.scenario.grid) {
      map_newest_ = MapMessage(*config.scenario.grid, {0, config.planner.frame_id}, 0);
      map_current_ = map_newest_;
    }
    readers_.push_back(participant_->CreateReader<msgs::OccupancyGrid>(
        participant_->Topic(topics::kMap), transport::OnOwnThread(kMapQos, 1),
        [this](const msgs::OccupancyGrid& m) { OnMap(m); }, error(topics::kMap)));
    map_thread_ = std::thread([this] { BuildMaps(); });
  }

  // Readers first: their callbacks use the members declared after them.
  ~PlannerNode() {
    readers_.clear();
    cmd_vel_watch_reader_.reset();
    {
      std::lock_guard<std::mutex> lock(map_mutex_);
      map_stop_ = true;
    }
    map_cv_.notify_all();
    map_thread_.join();
  }

  void Run() {
    Log(kRole, "started",
        "samples=" + std::to_string(config_.scenario.planner.mppi.samples) +
            " variant=" + VariantName(config_.scenario.planner.prediction) +
            " domain=" + std::to_string(config_.transport.domain_id) +
            " verify_samples=" + std::to_string(config_.planner.verify_samples) +
            " verify_seed=" + std::to_string(verify_seed_));
    std::unique_lock<std::mutex> lock(mutex_);
    {
      // Before the first period, and under the lock (goal and cost
      // callbacks touch the planner): first-use costs out of the way.
      const std::int64_t t0 = SteadyNs();
      const RolloutInput warm = StartInput(config_.scenario);
      if (!planner_->WarmUp(warm.robot, warm.agents, [] { return g_stop.load(); })) {
        Log(kRole, "stopped", "signal during warm-up");
        return;
      }
      Log(kRole, "warmed_up", std::to_string((SteadyNs() - t0) / 1'000'000) + " ms");
    }
    while (!g_stop.load()) {
      // Wake for new beliefs, when the inputs would turn stale, and once a
      // period while stopped or waiting (the stop command is repeated).
      const std::int64_t now = SteadyNs();
      if (now >= next_watch_ns_) {
        cmd_vel_watch_->Check(kRole, &counters_);
        next_watch_ns_ = now + 1'000'000'000;
      }
      const std::int64_t max_age = config_.planner.max_input_age_ns;
      std::int64_t wake = now + (stopped_ ? period_ns_ : max_age);
      if (!stopped_ && beliefs_rx_ns_ > 0) {
        wake = std::min(wake, std::min(beliefs_rx_ns_, odom_rx_ns_) + max_age + 1);
        if (!config_.simulator.lockstep) wake = std::min(wake, last_plan_ns_ + LateAfterNs());
      }
      if (repeat_) wake = std::min(wake, repeat_->first);
      cv_.wait_for(lock, std::chrono::nanoseconds(std::max<std::int64_t>(wake - now, 0)),
                   [this] { return new_beliefs_ || g_stop.load(); });
      if (g_stop.load()) break;
      if (repeat_ && SteadyNs() >= repeat_->first) {
        cmd_vel_->Write(repeat_->second);
        repeat_.reset();
      }
      const bool triggered = new_beliefs_;
      new_beliefs_ = false;
      Step(triggered, &lock);
    }
    LogTimings();
    lock.unlock();
    cmd_vel_->Write(msgs::Twist{});  // leave the robot standing
    Log(kRole, "stopped", "signal");
  }

 private:
  // ---- inputs (backend threads) ----

  void OnBeliefs(const msgs::AgentBeliefs& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m.header.frame_id != config_.planner.frame_id) {
      Reject("rejected_beliefs_frame", "beliefs in frame '" + m.header.frame_id + "', expected '" +
                                           config_.planner.frame_id + "'");
      return;
    }
    for (const msgs::AgentBeliefMsg& b : m.agents) {
      if (b.position.cwiseAbs().maxCoeff() > kMaxPositionCoordinate) {
        Reject("rejected_beliefs_out_of_range", "belief of person " + std::to_string(b.id) +
                                                    " beyond " +
                                                    std::to_string(kMaxPositionCoordinate) + " m");
        return;
      }
    }
    const StampGuard::Verdict verdict = belief_stamps_.Check(m.header.stamp_ns, WallNs());
    if (verdict == StampGuard::Verdict::kInFuture ||
        verdict == StampGuard::Verdict::kNotIncreasing) {
      Reject(verdict == StampGuard::Verdict::kInFuture ? "rejected_beliefs_stamp_in_future"
                                                       : "rejected_beliefs_stamp_backwards",
             "beliefs " + belief_stamps_.Why(verdict, m.header.stamp_ns));
      return;
    }
    if (verdict == StampGuard::Verdict::kAcceptAfterResync) {
      counters_.Add("beliefs_stamp_resyncs");
      Log(kRole, "stamp_resync",
          "beliefs followed from stamp " + std::to_string(m.header.stamp_ns));
    }
    if (new_beliefs_) counters_.Add("beliefs_superseded");
    beliefs_ = m;
    beliefs_rx_ns_ = SteadyNs();
    new_beliefs_ = true;
    cv_.notify_all();
  }

  void OnOdometry(const msgs::Odometry& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(m.pose.x) || !std::isfinite(m.pose.y) || !std::isfinite(m.pose.yaw)) {
      Reject("rejected_odometry_non_finite", "odometry pose is not finite");
      return;
    }
    if (std::max(std::abs(m.pose.x), std::abs(m.pose.y)) > kMaxPositionCoordinate) {
      Reject("rejected_odometry_out_of_range", "odometry at (" + std::to_string(m.pose.x) + ", " +
                                                   std::to_string(m.pose.y) + ") is beyond " +
                                                   std::to_string(kMaxPositionCoordinate) + " m");
      return;
    }
    msgs::Odometry odom = m;
    if (m.header.frame_id != config_.planner.frame_id) {
      // REP 105 odometry: into the planning frame through /tf, as Nav2's
      // controllers take the robot's pose.
      Transform2 planning_from_odom;
      std::string why;
      if (!tf_.Lookup(config_.planner.frame_id, m.header.frame_id, m.header.stamp_ns,
                      config_.planner.transform_tolerance_ns, &planning_from_odom, &why)) {
        Reject("rejected_odometry_no_transform", "odometry in frame '" + m.header.frame_id +
                                                     "' cannot be had in '" +
                                                     config_.planner.frame_id + "': " + why);
        return;
      }
      odom.header.frame_id = config_.planner.frame_id;
      odom.pose = Compose(planning_from_odom, m.pose);
    }
    odom_ = odom;
    odom_rx_ns_ = SteadyNs();
    cv_.notify_all();
  }

  void OnTf(const msgs::TfMessage& m, bool is_static) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const msgs::TransformStamped& t : m.transforms) {
      std::string why;
      if (!tf_.Set(t, is_static, kMaxPositionCoordinate, &why)) {
        Reject(is_static ? "rejected_tf_static" : "rejected_tf", why);
      }
    }
  }

  void OnGoal(const msgs::PoseStamped& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (SetGoal(m)) {
      own_path_pending_ = following();
      global_path_.reset();
    }
  }

  // ---- the map (a backend thread, then the map thread) ----

  /// A map on `map`: checked here, built on the map thread (BuildMaps),
  /// taken at the start of a period (AdoptMap). The newest one wins: one
  /// not yet built is replaced.
  void OnMap(const msgs::OccupancyGrid& m) {
    if (const std::optional<MapRejection> r =
            CheckMap(m, config_.planner.frame_id, kMaxPositionCoordinate)) {
      Reject(r->counter, r->what);
      return;
    }
    std::lock_guard<std::mutex> lock(map_mutex_);
    if (map_newest_ && SameMap(*map_newest_, m)) {
      counters_.Add("maps_unchanged");  // e.g. the simulator's, which the scenario has
      // The map in use came on `map`: enough for map_from_topic.
      if (map_current_ && SameMap(*map_current_, m)) map_confirmed_ = true;
      return;
    }
    counters_.Add("maps_received");
    Log(kRole, "map_received", DescribeMap(m) + ": building its walls");
    map_newest_ = m;
    map_pending_ = m;
    map_cv_.notify_all();
  }

  /// The map thread: the distance field of each new map and a planner on
  /// it, warmed up, off the control loop. The hospital's map took 20-24 ms
  /// for the field and 217-304 ms for the planner (its geodesic goal field,
  /// the warm-up) on a 2-core VM: several periods (docs/ROS2.md, The map).
  void BuildMaps() {
    std::unique_lock<std::mutex> lock(map_mutex_);
    while (true) {
      map_cv_.wait(lock, [this] { return map_pending_.has_value() || map_stop_; });
      if (map_stop_) return;
      msgs::OccupancyGrid m = std::move(*map_pending_);
      map_pending_.reset();
      lock.unlock();
      std::optional<BuiltMap> built;
      try {
        built = BuildMap(std::move(m));
      } catch (const std::exception& e) {
        Reject("rejected_map_build", std::string("map not taken: ") + e.what());
      }
      lock.lock();
      if (built) map_built_ = std::move(built);  // the newest replaces one not yet taken
    }
  }

  /// What AdoptMap swaps in.
  struct BuiltMap {
    msgs::OccupancyGrid message;
    std::uint64_t params_hash{0};
    MapWalls walls;
    std::unique_ptr<MppiPlanner> planner;
    std::int64_t field_ns{0}, planner_ns{0};
  };

  /// On the map thread: the walls of `m` (the scenario's drawn in) and a
  /// planner on them, its geodesic goal field made for the current goal.
  std::optional<BuiltMap> BuildMap(msgs::OccupancyGrid m) {
    BuiltMap b;
    const std::int64_t t0 = SteadyNs();
    b.walls = BuildMapWalls(m, base_scenario_.walls);
    const std::int64_t t1 = SteadyNs();
    PlannerParams params = base_scenario_.planner;
    params.cost.map = b.walls.field;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (goal_) params.cost.goal = goal_->position;
    }
    b.planner = std::make_unique<MppiPlanner>(params, base_scenario_.predictor_model,
                                              base_scenario_.obstacles);
    Scenario warm_scenario = base_scenario_;
    warm_scenario.planner = params;
    const RolloutInput warm = StartInput(warm_scenario);
    if (!b.planner->WarmUp(warm.robot, warm.agents, [] { return g_stop.load(); })) {
      return std::nullopt;
    }
    b.field_ns = t1 - t0;
    b.planner_ns = SteadyNs() - t1;
    b.params_hash = MapParamsHash(base_params_hash_, m);
    b.message = std::move(m);
    return b;
  }

  /// At the start of a period (no shard out): a built map replaces the one
  /// in use: the planner (carrying on with its warm start, goal, path and
  /// iteration), the walls of goal checks and of the path follower, whose
  /// own grid path is made again; the workers are used again once they
  /// have the same map (its hash). With mutex_ held.
  void AdoptMap() {
    std::optional<BuiltMap> b;
    bool confirmed = false;
    {
      std::lock_guard<std::mutex> lock(map_mutex_);
      b.swap(map_built_);
      if (b) map_current_ = b->message;
      confirmed = map_confirmed_;
    }
    if (!b) {
      if (confirmed && !map_in_use_) {
        map_in_use_ = true;
        Log(kRole, "map", "the map on map is the scenario's: kept");
      }
      return;
    }
    b->planner->ContinueFrom(*planner_);
    planner_ = std::move(b->planner);
    config_.scenario.planner.cost.map = b->walls.field;
    config_.scenario.grid = b->walls.grid;
    path_follower_ = PathFollower(config_.scenario.planner.path_following,
                                  config_.scenario.planner.cost.robot_radius,
                                  config_.scenario.obstacles, b->walls.field.get());
    if (following() && global_path_) {
      path_follower_.SetPath(*global_path_);
    } else if (following() && goal_) {
      own_path_pending_ = true;
    }
    config_.params_hash = b->params_hash;
    shards_.SetParamsHash(b->params_hash);
    map_in_use_ = true;
    counters_.Add("maps_taken");
    Log(kRole, "map",
        "taken from map: " + DescribeMap(b->message) + "; distance field " +
            std::to_string(b->field_ns / 1'000'000) + " ms and planner " +
            std::to_string(b->planner_ns / 1'000'000) + " ms on the map thread; parameters hash " +
            std::to_string(b->params_hash));
  }

  /// Whether following a global path is configured (path_following).
  bool following() const { return config_.scenario.planner.path_following.enabled; }

  /// The goal of a goal_pose or of a global path's end, checked; false
  /// (counted, logged) if refused. With mutex_ held.
  bool SetGoal(const msgs::PoseStamped& m) {
    if (!std::isfinite(m.pose.x) || !std::isfinite(m.pose.y)) {
      Reject("rejected_goal_non_finite", "goal is not finite");
      return false;
    }
    const Eigen::Vector2d position(m.pose.x, m.pose.y);
    if (position.cwiseAbs().maxCoeff() > kMaxGoalCoordinate ||
        !GoalFieldFits(config_.scenario.planner.cost, config_.scenario.obstacles, position)) {
      Reject("rejected_goal_out_of_range",
             "goal (" + std::to_string(m.pose.x) + ", " + std::to_string(m.pose.y) +
                 ") is beyond " + std::to_string(kMaxGoalCoordinate) +
                 " m or too far from the obstacles for the geodesic goal's grid");
      return false;
    }
    // RViz stamps goals with its fixed frame; an empty frame is taken as the
    // planning frame (`ros2 topic pub` without a header).
    if (!m.header.frame_id.empty() && m.header.frame_id != config_.planner.frame_id) {
      Reject("rejected_goal_frame", "goal in frame '" + m.header.frame_id + "', expected '" +
                                        config_.planner.frame_id + "'");
      return false;
    }
    // Starting from rest (no goal, or the last one reached), the warm start
    // is stale: back to the initial guess. A goal changed on the way keeps it.
    if (!goal_ || goal_state_ == GoalState::kReached) planner_->Reset();
    goal_ = Goal{{m.pose.x, m.pose.y}, m.pose.yaw};
    goal_checker_.Reset();
    planner_->SetGoal(goal_->position);
    Log(kRole, "goal", std::to_string(m.pose.x) + " " + std::to_string(m.pose.y));
    return true;
  }

  /// A global path: its end is the goal; with path_following, the path is
  /// followed. Our own path (published on the same topic) is ignored. The
  /// poses are checked before the planner's mutex is taken: a path can have
  /// msgs::kMaxPathPoses of them.
  void OnGlobalPlan(const msgs::Path& m, const transport::SampleInfo& info) {
    if (ParticipantOf(info) == own_prefix_) return;
    if (m.poses.empty()) {
      Reject("rejected_plan_empty", "global path with no pose");
      return;
    }
    std::vector<Eigen::Vector2d> points;
    points.reserve(m.poses.size());
    for (const msgs::PoseStamped& p : m.poses) {
      const Eigen::Vector2d q(p.pose.x, p.pose.y);
      if (!q.allFinite() || q.cwiseAbs().maxCoeff() > kMaxGoalCoordinate) {
        Reject("rejected_plan_point", "global path with a pose not finite or beyond " +
                                          std::to_string(kMaxGoalCoordinate) + " m");
        return;
      }
      points.push_back(q);
    }
    msgs::PoseStamped end = m.poses.back();  // the goal: where the global path ends
    if (end.header.frame_id.empty()) end.header.frame_id = m.header.frame_id;
    std::lock_guard<std::mutex> lock(mutex_);
    // A global planner republishes its path (Nav2's, about every second): a
    // goal the same as the one in use is not set again, so a reached goal
    // stays reached; only the path is taken.
    const bool same_goal = goal_ && goal_->position == points.back() &&
                           goal_->yaw == end.pose.yaw &&
                           end.header.frame_id == config_.planner.frame_id;
    if (!same_goal && !SetGoal(end)) return;
    // Counted; logged the first time and every power of ten.
    const std::uint64_t paths = counters_.Add("global_paths");
    if (!following()) return;
    global_path_ = points;
    path_follower_.SetPath(std::move(points));
    own_path_pending_ = false;
    if (IsPowerOfTen(paths)) {
      Log(kRole, "path", std::to_string(m.poses.size()) + " poses from a global planner, " +
                             std::to_string(path_follower_.path().length()) + " m");
    }
  }

  /// Our own path to the goal (path_following without a global planner):
  /// followed and published on `plan`; if there is none, the goal alone.
  void PlanOwnPath(const Eigen::Vector2d& robot) {
    own_path_pending_ = false;
    std::string error;
    if (!path_follower_.PlanPath(robot, goal_->position, &error)) {
      Reject("grid_path_failed", error + "; planning towards the goal alone");
      return;
    }
    const GlobalPath& path = path_follower_.path();
    msgs::Path m;
    m.header = {odom_->header.stamp_ns, config_.planner.frame_id};
    for (std::size_t i = 0; i < path.points().size(); ++i) {
      const Eigen::Vector2d& p = path.points()[i];
      const Eigen::Vector2d d = path.points()[std::min(i + 1, path.points().size() - 1)] -
                                path.points()[i == 0 ? 0 : i - 1];
      m.poses.push_back({m.header, {p.x(), p.y(), std::atan2(d.y(), d.x())}});
    }
    global_plan_->Write(m);
    Log(kRole, "path", "grid path of " + std::to_string(path.points().size()) + " points, " +
                           std::to_string(path.length()) + " m");
  }

  void OnCosts(const msgs::RolloutCosts& m, const transport::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ParticipantId from = ParticipantOf(info);
    std::int64_t round_trip_ns = 0;
    switch (shards_.OnCosts(m.iteration, m.worker_id, from, m.params_hash, m.begin, m.end,
                            m.costs.size(), SteadyNs(), &round_trip_ns)) {
      case ShardCoordinator::CostsVerdict::kOldIteration:
        counters_.Add("costs_for_old_iteration");
        return;
      case ShardCoordinator::CostsVerdict::kOtherParticipant:
        Reject("rejected_costs_from_other_participant",
               "costs as worker '" + m.worker_id + "' from participant " + HexPrefix(from) +
                   ", not from " + HexPrefix(shards_.OwnerOf(m.worker_id)) +
                   " which uses that id");
        return;
      case ShardCoordinator::CostsVerdict::kMismatch:
        Reject("rejected_costs", "costs from " + m.worker_id + " for [" + std::to_string(m.begin) +
                                     ", " + std::to_string(m.end) +
                                     ") do not match the request");
        return;
      case ShardCoordinator::CostsVerdict::kTaken:
        counters_.Add("costs_after_local_evaluation");  // late: the planner took the shard
        return;
      case ShardCoordinator::CostsVerdict::kAccepted:
        break;
    }
    const double round_trip_ms = round_trip_ns * 1e-6;
    round_trip_ms_.push_back(round_trip_ms);
    transport_ms_.push_back(round_trip_ms - m.compute_ns * 1e-6);
    worker_ms_per_sample_.push_back(m.compute_ns * 1e-6 / static_cast<double>(m.end - m.begin));
    planner_->SetCosts(static_cast<int>(m.begin), static_cast<int>(m.end), m.costs.data());
    cv_.notify_all();
  }

  void OnWorker(const msgs::WorkerStatus& m, const transport::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ParticipantId from = ParticipantOf(info);
    const ParticipantId owner = shards_.OwnerOf(m.worker_id);
    const std::optional<std::uint64_t> before = shards_.ParamsHashOf(m.worker_id);
    switch (shards_.OnStatus(m.worker_id, from, m.params_hash, SteadyNs())) {
      case ShardCoordinator::StatusVerdict::kTableFull:
        // A flood of made-up ids cannot grow the table (nor the status).
        Reject("rejected_worker_table_full",
               "worker '" + m.worker_id + "': already " +
                   std::to_string(ShardCoordinator::kMaxWorkers) + " workers known");
        return;
      case ShardCoordinator::StatusVerdict::kIdInUse:
        // A second worker with the same id, or a peer posing as one.
        Reject("rejected_worker_id_in_use", "worker '" + m.worker_id + "' from participant " +
                                                HexPrefix(from) +
                                                ": the id is in use by participant " +
                                                HexPrefix(owner));
        return;
      case ShardCoordinator::StatusVerdict::kAccepted:
        break;
    }
    if (before != m.params_hash && m.params_hash != config_.params_hash) {
      Log(kRole, "worker_params_mismatch", m.worker_id + " has other parameters: not used");
    }
  }

  void Reject(const std::string& counter, const std::string& what) {
    CountRejection(kRole, &counters_, counter, what);
  }

  // ---- the loop (main thread, mutex held except while evaluating) ----

  void UpdateWorkers(std::int64_t now) {
    for (const ShardCoordinator::Change& c : shards_.Update(now)) {
      Log(kRole, c.alive ? "worker_up" : "worker_lost", c.id);
    }
  }

  /// Whether the inputs are too old by their stamps (then the robot is
  /// stopped): received in time, but stamped long ago on this host's clock.
  bool StoppedOnOldStamps(const msgs::PlannerStatus& status) {
    const std::int64_t max_age = config_.planner.max_stamp_age_ns;
    if (max_age <= 0 || config_.simulator.lockstep) return false;
    const std::int64_t now = WallNs();
    // Beliefs before any detection (an estimator publishing at a rate) are
    // judged by arrival only.
    const std::int64_t beliefs_age =
        beliefs_->detection_stamp_ns > 0 ? now - beliefs_->detection_stamp_ns : 0;
    const std::int64_t odom_age = now - odom_->header.stamp_ns;
    if (beliefs_age <= max_age && odom_age <= max_age) return false;
    const bool beliefs_old = beliefs_age > max_age;
    const std::int64_t age_ms = (beliefs_old ? beliefs_age : odom_age) / 1'000'000;
    PublishStop(status,
                std::string(beliefs_old ? "beliefs from detections" : "odometry") + " stamped " +
                    std::to_string(age_ms) + " ms ago (at most " +
                    std::to_string(max_age / 1'000'000) + " ms)",
                msgs::PlannerStatus::kStopped,
                beliefs_old ? "beliefs_old_by_stamp" : "odometry_old_by_stamp");
    return true;
  }

  /// cmd_vel, and with planner.cmd_vel_repeat_ns its copy due then.
  void SendCommand(const msgs::Twist& twist) {
    cmd_vel_->Write(twist);
    if (config_.planner.cmd_vel_repeat_ns > 0) {
      repeat_ = {SteadyNs() + config_.planner.cmd_vel_repeat_ns, twist};
    }
  }

  /// Zero command and a status saying why; logged and counted (stop:<cause>)
  /// when the cause changes (`cause`: the reason without its changing numbers).
  void PublishStop(msgs::PlannerStatus status, const std::string& reason, std::uint8_t state,
                   const std::string& cause) {
    status.state = state;
    status.reason = reason;
    if (!stopped_ || cause != stop_cause_) {
      if (state == msgs::PlannerStatus::kStopped) counters_.Add("stop:" + cause);
      Log(kRole,
          state == msgs::PlannerStatus::kWaiting       ? "waiting"
          : state == msgs::PlannerStatus::kGoalReached ? "goal_reached"
                                                       : "stop",
          reason);
    }
    stopped_ = true;
    stop_cause_ = cause;
    SendCommand(msgs::Twist{});
    status_->Write(status);
  }

  msgs::PlannerStatus BaseStatus() const {
    msgs::PlannerStatus s;
    s.header = {WallNs(), config_.planner.frame_id};
    s.detection_stamp_ns = -1;  // none: not an answer to any detections
    s.iteration = planner_->iteration();
    s.samples = static_cast<std::uint32_t>(config_.scenario.planner.mppi.samples);
    s.missed_periods = missed_periods_;
    for (const WorkerRecord& w : shards_.Workers()) {
      s.workers.push_back({w.id, w.alive, w.shards_assigned, w.shards_returned, w.shards_late});
    }
    s.counters = counters_.Snapshot();
    return s;
  }

  void Step(bool triggered, std::unique_lock<std::mutex>* lock) {
    AdoptMap();
    const std::int64_t now = SteadyNs();
    UpdateWorkers(now);
    msgs::PlannerStatus status = BaseStatus();
    const std::int64_t max_age = config_.planner.max_input_age_ns;
    if (config_.planner.map_from_topic && !map_in_use_) {
      PublishStop(status, "no map: waiting for one on map", msgs::PlannerStatus::kWaiting,
                  "no_map");
      return;
    }
    if (!beliefs_ || !odom_) {  // also the heartbeat the simulator waits for
      const std::string reason = !odom_ ? "waiting for odometry" : "waiting for beliefs";
      PublishStop(status, reason, msgs::PlannerStatus::kWaiting, reason);
      return;
    }
    if (now - beliefs_rx_ns_ > max_age || now - odom_rx_ns_ > max_age) {
      const bool beliefs_stale = now - beliefs_rx_ns_ > max_age;
      const std::int64_t age = now - (beliefs_stale ? beliefs_rx_ns_ : odom_rx_ns_);
      PublishStop(status,
                  std::string(beliefs_stale ? "beliefs" : "odometry") + " stale: last received " +
                      std::to_string(age / 1'000'000) + " ms ago",
                  msgs::PlannerStatus::kStopped,
                  beliefs_stale ? "beliefs_stale" : "odometry_stale");
      return;
    }
    if (StoppedOnOldStamps(status)) return;
    // No new beliefs a period and a half after the last plan (lost or late
    // on the link): plan on the last ones predicted forward, until they are
    // max_input_age old. Not in lockstep, where every plan answers a step.
    const bool late = !triggered && !config_.simulator.lockstep && !stopped_ &&
                      now - last_plan_ns_ >= LateAfterNs();
    if (!triggered && !late) return;
    last_plan_ns_ = now;
    if (config_.simulator.lockstep && odom_->header.stamp_ns != beliefs_->header.stamp_ns) {
      // Lockstep: plan on the odometry of the beliefs' step, which the
      // simulator sent first; wait for it.
      const std::int64_t give_up = SteadyNs() + max_age;
      cv_.wait_for(*lock, std::chrono::nanoseconds(max_age), [&] {
        return odom_->header.stamp_ns == beliefs_->header.stamp_ns || SteadyNs() > give_up;
      });
      if (odom_->header.stamp_ns != beliefs_->header.stamp_ns) {
        counters_.Add("lockstep_odometry_missing");
      }
    }
    status.detection_stamp_ns = beliefs_->detection_stamp_ns;  // what this answers
    if (!goal_) {
      PublishStop(status, "no goal: waiting for goal_pose or plan", msgs::PlannerStatus::kWaiting,
                  "no_goal");
      return;
    }
    const Eigen::Vector3d robot(odom_->pose.x, odom_->pose.y, odom_->pose.yaw);
    const GoalState before = goal_state_;
    goal_state_ = goal_checker_.Update(config_.scenario.planner.robot.kind, robot, *goal_,
                                       config_.scenario.planner.cost, Agents(*beliefs_));
    if (goal_state_ == GoalState::kGivingWay && before == GoalState::kReached) {
      planner_->Reset();  // from rest: the warm start is stale
      const std::uint64_t n = counters_.Add("gave_way_at_goal");
      if (IsPowerOfTen(n)) {
        Log(kRole, "giving_way",
            "at the goal, a person is coming into the robot: planning again (" +
                std::to_string(n) + " times so far)");
      }
    }
    if (goal_state_ == GoalState::kReached) {
      char reason[160];
      std::snprintf(reason, sizeof reason, "goal (%.3f, %.3f) reached: robot at (%.3f, %.3f)",
                    goal_->position.x(), goal_->position.y(), robot.x(), robot.y());
      PublishStop(status, reason, msgs::PlannerStatus::kGoalReached, "goal_reached");
      return;
    }
    if (goal_state_ == GoalState::kTurning) {
      const RobotParams& robot_params = config_.scenario.planner.robot;
      const Eigen::Vector2d u = goal_checker_.TurnCommand(robot_params, robot, *goal_);
      PublishPlan(robot, u.replicate(1, config_.scenario.planner.mppi.horizon),
                  planner_->iteration(), 0.0, 0.0, beliefs_->detection_stamp_ns,
                  odom_->header.stamp_ns);
      status.state = msgs::PlannerStatus::kPlanning;
      status.reason = "turning to the goal heading";
      if (stopped_) Log(kRole, "planning", "turning to the goal heading");
      stopped_ = false;
      status_->Write(status);
      return;
    }
    if (own_path_pending_) PlanOwnPath(robot.head<2>());
    planner_->SetPath(path_follower_.Update(robot.head<2>()));
    Plan(status, late, lock);
  }

  /// The planner's view of a beliefs message.
  static std::vector<AgentBelief> Agents(const msgs::AgentBeliefs& beliefs) {
    std::vector<AgentBelief> agents;
    agents.reserve(beliefs.agents.size());
    for (const msgs::AgentBeliefMsg& b : beliefs.agents) {
      agents.push_back({b.position, b.covariance, b.velocity});
    }
    return agents;
  }

  /// Beliefs are late this long after the last plan: 1.5 periods.
  std::int64_t LateAfterNs() const { return period_ns_ + period_ns_ / 2; }

  /// One MPPI iteration on the newest beliefs and odometry, or with
  /// `predicted` on both carried forward to now: people at their belief's
  /// velocity with the const-velocity variance growth (PredictedBelief),
  /// the robot at its odometry's twist. The shards' requests carry the
  /// same predicted beliefs, so the workers' costs stay the planner's.
  void Plan(msgs::PlannerStatus status, bool predicted, std::unique_lock<std::mutex>* lock) {
    const std::int64_t t0 = SteadyNs();
    const MppiParams& mppi = config_.scenario.planner.mppi;
    msgs::AgentBeliefs beliefs = *beliefs_;
    Eigen::Vector3d robot(odom_->pose.x, odom_->pose.y, odom_->pose.yaw);
    if (predicted) {
      const double belief_age = (t0 - beliefs_rx_ns_) * 1e-9;
      for (msgs::AgentBeliefMsg& b : beliefs.agents) {
        const AgentBelief p = PredictedBelief({b.position, b.covariance, b.velocity}, belief_age,
                                              mppi.dt, config_.scenario.planner.prediction);
        b.position = p.mean;
        b.covariance = p.cov;
      }
      robot = ExtrapolatedPose(*odom_, (t0 - odom_rx_ns_) * 1e-9);
      const std::uint64_t n = counters_.Add("plans_on_predicted_beliefs");
      if (IsPowerOfTen(n)) {
        Log(kRole, "predicted_beliefs",
            "no new beliefs for " + std::to_string((t0 - beliefs_rx_ns_) / 1'000'000) +
                " ms: planned on the last ones predicted forward (" + std::to_string(n) +
                " times so far)");
      }
    }
    const std::int64_t odom_stamp = odom_->header.stamp_ns;
    const std::vector<AgentBelief> agents = Agents(beliefs);
    status.detection_stamp_ns = beliefs.detection_stamp_ns;
    PlanResult result;
    if (!planner_->Begin(robot, agents, &result)) {
      counters_.Add(std::string("rejected_") + PlanStatusName(result.status));
      status.iteration = result.iteration;
      PublishStop(status, result.message, msgs::PlannerStatus::kStopped,
                  PlanStatusName(result.status));
      return;
    }

    // Shards: one per live worker, plus the planner's own share.
    const std::vector<ShardAssignment> assigned =
        shards_.Assign(result.iteration, mppi.samples, SteadyNs());
    const int local_begin = shards_.local_begin();
    if (!assigned.empty()) {
      msgs::RolloutRequest request;
      for (const ShardAssignment& a : assigned) {
        request.shards.push_back({a.worker_id, static_cast<std::uint32_t>(a.begin),
                                  static_cast<std::uint32_t>(a.end)});
      }
      const RolloutInput& in = planner_->input();
      request.header = {WallNs(), config_.planner.frame_id};
      request.iteration = in.iteration;
      request.seed = in.seed;
      request.params_hash = config_.params_hash;
      request.deadline_ns = WallNs() + config_.planner.shard_deadline_ns;
      request.samples = static_cast<std::uint32_t>(mppi.samples);
      request.robot_state = in.robot;
      request.goal = in.goal;
      request.path = in.path;
      request.obstruction_scale = in.obstruction_scale;
      request.nominal = in.nominal;
      request.agents = beliefs.agents;
      request_->Write(request);
    }

    lock->unlock();  // costs arrive meanwhile
    if (local_begin < mppi.samples) {
      const std::int64_t l0 = SteadyNs();
      planner_->EvaluateLocal(local_begin, mppi.samples, &result);
      const double per_sample = static_cast<double>(SteadyNs() - l0) / (mppi.samples - local_begin);
      local_ms_per_sample_.push_back(per_sample * 1e-6);
      local_ns_per_sample_ =
          local_ns_per_sample_ > 0.0
              ? (1.0 - kAverageWeight) * local_ns_per_sample_ + kAverageWeight * per_sample
              : per_sample;
    }
    lock->lock();
    int remote = 0;
    if (shards_.pending()) {
      cv_.wait_for(*lock,
                   std::chrono::nanoseconds(
                       std::max<std::int64_t>(shards_.deadline_ns() - SteadyNs(), 0)),
                   [&] { return shards_.all_returned(); });
      // Past the deadline, a missing shard is waited for while its worker
      // usually answers before this process could evaluate it
      // (ShardCoordinator::WaitUntil); otherwise it is evaluated here. One
      // that arrives meanwhile is used as it is (the same bits).
      for (const auto& [b, shard] : shards_.shards()) {
        const std::optional<std::int64_t> until =
            shards_.WaitUntil(b, local_ns_per_sample_, SteadyNs());
        if (until) {
          cv_.wait_for(*lock,
                       std::chrono::nanoseconds(std::max<std::int64_t>(*until - SteadyNs(), 0)),
                       [&, begin = b] { return shards_.done(begin); });
        }
        if (shards_.Close(b)) {
          remote += shard.end - b;
          continue;
        }
        counters_.Add("shards_evaluated_locally");
        Log(kRole, "shard_late",
            shard.worker_id + " [" + std::to_string(b) + ", " + std::to_string(shard.end) +
                ") evaluated locally");
        lock->unlock();
        planner_->EvaluateLocal(b, shard.end, &result);
        lock->lock();
      }
      remote -= VerifyShards(&result, lock);
      shards_.Finish();
    }
    planner_->Finish(&result);
    if (result.status != PlanStatus::kOk) {
      counters_.Add(std::string("rejected_") + PlanStatusName(result.status));
      PublishStop(status, result.message, msgs::PlannerStatus::kStopped,
                  PlanStatusName(result.status));
      return;
    }
    if (stopped_) Log(kRole, "planning", "resumed");
    stopped_ = false;
    const msgs::PlanMsg& plan =
        PublishPlan(robot, result.plan, result.iteration, result.min_cost, result.effective_samples,
                    beliefs.detection_stamp_ns, odom_stamp);

    const std::int64_t elapsed = SteadyNs() - t0;
    iteration_ms_.push_back(elapsed * 1e-6);
    if (elapsed > static_cast<std::int64_t>(mppi.dt * 1e9)) ++missed_periods_;
    status = BaseStatus();
    status.state = msgs::PlannerStatus::kPlanning;
    status.iteration = result.iteration;
    status.detection_stamp_ns = beliefs.detection_stamp_ns;
    status.iteration_ns = elapsed;
    status.samples_remote = static_cast<std::uint32_t>(remote);
    status.samples_local = static_cast<std::uint32_t>(mppi.samples - remote);
    status_->Write(status);

    // After the command and the status, so it delays neither; timed.
    if (sample_markers_ && result.iteration % sample_flags_.every == 0) {
      const std::int64_t m0 = SteadyNs();
      sample_markers_->Write(SampleMarkers({odom_stamp, config_.planner.frame_id},
                                           config_.scenario.planner.robot.kind, mppi.dt,
                                           planner_->input().robot, planner_->samples(),
                                           planner_->costs(), plan.states, sample_options_));
      sample_marker_ms_.push_back((SteadyNs() - m0) * 1e-6);
    }
  }

  /// cmd_vel (the first control, bounded), sigmaplan/plan and local_plan
  /// for the control sequence `controls` from `robot`; returns the plan.
  const msgs::PlanMsg& PublishPlan(const Eigen::Vector3d& robot, const Eigen::Matrix2Xd& controls,
                                   std::uint32_t iteration, double min_cost,
                                   double effective_samples, std::int64_t detection_stamp_ns,
                                   std::int64_t odom_stamp_ns) {
    const RobotParams& robot_params = config_.scenario.planner.robot;
    const MppiParams& mppi = config_.scenario.planner.mppi;
    const Eigen::Vector2d u = ClipControl(robot_params, controls.col(0));
    SendCommand(CommandTwist(robot_params.kind, u, robot.z()));
    msgs::PlanMsg& plan = last_plan_;
    plan.header = {WallNs(), config_.planner.frame_id};
    plan.iteration = iteration;
    plan.detection_stamp_ns = detection_stamp_ns;
    plan.dt = mppi.dt;
    plan.robot_state = robot;
    plan.controls = controls;
    plan.controls.col(0) = u;
    plan.states.resize(3, mppi.horizon + 1);
    plan.states.col(0) = robot;
    msgs::Path path;
    // On the clock of the odometry the plan starts from (the simulator's or
    // the robot's: what RViz and tf2 look the frame up at).
    path.header = {odom_stamp_ns, config_.planner.frame_id};
    for (int k = 0; k < mppi.horizon; ++k) {
      plan.states.col(k + 1) = RobotStep(robot_params.kind, plan.states.col(k),
                                         ClipControl(robot_params, plan.controls.col(k)), mppi.dt);
    }
    for (int k = 0; k <= mppi.horizon; ++k) {
      path.poses.push_back(
          {path.header, {plan.states(0, k), plan.states(1, k), plan.states(2, k)}});
    }
    plan.min_cost = min_cost;
    plan.effective_samples = effective_samples;
    plan_->Write(plan);
    local_plan_->Write(path);
    return plan;
  }

  /// cmd_vel in the robot's frame (REP 103, as Nav2's controllers send it):
  /// unicycle u = (v, omega) as linear.x and angular.z; single integrator
  /// u = planning-frame velocity, rotated into the body frame by -yaw.
  static msgs::Twist CommandTwist(RobotKind kind, const Eigen::Vector2d& u, double yaw) {
    msgs::Twist cmd;
    if (kind == RobotKind::kUnicycle) {
      cmd.linear = {u.x(), 0.0, 0.0};
      cmd.angular = {0.0, 0.0, u.y()};
    } else {
      const double c = std::cos(yaw), s = std::sin(yaw);
      cmd.linear = {c * u.x() + s * u.y(), -s * u.x() + c * u.y(), 0.0};
    }
    return cmd;
  }

  static std::string Percentiles(const RecentValues& recent, double scale = 1.0) {
    if (recent.empty()) return "n/a";
    const std::vector<double>& v = recent.values();
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3f/%.3f", Percentile(v, 0.5) * scale,
                  Percentile(v, 0.99) * scale);
    return buf;
  }

  /// At exit: where an iteration's time went (p50/p99). transport = a
  /// shard's round trip minus the worker's compute time; compare with the
  /// in-process evaluation of the same number of samples.
  void LogTimings() {
    Log(kRole, "timings",
        "iterations=" + std::to_string(iteration_ms_.count()) + " iteration_ms=" +
            Percentiles(iteration_ms_) + " shard_round_trip_ms=" + Percentiles(round_trip_ms_) +
            " transport_ms=" + Percentiles(transport_ms_) +
            " worker_us_per_sample=" + Percentiles(worker_ms_per_sample_, 1e3) +
            " local_us_per_sample=" + Percentiles(local_ms_per_sample_, 1e3) +
            " sample_markers=" + std::to_string(sample_marker_ms_.count()) + " sample_markers_ms=" +
            Percentiles(sample_marker_ms_) + " missed_periods=" + std::to_string(missed_periods_));
  }

  /// A sample's cost is the same bits wherever it is evaluated (the same
  /// input, the same counter RNG), so the planner checks its workers. Of
  /// every shard a worker returned, it evaluates again here the sample the
  /// worker gave the lowest cost (a worker that promotes a sample to steer
  /// the plan must give it a low cost: caught at once) and a random run of
  /// verify_samples samples (any other lie, with a probability of
  /// verify_samples over the shard's size each period). Where any differs,
  /// the whole shard is evaluated here and that worker gets no shards for
  /// worker_backoff. Returns the samples taken back.
  int VerifyShards(PlanResult* result, std::unique_lock<std::mutex>* lock) {
    const int verify = config_.planner.verify_samples;
    int taken_back = 0;
    if (verify == 0) return 0;
    const std::vector<double>& costs = planner_->costs();
    // The first sample of [first, first + n) whose cost here differs from
    // the worker's (sample -1: none) and what the worker sent for it.
    struct Difference {
      int sample{-1};
      double claimed{0.0};
    };
    auto check = [&](int first, int n) {
      claimed_.assign(costs.begin() + first, costs.begin() + first + n);
      lock->unlock();
      planner_->EvaluateLocal(first, first + n, result);
      lock->lock();
      for (int i = 0; i < n; ++i) {
        if (!SameBits(claimed_[i], costs[first + i])) return Difference{first + i, claimed_[i]};
      }
      return Difference{};
    };
    for (const auto& [begin, shard] : shards_.shards()) {
      if (!shard.done) continue;
      const int end = shard.end;
      int lowest = begin;
      for (int m = begin + 1; m < end; ++m) {
        if (costs[m] < costs[lowest] || std::isnan(costs[lowest])) lowest = m;
      }
      const int n = std::min(verify, end - begin);
      Difference d = check(lowest, 1);
      if (d.sample < 0)
        d = check(std::uniform_int_distribution<int>(begin, end - n)(verify_rng_), n);
      if (d.sample < 0) {
        counters_.Add("samples_verified", static_cast<std::uint64_t>(1 + n));
        continue;
      }
      shards_.Exclude(shard.worker_id, SteadyNs());
      Reject("rejected_worker_costs",
             shard.worker_id + " sent " + std::to_string(d.claimed) + " for sample " +
                 std::to_string(d.sample) + ", evaluated here " + std::to_string(costs[d.sample]) +
                 ": its shard evaluated here, no shards for " +
                 std::to_string(config_.planner.worker_backoff_ns / 1'000'000) + " ms");
      lock->unlock();
      planner_->EvaluateLocal(begin, end, result);
      lock->lock();
      taken_back += end - begin;
    }
    return taken_back;
  }

  PipelineConfig config_;
  SampleMarkerFlags sample_flags_;
  SampleMarkerOptions sample_options_;
  /// The scenario and parameter hash as loaded: what a map from `map` is
  /// built on (by the map thread; config_ follows the map in use).
  const Scenario base_scenario_;
  const std::uint64_t base_params_hash_;
  std::unique_ptr<MppiPlanner> planner_;  ///< replaced when a map is taken
  GoalChecker goal_checker_;
  PathFollower path_follower_;
  bool own_path_pending_{false};  ///< path_following: make our path at the next period
  /// path_following: the global planner's path followed (none: our own).
  std::optional<std::vector<Eigen::Vector2d>> global_path_;
  ParticipantId own_prefix_{};    ///< our participant's GUID prefix
  std::uint64_t verify_seed_;
  std::mt19937_64 verify_rng_;   ///< which samples of a shard are checked
  std::vector<double> claimed_;  ///< a worker's costs under check
  std::optional<Goal> goal_;     ///< none: idle (WAITING)
  GoalState goal_state_{GoalState::kApproaching};
  msgs::PlanMsg last_plan_;  ///< storage of the last plan published
  Counters counters_;        // before the participant: its QoS events count here until it goes
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Writer<msgs::Twist>> cmd_vel_;
  std::unique_ptr<transport::Writer<msgs::PlanMsg>> plan_;
  std::unique_ptr<transport::Writer<msgs::Path>> local_plan_;
  std::unique_ptr<transport::Writer<msgs::Path>> global_plan_;  ///< path_following: our own path
  std::unique_ptr<transport::Writer<msgs::PlannerStatus>> status_;
  std::unique_ptr<transport::Writer<msgs::RolloutRequest>> request_;
  std::unique_ptr<transport::Writer<msgs::MarkerArray>> sample_markers_;  ///< null: off
  std::vector<std::unique_ptr<transport::Reader>> readers_;
  std::unique_ptr<transport::Reader> cmd_vel_watch_reader_;  ///< only counts writers
  std::optional<WriterWatch> cmd_vel_watch_;
  std::int64_t next_watch_ns_{0};

  std::mutex mutex_;
  std::condition_variable cv_;
  bool map_in_use_{false};  ///< a map from `map` is in use (new, or the scenario's again)
  // The map thread's: the newest map accepted (none: the scenario has none),
  // the one it is to build and the one it built; the one in use (the
  // scenario's or the last taken) and whether it came on `map` too.
  std::mutex map_mutex_;
  std::condition_variable map_cv_;
  std::optional<msgs::OccupancyGrid> map_newest_, map_pending_, map_current_;
  bool map_confirmed_{false};
  std::optional<BuiltMap> map_built_;
  bool map_stop_{false};
  std::thread map_thread_;  ///< BuildMaps; joined by the destructor
  std::optional<msgs::AgentBeliefs> beliefs_;
  StampGuard belief_stamps_{config_.planner.max_future_stamp_ns,
                            config_.planner.stamp_resync_after};
  std::optional<msgs::Odometry> odom_;  ///< in the planning frame
  TfBuffer tf_;
  std::int64_t beliefs_rx_ns_{0};
  std::int64_t odom_rx_ns_{0};
  std::int64_t last_plan_ns_{0};  ///< steady clock: the last answer's (plan or turn) start
  /// The last cmd_vel, to be sent again at this steady time (cmd_vel_repeat).
  std::optional<std::pair<std::int64_t, msgs::Twist>> repeat_;
  bool new_beliefs_{false};
  ShardCoordinator shards_{{config_.planner.worker_timeout_ns, config_.planner.shard_deadline_ns,
                            config_.planner.worker_backoff_ns, config_.planner.evaluate_locally,
                            config_.params_hash, BatchRolloutEvaluator::kLanes}};
  bool stopped_{true};
  std::string stop_cause_;
  const std::int64_t period_ns_{
      static_cast<std::int64_t>(std::llround(config_.scenario.planner.mppi.dt * 1e9))};
  std::uint64_t missed_periods_{0};
  static constexpr double kAverageWeight = 0.2;  ///< of the newest value in moving averages
  double local_ns_per_sample_{0.0};  ///< moving average, local evaluation
  // Timings of the last RecentValues::kCapacity events (percentiles at exit).
  RecentValues iteration_ms_, round_trip_ms_, transport_ms_;
  RecentValues worker_ms_per_sample_, local_ms_per_sample_;
  RecentValues sample_marker_ms_;  ///< building and writing one array
};

}  // namespace
}  // namespace sigmaplan::nodes

int main(int argc, char** argv) {
  using namespace sigmaplan::nodes;
  NodeArgs args = ParseNodeArgs(
      argc, argv, "planner",
      "The MPPI coordinator: AgentBeliefs, odom, goal_pose and an optional global plan in; "
      "rollout shards to live predictor workers with a deadline, the rest evaluated here; "
      "cmd_vel, sigmaplan/plan, local_plan, sigmaplan/planner_status and "
      "sigmaplan/sample_markers (RViz: sampled trajectories coloured by cost) out.",
      {{"sample-markers", "N", "sampled trajectories drawn on sigmaplan/sample_markers (0: off)",
        "30", false},
       {"sample-markers-every", "K", "publish sigmaplan/sample_markers every K iterations", "5",
        false}},
      " --sample-markers 30 --sample-markers-every 5");
  SampleMarkerFlags sample_markers;
  try {
    namespace tools = sigmaplan::tools;
    sample_markers.count = static_cast<int>(
        tools::ParseInt(args.flags.Get("sample-markers", "30"), "--sample-markers", 0, 10000));
    sample_markers.every = static_cast<int>(tools::ParseInt(
        args.flags.Get("sample-markers-every", "5"), "--sample-markers-every", 1, 1000000));
  } catch (const std::exception& e) {
    std::cerr << "sigmaplan-planner: " << e.what() << " (see --help)" << std::endl;
    return sigmaplan::tools::kExitUsage;
  }
  return RunRole("planner", [&] {
    PlannerNode(args.config, sample_markers).Run();
    return 0;
  });
}
