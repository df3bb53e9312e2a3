#include "simulator/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planner/mppi.h"
#include "predictor/agent_tracker.h"

namespace sigmaplan {

EpisodeResult StartEpisode(const Scenario& scenario) {
  EpisodeResult result;
  result.obstacles = scenario.obstacles;
  result.goal = scenario.planner.cost.goal;
  result.summary.min_agent_distance = std::numeric_limits<double>::infinity();
  result.summary.min_obstacle_distance = std::numeric_limits<double>::infinity();
  return result;
}

const StepMetrics& RecordStep(const World& world, const Eigen::Vector2d& u, double planner_ms,
                              double predicted_min_lcb, EpisodeResult* result) {
  const Scenario& scenario = world.scenario();
  const CostParams& cost = scenario.planner.cost;
  EpisodeSummary& summary = result->summary;
  const Eigen::Vector2d p_robot = world.robot().head<2>();
  StepMetrics m;
  m.step = world.step() - 1;
  m.time = world.step() * scenario.dt;
  m.robot = world.robot();
  m.command = u;
  m.agents = world.agents().Present(&m.agent_ids);
  const std::vector<Eigen::Vector2d>& agents = m.agents;
  TrueStageCost(cost, scenario.obstacles, p_robot, agents, &m.stage_cost, &m.stage_qc);
  m.cumulative_cost = summary.cumulative_cost += m.stage_cost;
  m.cumulative_qc = summary.cumulative_qc += m.stage_qc;
  m.min_agent_distance = MinAgentDistance(p_robot, agents);
  m.min_obstacle_distance = MinObstacleDistance(p_robot, scenario.obstacles, cost.map.get());
  m.planner_ms = planner_ms;
  m.predicted_min_lcb = predicted_min_lcb;

  summary.min_agent_distance = std::min(summary.min_agent_distance, m.min_agent_distance);
  summary.min_obstacle_distance = std::min(summary.min_obstacle_distance, m.min_obstacle_distance);
  for (size_t i = 0; i < kViolationThresholds.size(); ++i) {
    summary.agent_steps_below[i] += m.min_agent_distance < kViolationThresholds[i];
    summary.obstacle_steps_below[i] += m.min_obstacle_distance < kViolationThresholds[i];
  }
  if (!summary.goal_reached && (p_robot - cost.goal).norm() <= scenario.goal_checker.xy_tolerance) {
    summary.goal_reached = true;
    summary.time_to_goal = m.time;
  }
  const double n = static_cast<double>(result->steps.size() + 1);
  summary.mean_planner_ms += (planner_ms - summary.mean_planner_ms) / n;
  summary.max_planner_ms = std::max(summary.max_planner_ms, planner_ms);
  result->steps.push_back(std::move(m));
  return result->steps.back();
}

EpisodeResult RunEpisode(const Scenario& scenario, const EpisodeOptions& options,
                         const std::function<void(const StepMetrics&)>& on_step) {
  ValidateScenario(scenario);
  PlannerParams params = scenario.planner;
  params.prediction.variant = options.prediction.variant;
  params.prediction.mc_particles = options.prediction.mc_particles;
  params.mppi.seed = options.seed;
  MppiPlanner planner(params, scenario.predictor_model, scenario.obstacles);

  GoalChecker goal_checker(scenario.goal_checker);
  const Goal goal{scenario.planner.cost.goal, std::nullopt};
  // As the planner process with path_following and no global planner: its
  // own grid path from the start, made at the first period.
  PathFollower follower(params.path_following, params.cost.robot_radius, scenario.obstacles,
                        params.cost.map.get());
  bool path_pending = params.path_following.enabled;

  EpisodeResult result = StartEpisode(scenario);
  World world(scenario, options.seed);
  AgentTracker tracker(scenario.tracker);
  std::vector<AgentBelief> beliefs;
  for (int step = 0; step < scenario.episode_steps; ++step) {
    // The planner sees the people through the sensor and the tracker; with
    // the defaults (exact sensor, direct tracker) that is the paper's
    // observation model (docs/ALGORITHM.md §5). A rejected detection leaves its person
    // out of this step's beliefs.
    const std::int64_t stamp_ns = world.stamp_ns();
    tracker.Update(stamp_ns, world.Detections());
    beliefs.clear();
    for (const TrackedBelief& t : tracker.Beliefs(stamp_ns)) {
      AgentBelief b;
      b.mean = t.mean;
      b.cov = t.cov;
      b.velocity = t.velocity;
      beliefs.push_back(b);
    }
    const Eigen::Vector3d robot = world.robot();
    // As the planner process: MPPI until the goal checker says arrived,
    // then (after a unicycle's turn to the goal heading) a zero command.
    Eigen::Vector2d command = Eigen::Vector2d::Zero();
    Eigen::Matrix2Xd controls = Eigen::Matrix2Xd::Zero(2, params.mppi.horizon);
    double ms = 0.0;
    const GoalState goal_state = goal_checker.Update(params.robot.kind, robot, goal);
    if (goal_state == GoalState::kApproaching) {
      if (path_pending) {
        path_pending = false;
        std::string error;
        if (!follower.PlanPath(robot.head<2>(), goal.position, &error)) {
          result.path_error = error;  // then towards the goal alone, as the planner process
        } else {
          result.path = follower.path().points();
        }
      }
      planner.SetPath(follower.Update(robot.head<2>()));
      const auto t0 = std::chrono::steady_clock::now();
      PlanResult plan = planner.Plan(robot, beliefs);
      ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
               .count();
      command = plan.command;
      controls = std::move(plan.plan);
    } else if (goal_state == GoalState::kTurning) {
      command = goal_checker.TurnCommand(params.robot, robot, goal);
      controls.colwise() = command;
    }
    const RolloutTrace forecast = planner.Predict(robot, beliefs, controls);

    const Eigen::Vector2d u = world.Step(command);
    const StepMetrics& m = RecordStep(world, u, ms,
                                      *std::min_element(forecast.min_lcb.begin(), forecast.min_lcb.end()),
                                      &result);
    if (on_step) on_step(m);
  }
  return result;
}

}  // namespace sigmaplan
