#include "simulator/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planner/mppi.h"
#include "planner/robot_model.h"
#include "predictor/agent_tracker.h"

namespace sigmaplan {
namespace {

/// What the planner foresaw this step (EpisodeOptions::record_forecasts),
/// from the trace of its plan and, if `sampled` (the iteration ran), its
/// samples and costs: read only, the planner is left as it was.
StepForecast Foresee(const MppiPlanner& planner, const Eigen::Vector3d& robot,
                     const std::vector<AgentBelief>& beliefs,
                     const std::vector<std::uint32_t>& belief_ids, const RolloutTrace& trace,
                     bool sampled, int recorded_samples) {
  const PlannerParams& params = planner.params();
  const int horizon = params.mppi.horizon;
  StepForecast f;
  f.plan.resize(2, horizon + 1);
  for (int k = 0; k <= horizon; ++k) f.plan.col(k) = trace.robot[k].head<2>();
  f.plan_cost = trace.goal_cost + trace.safety_cost + trace.control_cost;

  RolloutInput input;
  input.robot = robot;
  input.agents = beliefs;
  std::vector<std::size_t> order;
  std::vector<char> predicted;
  PredictedAgents(input, params.prediction.max_predicted, &order, &predicted);
  f.moments.resize(horizon + 1);
  for (std::size_t a = 0; a < beliefs.size(); ++a) {
    if (!predicted[a]) continue;
    f.predicted_ids.push_back(belief_ids[a]);
    f.moments[0].push_back({beliefs[a].mean, beliefs[a].cov});
    for (int k = 1; k <= horizon; ++k) f.moments[k].push_back(trace.agents[k - 1][a]);
  }
  if (!sampled) return f;

  const int total = params.mppi.samples;
  const int count = std::min(recorded_samples, total);
  const std::vector<double>& costs = planner.costs();
  std::vector<double> weights;
  const double sum = MppiWeights(params.mppi, costs, &weights);
  const ControlSamples& samples = planner.samples();
  for (int i = 0; i < count; ++i) {
    // Evenly spread, the first and the last (with a path, its tracker) included.
    const int m =
        count == 1 ? 0 : static_cast<int>(static_cast<long long>(i) * (total - 1) / (count - 1));
    Eigen::Matrix2Xd positions(2, horizon + 1);
    Eigen::Vector3d x = robot;
    positions.col(0) = x.head<2>();
    for (int k = 0; k < horizon; ++k) {
      x = RobotStep(params.robot.kind, x, samples.At(m, k), params.mppi.dt);
      positions.col(k + 1) = x.head<2>();
    }
    f.sample_index.push_back(m);
    f.sample_cost.push_back(costs[m]);
    f.sample_weight.push_back(sum > 0.0 ? weights[m] / sum
                                        : std::numeric_limits<double>::quiet_NaN());
    f.samples.push_back(std::move(positions));
  }
  return f;
}

}  // namespace

EpisodeResult StartEpisode(const Scenario& scenario) {
  EpisodeResult result;
  result.obstacles = scenario.obstacles;
  result.goal = scenario.planner.cost.goal;
  result.summary.min_agent_distance = std::numeric_limits<double>::infinity();
  result.summary.min_agent_clearance = std::numeric_limits<double>::infinity();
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
  std::vector<double> radii;  // of the people present, each their own
  radii.reserve(agents.size());
  for (std::uint32_t id : m.agent_ids) radii.push_back(PersonRadius(scenario, scenario.agents[id]));
  TrueStageCost(cost, scenario.obstacles, p_robot, agents, &m.stage_cost, &m.stage_qc, &radii);
  m.cumulative_cost = summary.cumulative_cost += m.stage_cost;
  m.cumulative_qc = summary.cumulative_qc += m.stage_qc;
  m.min_agent_distance = MinAgentDistance(p_robot, agents);
  m.min_agent_clearance = MinAgentClearance(p_robot, cost.robot_radius, agents, radii);
  m.min_obstacle_distance = MinObstacleDistance(p_robot, scenario.obstacles, cost.map.get());
  m.planner_ms = planner_ms;
  m.predicted_min_lcb = predicted_min_lcb;

  summary.min_agent_distance = std::min(summary.min_agent_distance, m.min_agent_distance);
  summary.min_agent_clearance = std::min(summary.min_agent_clearance, m.min_agent_clearance);
  summary.contact_steps += m.min_agent_clearance < 0.0;
  summary.contact_steps_before_goal += !summary.goal_reached && m.min_agent_clearance < 0.0;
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
  GoalState goal_state = GoalState::kApproaching;

  EpisodeResult result = StartEpisode(scenario);
  World world(scenario, options.seed);
  AgentTracker tracker(scenario.tracker);
  std::vector<AgentBelief> beliefs;
  std::vector<std::uint32_t> belief_ids;  // with record_forecasts
  for (int step = 0; step < scenario.episode_steps; ++step) {
    // The planner sees the people through the sensor and the tracker; with
    // the defaults (exact sensor, direct tracker) that is the paper's
    // observation model (docs/ALGORITHM.md §5). A rejected detection leaves its person
    // out of this step's beliefs.
    const std::int64_t stamp_ns = world.stamp_ns();
    tracker.Update(stamp_ns, world.Detections());
    beliefs.clear();
    belief_ids.clear();
    for (const TrackedBelief& t : tracker.Beliefs(stamp_ns)) {
      AgentBelief b;
      b.mean = t.mean;
      b.cov = t.cov;
      b.velocity = t.velocity;
      // Track ids are the scenario's indices (World::Detections): the planner
      // knows each person's body radius, as it knows cost.agent_radius.
      if (t.id < scenario.agents.size()) b.radius = PersonRadius(scenario, scenario.agents[t.id]);
      beliefs.push_back(b);
      if (options.record_forecasts) belief_ids.push_back(t.id);
    }
    const Eigen::Vector3d robot = world.robot();
    // As the planner process: MPPI until the goal checker says arrived,
    // then (after a unicycle's turn to the goal heading) a zero command,
    // MPPI again while a person is coming into the robot there.
    Eigen::Vector2d command = Eigen::Vector2d::Zero();
    Eigen::Matrix2Xd controls = Eigen::Matrix2Xd::Zero(2, params.mppi.horizon);
    double ms = 0.0;
    bool sampled = false;  // an MPPI iteration ran and planned
    const GoalState before = goal_state;
    goal_state = goal_checker.Update(params.robot.kind, robot, goal, params.cost, beliefs);
    if (goal_state == GoalState::kGivingWay && before == GoalState::kReached) planner.Reset();
    if (goal_state == GoalState::kApproaching || goal_state == GoalState::kGivingWay) {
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
      sampled = plan.status == PlanStatus::kOk;
    } else if (goal_state == GoalState::kTurning) {
      command = goal_checker.TurnCommand(params.robot, robot, goal);
      controls.colwise() = command;
    }
    const RolloutTrace forecast = planner.Predict(robot, beliefs, controls);
    if (options.record_forecasts) {
      StepForecast& f = result.forecasts.emplace_back(Foresee(
          planner, robot, beliefs, belief_ids, forecast, sampled, options.recorded_samples));
      f.truth = world.agents().Present(&f.truth_ids);
    }

    const Eigen::Vector2d u = world.Step(command);
    const StepMetrics& m = RecordStep(world, u, ms,
                                      *std::min_element(forecast.min_lcb.begin(), forecast.min_lcb.end()),
                                      &result);
    if (on_step) on_step(m);
  }
  return result;
}

}  // namespace sigmaplan
