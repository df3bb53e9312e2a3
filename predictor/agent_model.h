// Agents as stochastic hybrid systems (docs/ALGORITHM.md §1).
//
// Notation: p_agent is an agent position in the world frame [m], p_robot the
// robot position [m], v an agent velocity [m/s]. A mode is active where all
// of its activation functions are <= 0.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "predictor/distance_field.h"

namespace sigmaplan {

/// Floors of the potential fields and the noise model (docs/ALGORITHM.md §1: max(d, 0.01)).
inline constexpr double kDistanceFloor = 0.01;  ///< [m]
inline constexpr double kSpeedFloor = 1e-9;     ///< [m/s] below it tanh(beta/|v|) is 1

/// A static circular obstacle.
struct Circle {
  Eigen::Vector2d center{Eigen::Vector2d::Zero()};  ///< [m], world frame
  double radius{1.0};                               ///< [m], > 0
};

/// One activation function g(p_agent, p_robot); the region is g <= 0.
struct Activation {
  enum class Kind {
    kSensingRadius,  ///< g = ||p_agent - p_robot|| - range
    kFieldOfView,    ///< robot within range and within half_angle of heading
  };
  Kind kind{Kind::kSensingRadius};
  double range{2.0};                   ///< [m], > 0
  double half_angle{1.5707963267949};  ///< [rad], in (0, pi]; field of view only
};

/// One operating mode of an agent. Modes are tried in order; the first whose
/// activations all hold is active. The last mode must have no activations, so
/// the modes partition the joint space.
struct Mode {
  std::string name;
  std::vector<Activation> activations;
  bool attentive{false};  ///< whether the robot potential field acts
};

enum class NoiseModel {
  kStateDependent,  ///< velocity variance alpha * tanh(beta / ||v||) (paper)
  kConstant,        ///< constant velocity variance (reference code)
};

/// The potential-field agent model of docs/ALGORITHM.md §1, shared by the
/// predictor and (with its own values) the ground-truth simulator.
struct AgentModelParams {
  Eigen::Vector2d u_nominal{3.0, 0.0};  ///< [m/s] nominal velocity
  double gain{2.0};                     ///< potential-field gain g [m/s]
  double influence_radius{2.0};         ///< d_s: range of both potential fields [m]
  double u_max{4.0};                    ///< per-axis velocity clip [m/s]
  NoiseModel noise{NoiseModel::kStateDependent};
  double noise_alpha{80.0};  ///< [m²/s²] state-dependent: alpha (paper 4/dt)
  double noise_beta{1.0};    ///< [m/s] state-dependent: beta
  double noise_constant_variance{4.0};  ///< [m²/s²] constant model
  bool agent_repulsion{false};  ///< reference-code agent-agent term (other agents' means)
  std::vector<Mode> modes{DefaultModes()};

  /// Case 1: attentive within a 2 m sensing radius, otherwise not.
  static std::vector<Mode> DefaultModes() {
    return {Mode{"attentive", {Activation{}}, true}, Mode{"inattentive", {}, false}};
  }
};

/// Throws std::invalid_argument naming the field if a value is out of range.
void ValidateAgentModel(const AgentModelParams& params);

/// Index of the active mode of an agent at p_agent with robot at p_robot.
/// `heading` is the agent's heading direction (any length; zero means none).
int ActiveMode(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
               const Eigen::Vector2d& heading, const Eigen::Vector2d& p_robot);

/// Potential field pushing the agent away from the robot (zero beyond d_s).
Eigen::Vector2d RobotField(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                           const Eigen::Vector2d& p_robot);

/// Potential field of the nearest obstacle by centre distance (zero beyond
/// d_s), or of the walls of `map` (may be null) where they are closer than
/// that obstacle's boundary and within d_s: g tanh(1/h) away from the wall,
/// h its distance.
Eigen::Vector2d ObstacleField(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                              const std::vector<Circle>& obstacles,
                              const DistanceField* map = nullptr);

/// Velocity of an agent ignoring the robot: u_nom + PF_obstacle (+ agent
/// repulsion from `others` if enabled), not clipped. Its direction is the
/// agent's heading for field-of-view activations.
Eigen::Vector2d PassiveVelocity(const AgentModelParams& params, const Eigen::Vector2d& p_agent,
                                const std::vector<Circle>& obstacles,
                                const std::vector<Eigen::Vector2d>& others,
                                const DistanceField* map = nullptr);

/// Each axis clipped to +-u_max.
inline Eigen::Vector2d ClipVelocity(const AgentModelParams& params, const Eigen::Vector2d& v) {
  return v.cwiseMax(-params.u_max).cwiseMin(params.u_max);
}

/// Deterministic velocity of one agent: u_nom + PF_obstacle + [attentive] PF_robot
/// (+ agent repulsion from `others` if enabled), each axis clipped to u_max.
/// Writes the active mode to *mode if not null.
Eigen::Vector2d DeterministicVelocity(const AgentModelParams& params,
                                      const Eigen::Vector2d& p_agent,
                                      const Eigen::Vector2d& p_robot,
                                      const std::vector<Circle>& obstacles,
                                      const std::vector<Eigen::Vector2d>& others, int* mode,
                                      const DistanceField* map = nullptr);

/// Variance [m²/s²] of each velocity axis of the noise at deterministic velocity v.
double VelocityNoiseVariance(const AgentModelParams& params, const Eigen::Vector2d& v);

}  // namespace sigmaplan
