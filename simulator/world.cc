#include "simulator/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "planner/counter_rng.h"
#include "planner/robot_model.h"
#include "planner/rollout.h"

namespace sigmaplan {
namespace {

double PreferredSpeed(const Scenario& scenario, const AgentStart& a) {
  return a.speed ? *a.speed : scenario.truth.model.u_nominal.norm();
}

/// Acceleration towards `desired` under the other people's, the robot's and
/// the obstacles' repulsion.
Eigen::Vector2d SocialForce(const Scenario& scenario, const Eigen::Vector2d& p,
                            const Eigen::Vector2d& v, const Eigen::Vector2d& desired,
                            const Eigen::Vector2d& p_robot,
                            const std::vector<Eigen::Vector2d>& others) {
  const SocialForceParams& f = scenario.truth.force;
  Eigen::Vector2d a = (desired - v) / f.relaxation_time;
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
  if (const DistanceField* map = scenario.planner.cost.map.get()) {  // the nearest wall
    double h, gx, gy;
    map->Away(p.x(), p.y(), &h, &gx, &gy);
    const double g = std::hypot(gx, gy);
    if (g > 0.0) {
      const double push = (f.obstacle_strength / f.obstacle_range) *
                          std::exp(-std::max(h, 0.0) / f.obstacle_range);
      a += push * Eigen::Vector2d(gx / g, gy / g);
    }
  }
  return a;
}

}  // namespace

Eigen::Vector2d DesiredVelocity(const Scenario& scenario, const AgentStart& a,
                                const Eigen::Vector2d& p, int* waypoint) {
  const double speed = PreferredSpeed(scenario, a);
  if (a.route.empty()) {
    const Eigen::Vector2d& u = scenario.truth.model.u_nominal;
    if (!a.speed) return u;
    const double norm = u.norm();
    return norm > 0.0 ? Eigen::Vector2d((speed / norm) * u) : Eigen::Vector2d::Zero();
  }
  const int n = static_cast<int>(a.route.size());
  // At most one lap: a loop of waypoints all within reach ends here.
  for (int i = 0; i < n && *waypoint < n && (a.route[*waypoint] - p).norm() <= kWaypointReached;
       ++i) {
    if (++*waypoint == n && a.loop) *waypoint = 0;
  }
  if (*waypoint >= n) return Eigen::Vector2d::Zero();  // the route has ended
  const Eigen::Vector2d to = a.route[*waypoint] - p;
  const double d = to.norm();
  return d > 0.0 ? Eigen::Vector2d((speed / d) * to) : Eigen::Vector2d::Zero();
}

std::vector<Eigen::Vector2d> TruthAgents::Present(std::vector<std::uint32_t>* ids) const {
  std::vector<Eigen::Vector2d> out;
  if (ids != nullptr) ids->clear();
  for (size_t a = 0; a < position.size(); ++a) {
    if (!present[a]) continue;
    out.push_back(position[a]);
    if (ids != nullptr) ids->push_back(static_cast<std::uint32_t>(a));
  }
  return out;
}

TruthAgents InitialTruthAgents(const Scenario& scenario) {
  TruthAgents t;
  for (const AgentStart& a : scenario.agents) {
    t.position.push_back(a.position);
    t.waypoint.push_back(0);
    t.velocity.push_back(DesiredVelocity(scenario, a, a.position, &t.waypoint.back()));
    t.present.push_back(a.enter_time <= 0.0 ? 1 : 0);
  }
  return t;
}

void StepTruthAgents(const Scenario& scenario, std::uint64_t seed, int step,
                     const Eigen::Vector2d& p_robot, TruthAgents* agents) {
  AgentModelParams model = scenario.truth.model;  // u_nominal: each person's desired velocity
  AgentModelParams own;                           // for a person with modes of their own
  const std::vector<Eigen::Vector2d> now = agents->position;
  std::vector<Eigen::Vector2d> others;
  for (size_t a = 0; a < now.size(); ++a) {
    if (!agents->present[a]) continue;
    others.clear();
    if (model.agent_repulsion || scenario.truth.social_force) {
      for (size_t b = 0; b < now.size(); ++b) {
        if (b != a && agents->present[b]) others.push_back(now[b]);
      }
    }
    const AgentStart& person = scenario.agents[a];
    model.u_nominal = DesiredVelocity(scenario, person, now[a], &agents->waypoint[a]);
    Eigen::Vector2d& v = agents->velocity[a];
    if (scenario.truth.social_force) {
      v += scenario.dt * SocialForce(scenario, now[a], v, model.u_nominal, p_robot, others);
      const double v_max =
          scenario.truth.force.max_speed_factor * PreferredSpeed(scenario, person);
      if (v.norm() > v_max) v *= v_max / v.norm();
    } else if (person.modes) {
      own = model;
      own.modes = *person.modes;
      v = DeterministicVelocity(own, now[a], p_robot, scenario.obstacles, others, nullptr,
                                scenario.planner.cost.map.get());
    } else {
      v = DeterministicVelocity(model, now[a], p_robot, scenario.obstacles, others, nullptr,
                                scenario.planner.cost.map.get());
    }
    const double sd = std::sqrt(VelocityNoiseVariance(model, v));
    const auto n = Normals4({seed, static_cast<std::uint32_t>(step), 0, 0, RngPurpose::kTruth,
                             static_cast<std::uint32_t>(a)});
    agents->position[a] = now[a] + scenario.dt * (v + sd * Eigen::Vector2d(n[0], n[1]));
  }
  // Who is there at the end of the step: at their start from enter_time on.
  const double t = (step + 1) * scenario.dt;
  for (size_t a = 0; a < agents->present.size(); ++a) {
    agents->present[a] = agents->present[a] || scenario.agents[a].enter_time <= t;
  }
}

std::int64_t StepStampNs(double dt, int step) {
  return static_cast<std::int64_t>(step) * std::llround(dt * 1e9);
}

void TrueStageCost(const CostParams& cost, const std::vector<Circle>& obstacles,
                   const Eigen::Vector2d& p_robot, const std::vector<Eigen::Vector2d>& agents,
                   double* total, double* qc, const std::vector<double>* radii) {
  std::vector<double> lcbs;
  lcbs.reserve(agents.size());
  const double one = 1.0;
  for (size_t i = 0; i < agents.size(); ++i) {
    const double radius = radii != nullptr ? (*radii)[i] : cost.agent_radius;
    lcbs.push_back(DistanceLcb(cost, radius, p_robot, &agents[i], &one, 1));
  }
  *qc = GoalCost(cost, nullptr, p_robot);  // the paper's Q_c, whatever the planner uses
  *total = *qc + SafetyCost(cost, lcbs, ObstacleClearance(cost, obstacles, p_robot),
                            cost.agent_weight);
}

double MinAgentDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& agents) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& a : agents) best = std::min(best, (p - a).norm());
  return best;
}

