// The case-1 world without the planner: robot, ground-truth people and the
// sensor that detects them. RunEpisode (simulator/episode.h) and a simulator
// process step the same code, so a lockstep multi-process run reproduces the
// in-process episode bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "planner/params.h"
#include "predictor/agent_tracker.h"
#include "simulator/scenario.h"

namespace sigmaplan {

/// The true agents: positions [m] and velocities [m/s].
struct TruthAgents {
  std::vector<Eigen::Vector2d> position;
  std::vector<Eigen::Vector2d> velocity;
  std::vector<int> waypoint;  ///< index of the next route waypoint (route size: arrived)
  std::vector<char> present;  ///< 0 until the person's enter_time

  /// Positions of the people present, and (if ids is not null) their indices.
  std::vector<Eigen::Vector2d> Present(std::vector<std::uint32_t>* ids = nullptr) const;
};

/// The velocity person `a` wants at p [m/s]: towards the next waypoint of
/// their route at their speed, zero once the route has ended; without a route
/// truth.model.u_nominal, rescaled to their speed if they have one. Advances
/// *waypoint past every waypoint within kWaypointReached of p.
Eigen::Vector2d DesiredVelocity(const Scenario& scenario, const AgentStart& a,
                                const Eigen::Vector2d& p, int* waypoint);

/// The true agents at the start: positions from the scenario, velocities the
/// desired velocity there.
TruthAgents InitialTruthAgents(const Scenario& scenario);

/// One ground-truth step of all agents reacting to the actual robot at
/// p_robot, with noise keyed by (seed, step, agent). People not present do
/// not move and exert no force; one whose enter_time has come by the end of
/// the step is there then, at their start.
void StepTruthAgents(const Scenario& scenario, std::uint64_t seed, int step,
                     const Eigen::Vector2d& p_robot, TruthAgents* agents);

/// Stamp [ns] of the state before step `step`: step * round(dt * 1e9).
std::int64_t StepStampNs(double dt, int step);

/// Cost of the true state, agents as points (sigma = 0, so LCB = distance):
/// *total = Q_c + Q_h, *qc = Q_c. radii (optional, one per agent): their
/// body radii [m] in the distance; null: cost.agent_radius for everybody.
void TrueStageCost(const CostParams& cost, const std::vector<Circle>& obstacles,
                   const Eigen::Vector2d& p_robot, const std::vector<Eigen::Vector2d>& agents,
                   double* total, double* qc, const std::vector<double>* radii = nullptr);

/// Smallest centre-to-centre distance [m] from p to an agent (inf if none).
double MinAgentDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& agents);

/// Smallest distance between the bodies [m] of a robot of robot_radius at p
/// and the agents, each of radii[i]: min_i ||p - agents[i]|| - (robot_radius
/// + radii[i]), negative where they overlap (a contact); inf if none.
double MinAgentClearance(const Eigen::Vector2d& p, double robot_radius,
                         const std::vector<Eigen::Vector2d>& agents,
                         const std::vector<double>& radii);

/// Smallest distance [m] from p to an obstacle boundary or a wall of `map`
/// (may be null), negative inside (inf if none).
double MinObstacleDistance(const Eigen::Vector2d& p, const std::vector<Circle>& obstacles,
                           const DistanceField* map = nullptr);

/// Robot, people and sensor of one episode. Step order (as RunEpisode has
/// always done): the people react to the robot's position before it moves,
/// then the robot applies the clipped command.
class World {
 public:
  /// Throws std::invalid_argument (ValidateScenario) for a bad scenario.
  World(Scenario scenario, std::uint64_t seed);

  /// Applies `command` (clipped to the robot's bounds), steps the people and
  /// the robot by one dt and advances step(). Returns the applied control.
  Eigen::Vector2d Step(const Eigen::Vector2d& command);

  /// What the sensor reports of the current state: the people present in
  /// order, each with their index as id, the
  /// true positions plus N(0, position_std² I) noise keyed by
  /// (seed, step, RngPurpose::kSensor, agent). has_covariance (with
  /// covariance position_std² I) when position_std > 0; exact and without
  /// covariance when it is 0 (the paper).
  std::vector<Detection> Detections() const;

  const Scenario& scenario() const { return scenario_; }
  std::uint64_t seed() const { return seed_; }
  /// Steps taken so far (the index of the next Step).
  int step() const { return step_; }
  /// StepStampNs(dt, step()) [ns].
  std::int64_t stamp_ns() const { return StepStampNs(scenario_.dt, step_); }
  /// [x m, y m, theta rad].
  const Eigen::Vector3d& robot() const { return robot_; }
  const TruthAgents& agents() const { return truth_; }

 private:
  Scenario scenario_;
  std::uint64_t seed_;
  int step_{0};
  Eigen::Vector3d robot_;
  TruthAgents truth_;
};

}  // namespace sigmaplan
