// One closed-loop episode: planner + ground-truth agents + metrics.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "predictor/ecut.h"
#include "simulator/scenario.h"
#include "simulator/world.h"

namespace sigmaplan {

/// What happened at one step (after applying the command of that step).
struct StepMetrics {
  int step{0};
  double time{0.0};                      ///< [s] after the step
  Eigen::Vector3d robot{Eigen::Vector3d::Zero()};  ///< robot state after the step
  Eigen::Vector2d command{Eigen::Vector2d::Zero()};  ///< applied control
  std::vector<Eigen::Vector2d> agents;   ///< true positions of the people present after the step
  std::vector<std::uint32_t> agent_ids;  ///< their indices in the scenario
  double stage_cost{0.0};   ///< Q_c + Q_h of the true state (agents as points)
  double stage_qc{0.0};     ///< Q_c alone
  double cumulative_cost{0.0};
  double cumulative_qc{0.0};
  double min_agent_distance{0.0};     ///< [m] centre to centre
  /// [m] between the bodies: min over the people of the centre distance
  /// minus cost.robot_radius and their radius (PersonRadius); negative: a
  /// contact (bodies overlap); inf if nobody is there.
  double min_agent_clearance{0.0};
  double min_obstacle_distance{0.0};  ///< [m] to the boundary (negative inside)
  double planner_ms{0.0};             ///< wall time of the planner call
  double predicted_min_lcb{0.0};      ///< planner's LCB along its chosen plan [m]
};

/// Distances [m] below which a step counts as a violation in the summaries.
inline constexpr std::array<double, 3> kViolationThresholds{0.0, 0.25, 0.5};

struct EpisodeSummary {
  bool goal_reached{false};
  double time_to_goal{0.0};  ///< [s]; valid when goal_reached
  double min_agent_distance{0.0};
  double min_agent_clearance{0.0};  ///< [m] the steps' smallest StepMetrics::min_agent_clearance
  /// Steps with a contact: some person's body overlaps the robot's
  /// (min_agent_clearance < 0, each person with their own radius).
  int contact_steps{0};
  /// Of them, those before the goal was first reached (all of them if it
  /// never was): the robot's doing, where a contact after the goal can be
  /// a person walking into the robot parked at it.
  int contact_steps_before_goal{0};
  double min_obstacle_distance{0.0};
  /// Steps whose agent (obstacle) distance is below kViolationThresholds[i].
  std::array<int, 3> agent_steps_below{};
  std::array<int, 3> obstacle_steps_below{};
  double cumulative_cost{0.0};
  double cumulative_qc{0.0};
  double mean_planner_ms{0.0};
  double max_planner_ms{0.0};
};

struct EpisodeOptions {
  PredictionConfig prediction{};   ///< variant to plan with
  std::uint64_t seed{1};           ///< drives planner samples and agent noise
  /// Record what the planner foresaw at every step (EpisodeResult::forecasts,
  /// for animations), with `recorded_samples` of the M sampled trajectories.
  /// Off, nothing of it is computed; on or off, the episode is the same.
  bool record_forecasts{false};
  int recorded_samples{20};
};

/// What the planner foresaw at one step, from the state it planned on.
struct StepForecast {
  /// The true positions of the people present then (scenario indices).
  std::vector<std::uint32_t> truth_ids;
  std::vector<Eigen::Vector2d> truth;
  /// Robot positions along the plan it chose (its first control the one
  /// applied), 2 x (H + 1) from the robot's position; its cost.
  Eigen::Matrix2Xd plan;
  double plan_cost{0.0};
  /// The people it predicted (all, or the nearest prediction.max_predicted)
  /// by tracker id, and their moments along the plan: moments[k][i] for
  /// person predicted_ids[i] at horizon step k = 0..H (0: the belief).
  std::vector<std::uint32_t> predicted_ids;
  std::vector<std::vector<AgentMoments>> moments;
  /// Sampled trajectories (none at a step that ran no MPPI iteration):
  /// indices evenly spread over [0, M), their costs S_m, their weights (of
  /// all M summing to 1) and robot positions, 2 x (H + 1) each.
  std::vector<int> sample_index;
  std::vector<double> sample_cost;
  std::vector<double> sample_weight;
  std::vector<Eigen::Matrix2Xd> samples;
};

struct EpisodeResult {
  std::vector<StepMetrics> steps;
  EpisodeSummary summary;
  std::vector<Circle> obstacles;
  Eigen::Vector2d goal{Eigen::Vector2d::Zero()};
  /// With path_following: the grid path followed (empty if none was made,
  /// and then path_error says why).
  std::vector<Eigen::Vector2d> path;
  std::string path_error;
  /// Per step, with EpisodeOptions::record_forecasts (else empty).
  std::vector<StepForecast> forecasts;
};

/// An empty result for `scenario` (minimum distances at +inf).
EpisodeResult StartEpisode(const Scenario& scenario);

/// Appends the step `world` has just taken (applied command u) with its
/// metrics to *result and updates the summary; returns the new step.
const StepMetrics& RecordStep(const World& world, const Eigen::Vector2d& u, double planner_ms,
                              double predicted_min_lcb, EpisodeResult* result);

/// Runs one episode: every step, the World's detections go through an
/// AgentTracker (scenario.tracker) at stamp StepStampNs(dt, step), its
/// beliefs to the planner, and the planner's command to World::Step.
/// `on_step` (optional) sees each step as it happens.
/// Throws std::invalid_argument for an invalid scenario.
EpisodeResult RunEpisode(const Scenario& scenario, const EpisodeOptions& options,
                         const std::function<void(const StepMetrics&)>& on_step = {});

}  // namespace sigmaplan
