// sigmaplan-sim: the case-1 world as a process. cmd_vel in; odom, noisy
// sigmaplan/detections, ground truth and clock out. Lockstep (each step
// waits for the planner's answer: deterministic) or real time at 1/dt.
// Prints the run's summary (goal, distances, collisions, control rate,
// detection -> cmd_vel latency, share of samples evaluated by workers).
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "services/nodes/map_topic.h"
#include "services/nodes/node.h"
#include "services/nodes/tf_buffer.h"
#include "services/tools/cli.h"
#include "services/tools/output.h"
#include "services/tools/report.h"
#include "simulator/episode.h"
#include "simulator/world.h"

namespace sigmaplan::nodes {
namespace {

constexpr const char* kRole = "sim";
constexpr const char* kBaseLink = "base_link";

class SimNode {
 public:
  SimNode(const PipelineConfig& config, std::string out_dir)
      : config_(config),
        world_(config.scenario, config.simulator.seed),
        participant_(MakeParticipant(config, kRole, &counters_)),
        out_dir_(std::move(out_dir)) {
    const auto& q = transport::kRos2Default;
    odom_ = participant_->CreateWriter<msgs::Odometry>(participant_->Topic(topics::kOdom), q);
    detections_ = participant_->CreateWriter<msgs::AgentDetections>(
        participant_->Topic(topics::kDetections), q);
    truth_ =
        participant_->CreateWriter<msgs::AgentStates>(participant_->Topic(topics::kGroundTruth), q);
    clock_ = participant_->CreateWriter<msgs::Clock>(participant_->Topic(topics::kClock), q);
    tf_ = participant_->CreateWriter<msgs::TfMessage>(participant_->Topic(topics::kTf), kTfQos);
    if (HasOdomFrame()) {
      // The localiser's map -> odom, constant here: the simulated odometry
      // does not drift.
      tf_static_ = participant_->CreateWriter<msgs::TfMessage>(
          participant_->Topic(topics::kTfStatic), kTfStaticWriterQos);
      const Eigen::Vector3d& o = config_.simulator.odom_offset;
      tf_static_->Write(msgs::TfMessage{{{{WallNs(), config_.simulator.frame_id},
                                          config_.simulator.odom_frame,
                                          {o.x(), o.y(), o.z()}}}});
    }
    if (config_.scenario.grid) {
      // The world's map as the planner sees it (the walls drawn in), once:
      // transient local, so a planner, worker or RViz started later gets it.
      map_ = participant_->CreateWriter<msgs::OccupancyGrid>(participant_->Topic(topics::kMap),
                                                             kMapQos);
      const std::int64_t now = WallNs();
      const msgs::OccupancyGrid map =
          MapMessage(*config_.scenario.grid, {now, config_.simulator.frame_id}, now);
      map_->Write(map);
      Log(kRole, "map", "published on map: " + DescribeMap(map));
    }
    auto error = [this](const char* topic) { return MalformedCounter(kRole, &counters_, topic); };
    // Best effort, as a robot driver's: the newest command is all that
    // matters, and a reliable reader holds every later command back while a
    // lost one is sent again (over a lossy link, for hundreds of ms). It
    // matches reliable writers too.
    readers_.push_back(participant_->CreateReader<msgs::Twist>(
        participant_->Topic(topics::kCmdVel), transport::kSensorData,
        [this](const msgs::Twist& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!m.linear.allFinite() || !m.angular.allFinite()) {
            CountRejection(kRole, &counters_, "rejected_cmd_vel_non_finite",
                           "cmd_vel is not finite");
            return;
          }
          cmd_ = m;
          cmd_rx_ns_ = SteadyNs();
          cmd_log_.push_back({WallNs(), m});
          if (cmd_log_.size() > 256) cmd_log_.pop_front();
          ++cmd_count_;
          cv_.notify_all();
        },
        error(topics::kCmdVel)));
    readers_.push_back(participant_->CreateReader<msgs::PlanMsg>(
        participant_->Topic(topics::kPlan), q,
        [this](const msgs::PlanMsg& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          plans_.push_back(m);
          if (plans_.size() > 64) plans_.pop_front();
          cv_.notify_all();
        },
        error(topics::kPlan)));
    // In real time only the newest status matters (best effort, as cmd_vel);
    // in lockstep every status answers a step: reliable.
    readers_.push_back(participant_->CreateReader<msgs::PlannerStatus>(
        participant_->Topic(topics::kPlannerStatus),
        config_.simulator.lockstep ? q : transport::kSensorData,
        [this](const msgs::PlannerStatus& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          status_ = m;
          answered_stamp_ = m.detection_stamp_ns;
          if (m.state == msgs::PlannerStatus::kPlanning) {
            if (!first_planning_) first_planning_ = {SteadyNs(), m.iteration};
            last_planning_ = {SteadyNs(), m.iteration};
            samples_total_ += m.samples;
            samples_remote_ += m.samples_remote;
            missed_periods_ = m.missed_periods;
          }
          cv_.notify_all();
        },
        error(topics::kPlannerStatus)));
    // One planner drives the robot (readers_[0] reads cmd_vel); our own
    // odometry writer matches the watch: one writer each.
    odom_watch_reader_ = participant_->CreateReader<msgs::Odometry>(
        participant_->Topic(topics::kOdom), q, [](const msgs::Odometry&) {}, error(topics::kOdom));
    watches_.emplace_back(readers_[0].get(), topics::kCmdVel, 1);
    watches_.emplace_back(odom_watch_reader_.get(), topics::kOdom, 1);
  }