double MinAgentClearance(const Eigen::Vector2d& p, double robot_radius,
                         const std::vector<Eigen::Vector2d>& agents,
                         const std::vector<double>& radii) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < agents.size(); ++i) {
    best = std::min(best, (p - agents[i]).norm() - (robot_radius + radii[i]));
  }
  return best;
}

double MinObstacleDistance(const Eigen::Vector2d& p, const std::vector<Circle>& obstacles,
                           const DistanceField* map) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : obstacles) best = std::min(best, (p - c.center).norm() - c.radius);
  if (map != nullptr) best = std::min(best, map->Distance(p));
  return best;
}

World::World(Scenario scenario, std::uint64_t seed)
    : scenario_(std::move(scenario)), seed_(seed), robot_(scenario_.robot_start) {
  ValidateScenario(scenario_);
  truth_ = InitialTruthAgents(scenario_);
}

Eigen::Vector2d World::Step(const Eigen::Vector2d& command) {
  const Eigen::Vector2d u = ClipControl(scenario_.planner.robot, command);
  StepTruthAgents(scenario_, seed_, step_, robot_.head<2>(), &truth_);
  robot_ = RobotStep(scenario_.planner.robot.kind, robot_, u, scenario_.dt);
  ++step_;
  return u;
}

std::vector<Detection> World::Detections() const {
  const double sd = scenario_.sensor.position_std;
  std::vector<Detection> out;
  for (size_t a = 0; a < truth_.position.size(); ++a) {
    if (!truth_.present[a]) continue;
    Detection& d = out.emplace_back();
    d.id = static_cast<std::uint32_t>(a);
    d.position = truth_.position[a];
    if (sd > 0.0) {
      const auto n = Normals4({seed_, static_cast<std::uint32_t>(step_), 0, 0, RngPurpose::kSensor,
                               static_cast<std::uint32_t>(a)});
      d.position += sd * Eigen::Vector2d(n[0], n[1]);
      d.has_covariance = true;
      d.covariance = (sd * sd) * Eigen::Matrix2d::Identity();
    }
  }
  return out;
}

}  // namespace sigmaplan
