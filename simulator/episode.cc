#include "simulator/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planner/counter_rng.h"
#include "planner/mppi.h"
#include "planner/robot_model.h"

namespace sigmaplan {
namespace {

/// Cost of the true state, agents as points (sigma = 0, so LCB = distance).
void TrueStageCost(const CostParams& cost, const std::vector<Circle>& obstacles,
                   const Eigen::Vector2d& p_robot, const std::vector<Eigen::Vector2d>& agents,
                   double* total, double* qc) {
  std::vector<double> lcbs;
  lcbs.reserve(agents.size());
  const double one = 1.0;
  for (const auto& a : agents) lcbs.push_back(DistanceLcb(cost, p_robot, &a, &one, 1));
  *qc = GoalCost(cost, p_robot);
  *total = *qc + SafetyCost(cost, lcbs, ObstacleClearance(cost, obstacles, p_robot));
}

double MinAgentDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& agents) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& a : agents) best = std::min(best, (p - a).norm());
  return best;
}

double MinObstacleDistance(const Eigen::Vector2d& p, const std::vector<Circle>& obstacles) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : obstacles) best = std::min(best, (p - c.center).norm() - c.radius);
  return best;
}

Eigen::Vector2d SocialForce(const Scenario& scenario, const Eigen::Vector2d& p,
                            const Eigen::Vector2d& v, const Eigen::Vector2d& p_robot,
                            const std::vector<Eigen::Vector2d>& others) {
  const SocialForceParams& f = scenario.truth.force;
  Eigen::Vector2d a = (scenario.truth.model.u_nominal - v) / f.relaxation_time;
  auto repel = [&](const Eigen::Vector2d& from, double clearance, double strength, double range) {
    const Eigen::Vector2d away = p - from;
    const double d = away.norm();
    if (d > 0.0) a += (strength / range) * std::exp(-clearance / range) * away / d;
  };
  for (const Eigen::Vector2d& o : others) {
    repel(o, (p - o).norm(), f.agent_strength, f.agent_range);
  }
  repel(p_robot, (p - p_robot).norm(), f.agent_strength, f.agent_range);  // the robot is an agent
  for (const Circle& c : scenario.obstacles) {
    repel(c.center, std::max((p - c.center).norm() - c.radius, 0.0), f.obstacle_strength,
          f.obstacle_range);
  }
  return a;
}

}  // namespace

TruthAgents InitialTruthAgents(const Scenario& scenario) {
  TruthAgents t;
  for (const AgentStart& a : scenario.agents) {
    t.position.push_back(a.position);
    t.velocity.push_back(scenario.truth.model.u_nominal);
  }
  return t;
}

void StepTruthAgents(const Scenario& scenario, std::uint64_t seed, int step,
                     const Eigen::Vector2d& p_robot, TruthAgents* agents) {
  const AgentModelParams& model = scenario.truth.model;
  const std::vector<Eigen::Vector2d> now = agents->position;
  std::vector<Eigen::Vector2d> others;
  for (size_t a = 0; a < now.size(); ++a) {
    others.clear();
    if (model.agent_repulsion || scenario.truth.social_force) {
      for (size_t b = 0; b < now.size(); ++b) {
        if (b != a) others.push_back(now[b]);
      }
    }
    Eigen::Vector2d& v = agents->velocity[a];
    if (scenario.truth.social_force) {
      v += scenario.dt * SocialForce(scenario, now[a], v, p_robot, others);
      const double v_max = scenario.truth.force.max_speed_factor * model.u_nominal.norm();
      if (v.norm() > v_max) v *= v_max / v.norm();
    } else {
      v = DeterministicVelocity(model, now[a], p_robot, scenario.obstacles, others, nullptr);
    }
    const double sd = std::sqrt(VelocityNoiseVariance(model, v));
    const auto n = Normals4({seed, static_cast<std::uint32_t>(step), 0, 0, RngPurpose::kTruth,
                             static_cast<std::uint32_t>(a)});
    agents->position[a] = now[a] + scenario.dt * (v + sd * Eigen::Vector2d(n[0], n[1]));
  }
}