  // Readers first: their callbacks use the members declared after them.
  ~SimNode() {
    readers_.clear();
    odom_watch_reader_.reset();
  }

  int Run() {
    const Scenario& s = config_.scenario;
    const int steps = config_.simulator.steps > 0 ? config_.simulator.steps : s.episode_steps;
    const bool lockstep = config_.simulator.lockstep;
    Log(kRole, "started",
        std::string(lockstep ? "lockstep" : "real time") + " steps=" + std::to_string(steps) +
            " seed=" + std::to_string(config_.simulator.seed) +
            " domain=" + std::to_string(config_.transport.domain_id));
    if (!WaitForPipeline()) return 1;
    EpisodeResult result = StartEpisode(s);
    const std::int64_t period = static_cast<std::int64_t>(std::llround(s.dt * 1e9));
    const std::int64_t start = SteadyNs();
    int fresh_commands = 0;
    for (int k = 0; k < steps && !g_stop.load(); ++k) {
      const std::int64_t stamp = lockstep ? world_.stamp_ns() : WallNs();
      const std::uint64_t cmds_before = CommandCount();
      Publish(stamp);
      Eigen::Vector2d u = Eigen::Vector2d::Zero();
      if (lockstep) {
        if (!WaitForAnswer(stamp, &u)) {
          counters_.Add("lockstep_timeouts");
          Log(kRole, "lockstep_timeout", "step " + std::to_string(k) + ": zero command");
        }
      } else {
        const std::int64_t next = start + (k + 1) * period;
        std::this_thread::sleep_for(std::chrono::nanoseconds(next - SteadyNs()));
        std::lock_guard<std::mutex> lock(mutex_);
        // Zero-order hold of the latest command; like a robot driver, stop
        // when none came for kCommandTimeoutNs.
        if (SteadyNs() - cmd_rx_ns_ <= kCommandTimeoutNs) {
          u = Command(cmd_);
        } else if (k > 0) {
          counters_.Add("cmd_vel_timeouts");
        }
      }
      fresh_commands += CommandCount() > cmds_before;
      CountStoppedStep(s.dt);
      if (k % 20 == 0) {
        for (WriterWatch& w : watches_) w.Check(kRole, &counters_);
      }
      MatchLatencies();
      const Eigen::Vector2d applied = world_.Step(u);
      applied_ = applied;
      RecordStep(world_, applied, 0.0, std::nan(""), &result);
    }
    const double wall_s = (SteadyNs() - start) * 1e-9;
    PrintSummary(result, wall_s, fresh_commands);
    if (!out_dir_.empty()) WriteOutputs(result);
    return 0;
  }

