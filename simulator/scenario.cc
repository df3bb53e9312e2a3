#include "simulator/scenario.h"

#include <cmath>
#include <stdexcept>

#include "predictor/param_check.h"

namespace sigmaplan {

Scenario Case1PaperScenario() {
  Scenario s;
  s.name = "case1-paper";
  s.obstacles = {Circle{{1.5, 1.0}, 1.0}, Circle{{1.5, -3.5}, 1.0}};
  for (const auto& p : {Eigen::Vector2d(-6.7, -1.5), Eigen::Vector2d(-2.7, -0.7),
                        Eigen::Vector2d(-1.2, -1.6), Eigen::Vector2d(-1.2, -0.6),
                        Eigen::Vector2d(-1.2, -1.9), Eigen::Vector2d(-0.7, -1.5),
                        Eigen::Vector2d(-0.7, -0.7), Eigen::Vector2d(-0.2, -1.6),
                        Eigen::Vector2d(-0.2, -0.6), Eigen::Vector2d(-0.2, -1.9)}) {
    AgentStart a;
    a.position = p;
    s.agents.push_back(a);
  }
  s.planner.cost.goal = {-3.0, -2.0};
  s.predictor_model.noise_alpha = 4.0 / s.dt;
  s.truth.model = s.predictor_model;
  return s;
}

void ValidateScenario(const Scenario& s) {
  RequireParam(std::isfinite(s.dt) && s.dt > 0, "dt", "> 0", s.dt);
  RequireParam(s.episode_steps > 0, "episode_steps", "> 0", s.episode_steps);
  RequireParam(s.robot_start.allFinite(), "robot.start", "finite", s.robot_start.norm());
  ValidateGoalCheckerParams(s.goal_checker);
  RequireParam(std::isfinite(s.sensor.position_std) && s.sensor.position_std >= 0,
               "sensor.position_std", ">= 0", s.sensor.position_std);
  ValidateTrackerParams(s.tracker);
  RequireParam(s.agents.size() <= static_cast<size_t>(s.tracker.max_agents), "tracker.max_agents",
               ("at least the number of agents (" + std::to_string(s.agents.size()) + ")").c_str(),
               s.tracker.max_agents);
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Circle& c = s.obstacles[i];
    RequireParam(c.center.allFinite(), "world.obstacles[" + std::to_string(i) + "].center", "finite",
            c.center.norm());
    RequireParam(std::isfinite(c.radius) && c.radius > 0,
            "world.obstacles[" + std::to_string(i) + "].radius", "> 0", c.radius);
  }
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const AgentStart& a = s.agents[i];
    const std::string name = "agents[" + std::to_string(i) + "]";
    RequireParam(a.position.allFinite(), name + ".start", "finite", a.position.norm());
    RequireParam(a.route.size() <= static_cast<size_t>(kMaxRoutePoints), name + ".route",
                 "at most kMaxRoutePoints waypoints", static_cast<double>(a.route.size()));
    for (size_t w = 0; w < a.route.size(); ++w) {
      RequireParam(a.route[w].allFinite(), name + ".route[" + std::to_string(w) + "]", "finite",
                   a.route[w].norm());
    }
    if (a.loop && a.route.empty()) throw std::invalid_argument(name + ".loop needs a route");
    if (a.speed) {
      RequireParam(std::isfinite(*a.speed) && *a.speed >= 0, name + ".speed", ">= 0", *a.speed);
    }
    RequireParam(std::isfinite(a.enter_time) && a.enter_time >= 0, name + ".enter_time", ">= 0",
                 a.enter_time);
    if (a.radius) {
      RequireParam(std::isfinite(*a.radius) && *a.radius > 0, name + ".radius", "> 0", *a.radius);
    }
    if (a.modes) {
      AgentModelParams own = s.truth.model;
      own.modes = *a.modes;
      try {
        ValidateAgentModel(own);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(name + ": " + e.what());
      }
    }
  }
  RequireParam(std::abs(s.planner.mppi.dt - s.dt) < 1e-12, "mppi.dt", "equal to the scenario dt",
          s.planner.mppi.dt);
  const SocialForceParams& f = s.truth.force;
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"truth_social_force.relaxation_time", f.relaxation_time},
        {"truth_social_force.max_speed_factor", f.max_speed_factor},
        {"truth_social_force.agent_strength", f.agent_strength},
        {"truth_social_force.agent_range", f.agent_range},
        {"truth_social_force.obstacle_strength", f.obstacle_strength},
        {"truth_social_force.obstacle_range", f.obstacle_range}}) {
    RequireParam(std::isfinite(value) && value > 0, name, "> 0", value);
  }
  ValidateAgentModel(s.predictor_model);
  ValidateAgentModel(s.truth.model);
  ValidatePlannerParams(s.planner);
}

std::vector<AgentBelief> StartBeliefs(const Scenario& scenario) {
  std::vector<AgentBelief> agents;
  for (const AgentStart& a : scenario.agents) {
    AgentBelief b;
    b.mean = a.position;
    b.cov = scenario.tracker.belief_variance * Eigen::Matrix2d::Identity();
    b.velocity = scenario.predictor_model.u_nominal;
    b.radius = PersonRadius(scenario, a);
    agents.push_back(b);
  }
  return agents;
}

RolloutInput StartInput(const Scenario& scenario) {
  const MppiParams& mppi = scenario.planner.mppi;
  return {scenario.robot_start, StartBeliefs(scenario),
          mppi.initial_control.replicate(1, mppi.horizon), scenario.planner.cost.goal, mppi.seed,
          0};
}

}  // namespace sigmaplan
