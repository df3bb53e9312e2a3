// A scenario: world, robot task, agents, planner and ground truth (docs/ALGORITHM.md §5).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/goal_checker.h"
#include "planner/params.h"
#include "planner/rollout.h"
#include "predictor/agent_model.h"
#include "predictor/agent_tracker.h"
#include "predictor/walls.h"

namespace sigmaplan {

/// [m] A person within this distance of their next waypoint heads for the one after.
inline constexpr double kWaypointReached = 0.3;
/// Most waypoints of one person's route.
inline constexpr int kMaxRoutePoints = 10000;

/// One ground-truth person: where they start and which way they want to go.
struct AgentStart {
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};  ///< true start [m]
  /// Waypoints [m] walked in order; empty: truth.model.u_nominal's direction.
  std::vector<Eigen::Vector2d> route;
  bool loop{false};  ///< after the last waypoint the first again; else stop at it
  /// [m/s] desired walking speed, >= 0; unset: |truth.model.u_nominal|.
  std::optional<double> speed;
  /// [s] >= 0: appears at `position` at this time; before it the person is
  /// not there (not detected, exerts no force, not in the metrics).
  double enter_time{0.0};
  /// This person's modes, replacing truth.model.modes (potential-field truth only).
  std::optional<std::vector<Mode>> modes;
  /// [m] > 0: this person's body radius (their contacts with the robot, and
  /// the planner's belief in the in-process episode); unset:
  /// planner.cost.agent_radius (PersonRadius).
  std::optional<double> radius;
};

/// Social-force agents (Helbing & Molnar 1995) with circular potentials: a
/// model-mismatch option for the ground truth (docs/ALGORITHM.md §5; values of §6).
struct SocialForceParams {
  double relaxation_time{0.5};     ///< tau [s] to reach the desired velocity
  double max_speed_factor{1.5};    ///< speed <= factor * |desired velocity|
  double agent_strength{2.1};      ///< V0 [m²/s²]: others and the robot push with (V0/sigma) e^(-d/sigma)
  double agent_range{0.3};         ///< sigma [m]
  double obstacle_strength{10.0};  ///< U0 [m²/s²]: (U0/R) e^(-h/R), h to the boundary
  double obstacle_range{0.2};      ///< R [m]
};

/// Ground-truth agents. By default the docs/ALGORITHM.md §1 model with its
/// own parameters (`model`: gains, noise, repulsion may differ from the
/// planner's). With `social_force`, agents accelerate towards
/// model.u_nominal (the desired velocity) under social forces, with model's
/// velocity noise on top.
struct TruthParams {
  AgentModelParams model{};
  bool social_force{false};
  SocialForceParams force{};
};

/// The people detector of the simulated world (simulator/world.h).
struct SensorParams {
  /// Std of the zero-mean Gaussian noise added to each detected position, per
  /// axis [m], >= 0. 0 (the paper): detections are the true positions.
  double position_std{0.0};
};

struct Scenario {
  std::string name;
  double dt{0.05};                 ///< [s] simulation and planning step
  int episode_steps{70};           ///< steps per episode
  Eigen::Vector3d robot_start{2.7, 1.3, 0.0};  ///< [x m, y m, theta rad]
  GoalCheckerParams goal_checker{};  ///< when the robot has arrived (and stops)
  std::vector<Circle> obstacles;
  /// The world's walls and map file as the scenario file names them (the
  /// map's path resolved against the file's folder; empty: none). The
  /// planner sees both through planner.cost.map; these are for drawing.
  std::vector<Wall> walls;
  std::string map_file;
  /// The occupancy grid planner.cost.map was built from (the map file's, or
  /// one around the walls, with the walls drawn in); null: none. The
  /// simulator publishes it on `map`.
  std::shared_ptr<const OccupancyGrid> grid;
  std::vector<AgentStart> agents;
  AgentModelParams predictor_model{};  ///< what the planner believes
  TruthParams truth{};                 ///< how the agents really move
  PlannerParams planner{};
  SensorParams sensor{};               ///< how the people are detected
  /// Detections to the planner's beliefs. The default, kDirect with
  /// belief_variance 0.05, is the paper's observation model
  /// (docs/ALGORITHM.md §5): mean = observed position, covariance = 0.05 I
  /// [m²], finite-difference velocity.
  TrackerParams tracker{};
};

/// Person a's body radius [m]: their own, else planner.cost.agent_radius.
inline double PersonRadius(const Scenario& scenario, const AgentStart& a) {
  return a.radius ? *a.radius : scenario.planner.cost.agent_radius;
}

/// The built-in case-1 scenario with the paper's values.
Scenario Case1PaperScenario();

/// Beliefs as the tracker gives them at the start: each agent at its start,
/// with the tracker's belief variance, the nominal velocity and their
/// radius (PersonRadius).
std::vector<AgentBelief> StartBeliefs(const Scenario& scenario);

/// An MPPI iteration's input at the scenario's start (iteration 0): what a
/// real-time process evaluates once before its first period, so that the
/// first one does not pay first-use costs.
RolloutInput StartInput(const Scenario& scenario);

/// Throws std::invalid_argument naming the field if a value is out of range.
void ValidateScenario(const Scenario& scenario);

}  // namespace sigmaplan