 private:
  bool Unicycle() const { return config_.scenario.planner.robot.kind == RobotKind::kUnicycle; }

  /// The control a cmd_vel asks for, as World::Step takes it. cmd_vel is in
  /// the robot's frame (REP 103): unicycle (linear.x, angular.z); single
  /// integrator (linear.x, linear.y) rotated into the world by the robot's
  /// yaw. Main thread only (reads the world).
  Eigen::Vector2d Command(const msgs::Twist& m) const {
    if (Unicycle()) return {m.linear.x(), m.angular.z()};
    const double yaw = world_.robot().z();
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {c * m.linear.x() - s * m.linear.y(), s * m.linear.x() + c * m.linear.y()};
  }

  /// Whether a cmd_vel is the plan's first control `u`: bit-equal at yaw 0;
  /// else equal but for the rounding of the two rotations.
  bool IsCommand(const msgs::Twist& m, const Eigen::Vector2d& u) const {
    const Eigen::Vector2d v = Command(m);
    return v == u ||
           (v - u).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + u.lpNorm<Eigen::Infinity>());
  }

  /// The odometry twist, in child_frame_id (base_link): the control applied
  /// in the last step.
  msgs::Twist BodyTwist() const {
    msgs::Twist t;
    if (Unicycle()) {
      t.linear = {applied_.x(), 0.0, 0.0};
      t.angular = {0.0, 0.0, applied_.y()};
      return t;
    }
    const double yaw = world_.robot().z();
    const double c = std::cos(yaw), s = std::sin(yaw);
    t.linear = {c * applied_.x() + s * applied_.y(), -s * applied_.x() + c * applied_.y(), 0.0};
    return t;
  }