EpisodeResult RunEpisode(const Scenario& scenario, const EpisodeOptions& options,
                         const std::function<void(const StepMetrics&)>& on_step) {
  ValidateScenario(scenario);
  PlannerParams params = scenario.planner;
  params.prediction.variant = options.prediction.variant;
  params.prediction.mc_particles = options.prediction.mc_particles;
  params.mppi.seed = options.seed;
  MppiPlanner planner(params, scenario.predictor_model, scenario.obstacles);

  EpisodeResult result;
  result.obstacles = scenario.obstacles;
  result.goal = params.cost.goal;
  EpisodeSummary& summary = result.summary;
  summary.min_agent_distance = std::numeric_limits<double>::infinity();
  summary.min_obstacle_distance = std::numeric_limits<double>::infinity();

  Eigen::Vector3d robot = scenario.robot_start;
  TruthAgents truth = InitialTruthAgents(scenario);
  const std::vector<Eigen::Vector2d>& agents = truth.position;
  std::vector<Eigen::Vector2d> previous = agents;
  std::vector<AgentBelief> beliefs(agents.size());
  double total_ms = 0.0;
  for (int step = 0; step < scenario.episode_steps; ++step) {
    // The planner observes the agents (SPEC §5): mean = true position.
    for (size_t a = 0; a < agents.size(); ++a) {
      beliefs[a].mean = agents[a];
      beliefs[a].cov = scenario.belief_variance * Eigen::Matrix2d::Identity();
      beliefs[a].velocity = step == 0 ? Eigen::Vector2d::Zero()
                                      : Eigen::Vector2d((agents[a] - previous[a]) / scenario.dt);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult plan = planner.Plan(robot, beliefs);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const RolloutTrace forecast = planner.Predict(robot, beliefs, plan.plan);

    const Eigen::Vector2d u = ClipControl(params.robot, plan.command);
    previous = agents;
    StepTruthAgents(scenario, options.seed, step, robot.head<2>(), &truth);
    robot = RobotStep(params.robot.kind, robot, u, scenario.dt);

    StepMetrics m;
    m.step = step;
    m.time = (step + 1) * scenario.dt;
    m.robot = robot;
    m.command = u;
    m.agents = agents;
    TrueStageCost(params.cost, scenario.obstacles, robot.head<2>(), agents, &m.stage_cost,
                  &m.stage_qc);
    m.cumulative_cost = summary.cumulative_cost += m.stage_cost;
    m.cumulative_qc = summary.cumulative_qc += m.stage_qc;
    m.min_agent_distance = MinAgentDistance(robot.head<2>(), agents);
    m.min_obstacle_distance = MinObstacleDistance(robot.head<2>(), scenario.obstacles);
    m.planner_ms = ms;
    m.predicted_min_lcb = *std::min_element(forecast.min_lcb.begin(), forecast.min_lcb.end());

    summary.min_agent_distance = std::min(summary.min_agent_distance, m.min_agent_distance);
    summary.min_obstacle_distance =
        std::min(summary.min_obstacle_distance, m.min_obstacle_distance);
    for (size_t i = 0; i < kViolationThresholds.size(); ++i) {
      summary.agent_steps_below[i] += m.min_agent_distance < kViolationThresholds[i];
      summary.obstacle_steps_below[i] += m.min_obstacle_distance < kViolationThresholds[i];
    }
    if (!summary.goal_reached &&
        (robot.head<2>() - params.cost.goal).norm() <= scenario.goal_tolerance) {
      summary.goal_reached = true;
      summary.time_to_goal = m.time;
    }
    total_ms += ms;
    summary.max_planner_ms = std::max(summary.max_planner_ms, ms);
    if (on_step) on_step(m);
    result.steps.push_back(std::move(m));
  }
  summary.mean_planner_ms = total_ms / scenario.episode_steps;
  return result;
}

}  // namespace sigmaplan
