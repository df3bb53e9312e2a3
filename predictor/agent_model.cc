#include "predictor/agent_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "predictor/param_check.h"

namespace sigmaplan {
namespace {

bool ActivationHolds(const Activation& a, const Eigen::Vector2d& p_agent,
                     const Eigen::Vector2d& heading, const Eigen::Vector2d& p_robot) {
  const Eigen::Vector2d to_robot = p_robot - p_agent;
  const double d = to_robot.norm();
  switch (a.kind) {
    case Activation::Kind::kSensingRadius:
      return d - a.range <= 0.0;
    case Activation::Kind::kFieldOfView: {
      if (d - a.range > 0.0) return false;
      const double h = heading.norm();
      if (h <= kSpeedFloor || d <= kDistanceFloor) return true;  // no heading: sees all around
      const double cos_angle = heading.dot(to_robot) / (h * d);
      return cos_angle >= std::cos(a.half_angle);
    }
  }
  return false;
}

}  // namespace

void ValidateAgentModel(const AgentModelParams& p) {
  RequireParam(p.u_nominal.allFinite(), "agent_model.u_nominal", "finite", p.u_nominal.norm());
  RequireParam(std::isfinite(p.gain) && p.gain >= 0, "agent_model.gain", ">= 0", p.gain);
  RequireParam(std::isfinite(p.influence_radius) && p.influence_radius > 0,
               "agent_model.influence_radius", "> 0", p.influence_radius);
  RequireParam(std::isfinite(p.u_max) && p.u_max > 0, "agent_model.u_max", "> 0", p.u_max);
  RequireParam(std::isfinite(p.noise_alpha) && p.noise_alpha >= 0, "agent_model.noise_alpha",
               ">= 0", p.noise_alpha);
  RequireParam(std::isfinite(p.noise_beta) && p.noise_beta > 0, "agent_model.noise_beta", "> 0",
               p.noise_beta);
  RequireParam(std::isfinite(p.noise_constant_variance) && p.noise_constant_variance >= 0,
               "agent_model.noise_constant_variance", ">= 0", p.noise_constant_variance);
  if (p.modes.empty()) throw std::invalid_argument("agent_model.modes must not be empty");
  if (!p.modes.back().activations.empty()) {
    throw std::invalid_argument("agent_model.modes: the last mode ('" + p.modes.back().name +
                                "') must have no activations, so that the modes partition space");
  }
  for (const Mode& m : p.modes) {
    for (const Activation& a : m.activations) {
      RequireParam(std::isfinite(a.range) && a.range > 0, "agent_model.modes[" + m.name + "].range",
                   "> 0", a.range);
      RequireParam(a.half_angle > 0 && a.half_angle <= M_PI,
                   "agent_model.modes[" + m.name + "].half_angle", "in (0, pi]", a.half_angle);
    }
  }
}

int ActiveMode(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
               const Eigen::Vector2d& heading, const Eigen::Vector2d& p_robot) {
  const int n = static_cast<int>(params.modes.size());
  for (int j = 0; j < n; ++j) {
    bool all = true;
    for (const Activation& a : params.modes[j].activations) {
      all = all && ActivationHolds(a, p_agent, heading, p_robot);
    }
    if (all) return j;
  }
  return n - 1;
}

Eigen::Vector2d RobotField(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                           const Eigen::Vector2d& p_robot) {
  const Eigen::Vector2d away = p_agent - p_robot;
  const double d = away.norm();
  if (d >= params.influence_radius) return Eigen::Vector2d::Zero();
  // tanh(1/d) saturates at 1 as d -> 0, so no floor is needed inside it.
  return params.gain * std::tanh(1.0 / std::max(d, kDistanceFloor)) * away /
         std::max(d, kDistanceFloor);
}

Eigen::Vector2d ObstacleField(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                              const std::vector<Circle>& obstacles, const DistanceField* map) {
  const Circle* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : obstacles) {
    const double dc = (p_agent - c.center).norm();
    if (dc < best) {
      best = dc;
      nearest = &c;
    }
  }
  const bool circle = nearest != nullptr && best < params.influence_radius;
  if (map != nullptr) {
    // The direction only where the walls are near and nearer than the circle.
    double h, gx, gy;
    map->Away(p_agent.x(), p_agent.y(), &h, &gx, &gy);
    if (h < params.influence_radius && (!circle || h < best - nearest->radius)) {
      const double g = std::sqrt(gx * gx + gy * gy);
      if (g > 0.0) {
        return params.gain * std::tanh(1.0 / std::max(h, kDistanceFloor)) *
               Eigen::Vector2d(gx / g, gy / g);
      }
    }
  }
  if (!circle) return Eigen::Vector2d::Zero();
  const double clearance = std::max(best - nearest->radius, kDistanceFloor);
  return params.gain * std::tanh(1.0 / clearance) * (p_agent - nearest->center) /
         std::max(best, kDistanceFloor);
}

Eigen::Vector2d PassiveVelocity(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                                const std::vector<Circle>& obstacles,
                                const std::vector<Eigen::Vector2d>& others,
                                const DistanceField* map) {
  Eigen::Vector2d v = params.u_nominal + ObstacleField(params, p_agent, obstacles, map);
  if (params.agent_repulsion) {
    for (const Eigen::Vector2d& o : others) {
      // Same field as the robot's; the agent's own entry contributes nothing.
      if ((o - p_agent).squaredNorm() > 0.0) v += RobotField(params, p_agent, o);
    }
  }
  return v;
}

Eigen::Vector2d DeterministicVelocity(const AgentModelParams& params,
                                      const Eigen::Vector2d& p_agent,
                                      const Eigen::Vector2d& p_robot,
                                      const std::vector<Circle>& obstacles,
                                      const std::vector<Eigen::Vector2d>& others, int* mode,
                                      const DistanceField* map) {
  Eigen::Vector2d v = PassiveVelocity(params, p_agent, obstacles, others, map);
  const int j = ActiveMode(params, p_agent, v, p_robot);
  if (mode != nullptr) *mode = j;
  if (params.modes[j].attentive) v += RobotField(params, p_agent, p_robot);
  return ClipVelocity(params, v);
}

double VelocityNoiseVariance(const AgentModelParams& params, const Eigen::Vector2d& v) {
  if (params.noise == NoiseModel::kConstant) return params.noise_constant_variance;
  const double speed = v.norm();
  if (speed <= kSpeedFloor) return params.noise_alpha;  // tanh(beta/0+) = 1
  return params.noise_alpha * std::tanh(params.noise_beta / speed);
}

}  // namespace sigmaplan