  std::uint64_t CommandCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cmd_count_;
  }

  /// Until the planner reports (it sends a status while it waits for input)
  /// and the estimator and planner read what we write.
  bool WaitForPipeline() {
    const std::int64_t give_up = SteadyNs() + 30'000'000'000;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!g_stop.load()) {
      if (status_ && detections_->matched() > 0 && odom_->matched() > 0) break;
      if (SteadyNs() > give_up) {
        Log(kRole, "fatal",
            "no planner and estimator after 30 s (domain " +
                std::to_string(config_.transport.domain_id) + ")");
        return false;
      }
      cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
    lock.unlock();
    // Beliefs (estimator -> planner) match on their own: give it a moment.
    // Across vendors that can take over 0.5 s (a lockstep test lost its
    // first beliefs 1 time in 4 with Cyclone DDS to Fast DDS), and in
    // lockstep a lost step costs a 2 s timeout: 1.5 s there.
    const int settle_ms = config_.simulator.lockstep ? 1500 : 500;
    std::this_thread::sleep_for(std::chrono::milliseconds(settle_ms));
    Log(kRole, "pipeline_ready");
    return !g_stop.load();
  }

  /// Odometry in a frame of its own (REP 105), not the world frame.
  bool HasOdomFrame() const { return config_.simulator.odom_frame != config_.simulator.frame_id; }

  void Publish(std::int64_t stamp) {
    const std::string& frame = config_.simulator.frame_id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sent_.push_back({stamp, WallNs()});
      if (sent_.size() > 256) sent_.pop_front();
    }
    clock_->Write(msgs::Clock{stamp});  // the clock every stamp is on
    // REP 105: odometry (and odom -> base_link) in the odom frame, whose
    // origin lies at odom_offset in the world frame.
    const Transform2 in_world{world_.robot().x(), world_.robot().y(), world_.robot().z()};
    msgs::Odometry odom;
    odom.header = {stamp, HasOdomFrame() ? config_.simulator.odom_frame : frame};
    odom.child_frame_id = kBaseLink;
    odom.pose = HasOdomFrame() ? Compose(odom_from_world_, in_world) : in_world;
    odom.twist = BodyTwist();
    odom_->Write(odom);
    tf_->Write(msgs::TfMessage{{{odom.header, kBaseLink, odom.pose}}});
    msgs::AgentStates truth;
    truth.header = {stamp, frame};
    const TruthAgents& agents = world_.agents();
    for (size_t a = 0; a < agents.position.size(); ++a) {
      if (!agents.present[a]) continue;  // not entered yet
      truth.agents.push_back(
          {static_cast<std::uint32_t>(a), agents.position[a], agents.velocity[a]});
    }
    truth_->Write(truth);
    msgs::AgentDetections det;
    det.header = {stamp, frame};
    for (const Detection& d : world_.Detections()) {
      det.detections.push_back({d.id, d.position, d.has_covariance, d.covariance});
    }
    detections_->Write(det);
  }

  /// Lockstep: the planner's answer to the step stamped `stamp`.
  bool WaitForAnswer(std::int64_t stamp, Eigen::Vector2d* u) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto timeout = std::chrono::nanoseconds(config_.simulator.lockstep_timeout_ns);
    if (!cv_.wait_for(lock, timeout, [&] { return answered_stamp_ == stamp || g_stop.load(); }) ||
        g_stop.load()) {
      return false;
    }
    if (status_->state != msgs::PlannerStatus::kPlanning) {
      *u = Eigen::Vector2d::Zero();  // the planner stopped the robot
      return true;
    }
    // The command of the plan of this step, once its cmd_vel is here too.
    auto find = [&](Eigen::Vector2d* out) {
      for (const msgs::PlanMsg& p : plans_) {
        if (p.detection_stamp_ns != stamp) continue;
        const Eigen::Vector2d c = p.controls.col(0);
        for (const auto& [at, v] : cmd_log_) {
          if (IsCommand(v, c)) {
            *out = c;
            return true;
          }
        }
      }
      return false;
    };
    return cv_.wait_for(lock, timeout, [&] { return find(u) || g_stop.load(); }) && !g_stop.load();
  }

  /// Steps during which the planner said it had stopped the robot (not at
  /// its goal, not waiting): how many, and the longest run of them.
  void CountStoppedStep(double dt) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_ && status_->state == msgs::PlannerStatus::kStopped) {
      ++stopped_steps_;
      stopped_run_s_ += dt;
      longest_stop_s_ = std::max(longest_stop_s_, stopped_run_s_);
    } else {
      stopped_run_s_ = 0.0;
    }
  }

  /// Detection -> cmd_vel latency: a plan names the detections it used and
  /// its first control is the cmd_vel it sent; pair each plan with the
  /// arrival of that cmd_vel's first copy (bit-equal values). The first
  /// plan on a batch of detections answers it; later ones on the same batch
  /// (a planner going on with beliefs predicted forward while new ones are
  /// late) answer no new detections and are not counted. A plan whose
  /// command never arrived counts as lost.
  void MatchLatencies() {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!plans_.empty()) {
      const msgs::PlanMsg& p = plans_.front();
      const Eigen::Vector2d c = p.controls.col(0);
      std::optional<std::int64_t> sent;
      for (const auto& [stamp, at] : sent_) {
        if (stamp == p.detection_stamp_ns) sent = at;
      }
      std::optional<std::int64_t> arrived;  // its first copy after the detections
      for (const auto& [at, v] : cmd_log_) {
        if ((!sent || at >= *sent) && IsCommand(v, c)) {
          arrived = at;
          break;
        }
      }
      if (!arrived && WallNs() - p.header.stamp_ns < 200'000'000) break;  // not here yet
      if (sent) {
        latency_ms_of_.emplace(p.detection_stamp_ns,
                               arrived ? (*arrived - *sent) * 1e-6 : std::nan(""));
      }
      plans_.pop_front();
    }
  }

  void PrintSummary(const EpisodeResult& r, double wall_s, int fresh_commands) {
    const EpisodeSummary& s = r.summary;
    const int steps = static_cast<int>(r.steps.size());
    char line[256];
    std::printf("pipeline:              %s, %d steps (%.2f s at dt %.3f s), seed %llu\n",
                config_.simulator.lockstep ? "lockstep" : "real time", steps,
                steps * config_.scenario.dt, config_.scenario.dt,
                static_cast<unsigned long long>(config_.simulator.seed));
    if (s.goal_reached) {
      std::printf("goal reached:          yes, at %.2f s\n", s.time_to_goal);
    } else {
      const Eigen::Vector2d p = world_.robot().head<2>();
      std::printf("goal reached:          no, %.3f m left\n", (p - r.goal).norm());
    }
    std::printf("min distance to people:    %.3f m (centre to centre)\n", s.min_agent_distance);
    std::printf("min distance to obstacles: %.3f m (to the boundary)\n", s.min_obstacle_distance);
    std::printf(
        "collisions:            %d steps with a person closer than %.2f m, %d inside an obstacle\n",
        s.agent_steps_below[1], kViolationThresholds[1], s.obstacle_steps_below[0]);
    std::printf("control rate:          %.1f Hz (%d of %d steps had a new cmd_vel; %.1f s wall)\n",
                fresh_commands / std::max(wall_s, 1e-9), fresh_commands, steps, wall_s);
    const std::vector<double> latencies = Latencies();
    if (!latencies.empty()) {
      std::snprintf(line, sizeof line,
                    "%.2f / %.2f ms (%zu plans; %zu more whose command was lost)",
                    Percentile(latencies, 0.5), Percentile(latencies, 0.99), latencies.size(),
                    latency_ms_of_.size() - latencies.size());
      std::printf("detection->cmd_vel:    p50 / p99 %s\n", line);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf("samples by workers:    %.1f %% (%llu of %llu)\n",
                samples_total_ ? 100.0 * samples_remote_ / samples_total_ : 0.0,
                static_cast<unsigned long long>(samples_remote_),
                static_cast<unsigned long long>(samples_total_));
    if (first_planning_ && last_planning_->first > first_planning_->first) {
      std::printf(
          "planning rate:         %.1f Hz (%llu iterations while planning)\n",
          (last_planning_->second - first_planning_->second) /
              ((last_planning_->first - first_planning_->first) * 1e-9),
          static_cast<unsigned long long>(last_planning_->second - first_planning_->second));
    }
    std::printf(
        "planner stopped:       %d steps, longest %.0f ms (the robot stopped, not at the goal)\n",
        stopped_steps_, longest_stop_s_ * 1e3);
    std::printf("missed periods:        %llu (planner iterations longer than dt)\n",
                static_cast<unsigned long long>(missed_periods_));
    if (status_) {
      for (const msgs::WorkerHealth& w : status_->workers) {
        std::printf("worker %-16s %s, shards assigned %llu, returned %llu, late %llu\n",
                    w.worker_id.c_str(), w.alive ? "alive" : "lost",
                    static_cast<unsigned long long>(w.shards_assigned),
                    static_cast<unsigned long long>(w.shards_returned),
                    static_cast<unsigned long long>(w.shards_late));
      }
    }
    std::printf("lockstep timeouts:     %llu\n",
                static_cast<unsigned long long>(counters_.Get("lockstep_timeouts")));
    std::printf("cmd_vel timeouts:      %llu (steps without a command for %.1f s: stop)\n",
                static_cast<unsigned long long>(counters_.Get("cmd_vel_timeouts")),
                kCommandTimeoutNs * 1e-9);
    std::printf("cumulative cost:       %.3f\n", s.cumulative_cost);
    // What this process refused, by reason (and topic, for undecodable samples).
    for (const msgs::Counter& c : counters_.Snapshot()) {
      if (c.name.rfind("rejected", 0) == 0) {
        std::printf("refused %-30s %llu\n", (c.name + ":").c_str(),
                    static_cast<unsigned long long>(c.count));
      }
    }
    std::fflush(stdout);
  }

  void WriteOutputs(const EpisodeResult& r) {
    tools::WriteEpisodeCsvs(out_dir_, config_.scenario, r);
    // Exact robot states (17 significant digits) for comparisons.
    std::ofstream exact(out_dir_ + "/robot_exact.csv");
    exact << "step,x,y,theta\n";
    char buf[128];
    for (const StepMetrics& m : r.steps) {
      std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%.17g\n", m.step, m.robot.x(), m.robot.y(),
                    m.robot.z());
      exact << buf;
    }
    std::ofstream lat(out_dir_ + "/latency.csv");
    lat << "latency_ms\n";
    for (double l : Latencies()) lat << l << '\n';
  }

  PipelineConfig config_;
  World world_;
  Counters counters_;  // before the participant: its QoS events count here until it goes
  std::unique_ptr<transport::Participant> participant_;
  std::string out_dir_;
  std::unique_ptr<transport::Writer<msgs::Odometry>> odom_;
  std::unique_ptr<transport::Writer<msgs::AgentDetections>> detections_;
  std::unique_ptr<transport::Writer<msgs::AgentStates>> truth_;
  std::unique_ptr<transport::Writer<msgs::Clock>> clock_;
  std::unique_ptr<transport::Writer<msgs::TfMessage>> tf_;
  std::unique_ptr<transport::Writer<msgs::TfMessage>> tf_static_;  ///< with an odom frame
  std::unique_ptr<transport::Writer<msgs::OccupancyGrid>> map_;    ///< with a map
  /// world -> odometry frame: the inverse of odom_offset.
  const Transform2 odom_from_world_ =
      Inverse({config_.simulator.odom_offset.x(), config_.simulator.odom_offset.y(),
               config_.simulator.odom_offset.z()});
  std::vector<std::unique_ptr<transport::Reader>> readers_;
  std::unique_ptr<transport::Reader> odom_watch_reader_;  ///< only counts writers
  std::vector<WriterWatch> watches_;
  std::mutex mutex_;
  std::condition_variable cv_;
  static constexpr std::int64_t kCommandTimeoutNs = 500'000'000;
  msgs::Twist cmd_;
  std::int64_t cmd_rx_ns_{0};                                 ///< steady clock
  std::deque<std::pair<std::int64_t, msgs::Twist>> cmd_log_;  ///< arrival, command
  Eigen::Vector2d applied_{Eigen::Vector2d::Zero()};          ///< control of the last step
  std::uint64_t cmd_count_{0};
  std::deque<msgs::PlanMsg> plans_;
  std::deque<std::pair<std::int64_t, std::int64_t>> sent_;  ///< stamp, wall time sent
  std::optional<msgs::PlannerStatus> status_;
  std::int64_t answered_stamp_{-1};
  std::uint64_t samples_total_{0};
  std::uint64_t samples_remote_{0};
  std::uint64_t missed_periods_{0};
  /// Detection stamp -> latency of its plan's command; NaN: the command was lost.
  std::map<std::int64_t, double> latency_ms_of_;
  std::vector<double> Latencies() const {
    std::vector<double> v;
    for (const auto& [stamp, ms] : latency_ms_of_) {
      if (!std::isnan(ms)) v.push_back(ms);
    }
    return v;
  }
  /// (steady clock, iteration) of the first and the last planning status.
  std::optional<std::pair<std::int64_t, std::uint64_t>> first_planning_, last_planning_;
  int stopped_steps_{0};
  double stopped_run_s_{0.0};
  double longest_stop_s_{0.0};
};

}  // namespace
}  // namespace sigmaplan::nodes

int main(int argc, char** argv) {
  using namespace sigmaplan::nodes;
  NodeArgs args = ParseNodeArgs(
      argc, argv, "sim",
      "The case-1 world as a process: cmd_vel in; odom, sigmaplan/detections, "
      "sigmaplan/ground_truth and clock out; lockstep or real time (simulator.lockstep). "
      "Prints the run's summary.",
      {{"out-dir", "DIR",
        "also write steps.csv, agents.csv, world.csv (walls.csv, map.txt: with walls, a map), "
        "robot_exact.csv, latency.csv",
        "none",
        false}},
      " --out-dir out/sim");
  const std::string out_dir = args.flags.Get("out-dir");
  return RunRole("sim", [&] {
    if (!out_dir.empty()) sigmaplan::tools::EnsureOutputDir(out_dir, "--out-dir");
    return SimNode(args.config, out_dir).Run();
  });
}
