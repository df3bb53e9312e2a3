// Parameters of the risk-aware MPPI planner (docs/ALGORITHM.md §3, §4). SI units.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "planner/global_path.h"
#include "predictor/distance_field.h"

#include "predictor/unscented.h"  // UtParams

namespace sigmaplan {

/// How agents are predicted inside each rollout (docs/ALGORITHM.md §3).
enum class PredictionVariant {
  kEcutAware,      ///< ECUT, mode per sigma point (proposed)
  kEcutMean,       ///< ECUT, mode and velocity from the sigma points' mean
  kEcutUnaware,    ///< ECUT, never attentive
  kMonteCarlo,     ///< K sampled particles per rollout (RA-MPPI inspired)
  kConstVelocity,  ///< mean moves with the estimated velocity
};

/// Parses "ecut-aware", "ecut-mean", "ecut-unaware", "mc-K", "const-velocity".
/// Throws std::invalid_argument with the accepted names otherwise.
struct PredictionConfig;
PredictionConfig ParsePredictionVariant(const std::string& name);
std::string VariantName(const PredictionConfig& config);

struct PredictionConfig {
  PredictionVariant variant{PredictionVariant::kEcutAware};
  int mc_particles{20};             ///< K for kMonteCarlo, > 0
  UtParams ut{};
  bool diagonal_covariance{false};  ///< reference code: keep only the diagonal
  /// const-velocity: position variance growth per step [m²] (per axis).
  double cv_variance_per_step{0.01};
  /// ECUT and Monte Carlo: each agent's nominal velocity u_nom is its
  /// belief's estimated velocity (people walking their own ways; the
  /// hospital case of the authors' code) instead of the model's one
  /// u_nominal for everybody.
  bool nominal_from_belief{false};
  /// > 0: only the K people nearest the robot (re-chosen every iteration)
  /// are predicted; the others stay where their beliefs are, as static
  /// obstacles with their covariance (the hospital case: the paper's 4, the
  /// code's 3). 0: everybody.
  int max_predicted{0};
};

enum class RiskForm {
  kMin,  ///< paper: gamma2 / max(min_p LCB_p, floor)
  kSum,  ///< reference code: sum_p (gamma2 / N) / max(LCB_p, floor)
};

/// Standoffs (docs/ALGORITHM.md, "Beyond the paper"): once the robot has moved
/// less than `distance` over the last `time` seconds while someone within
/// the model's influence radius is held back (walks on along the model's
/// u_nominal at less than `held_back` of its speed), the obstruction term
/// (cost.obstruction_weight) weighs `obstruction_gain` times as much, until
/// `time` seconds after the last such iteration: the robot gets out of the
/// way of people who wait for it while it waits for them. Never with
/// prediction.nominal_from_belief. time 0: off (the paper).
struct StandoffParams {
  double time{0.0};               ///< [s] >= 0
  double distance{0.3};           ///< [m] > 0
  double obstruction_gain{25.0};  ///< >= 1
  double held_back{0.2};          ///< in (0, 1]
};
/// Upper bound of StandoffParams::time / mppi.dt: the planner keeps that many
/// positions.
inline constexpr double kMaxStandoffSteps = 100000.0;

struct CostParams {
  Eigen::Vector2d goal{Eigen::Vector2d::Zero()};  ///< [m]
  double goal_weight{0.2};       ///< gamma1, stage and terminal
  double agent_weight{10.0};     ///< gamma2
  double obstacle_weight{10.0};  ///< gamma3
  double risk_alpha{1.96};       ///< LCB = mu - alpha sigma
  RiskForm risk_form{RiskForm::kMin};
  double robot_radius{0.0};      ///< [m] subtracted from every distance
  double agent_radius{0.0};      ///< [m]
  double barrier_floor{0.01};    ///< [m] denominators floored here
  /// [m] > 0: every barrier w / d becomes w (1 - d/range)² / d: the same
  /// near the body, zero with a zero slope from `range` on. Infinite: the
  /// paper's barriers, which push at any distance (and hold the robot off a
  /// goal with an obstacle or a person a few metres away).
  double barrier_range{std::numeric_limits<double>::infinity()};
  bool obstacle_center_distance{false};  ///< reference variant: centre distance
  double control_weight{0.0};    ///< gamma: weight of v' Sigma^-1 u
  /// delta in (0, 1]: the agent (risk) term of horizon step k (k = 0 the
  /// first predicted step) is weighted delta^k. 1: the paper (undiscounted);
  /// < 1: far, wide forecasts weigh less (the plan is redone every period).
  double risk_discount{1.0};
  /// gamma_o >= 0: every horizon step k also costs gamma_o delta^k times
  /// the sum over people of Obstruction (planner/rollout.h): how much the
  /// robot stands in their way, so that it waits beside a door rather than
  /// in front of it. 0: the paper.
  double obstruction_weight{0.0};
  StandoffParams standoff{};  ///< raises obstruction_weight in a standoff
  /// The goal cost on the distance around the obstacles (planner/goal_field.h)
  /// instead of the straight one. false: the paper.
  bool geodesic_goal{false};
  /// Q_c = gamma1 D instead of gamma1 D²: the same pull at every distance
  /// (a cost to go), so the goal term neither swamps the risk far from the
  /// goal nor fades next to it. false: the paper.
  bool linear_goal{false};
  double geodesic_resolution{0.1};  ///< [m] its grid, > 0
  /// [m] >= 0: obstacles are grown by robot_radius + this for the field (a
  /// gap narrower than twice that is no way through).
  double geodesic_clearance{0.1};
  /// Walls from an occupancy map (null: none): the robot's obstacle
  /// clearance is also map->Distance(p) - robot_radius, and the geodesic goal
  /// goes around them. Shared: every copy of the parameters reads one field.
  std::shared_ptr<const DistanceField> map;
};

enum class RobotKind { kSingleIntegrator, kUnicycle };

/// Arithmetic of the batched rollouts. kFloat: twice the samples per
/// instruction, costs within 1e-4 relative of the reference
/// (docs/PERFORMANCE.md, "Rollout precision"); not with ecut-mean. kDouble:
/// within 1e-9.
enum class RolloutPrecision { kDouble, kFloat };

struct RobotParams {
  RobotKind kind{RobotKind::kSingleIntegrator};
  Eigen::Vector2d u_max{4.0, 4.0};  ///< per-control bound: [m/s, m/s] or [m/s, rad/s]
};

struct MppiParams {
  int samples{500};               ///< M, > 0
  int horizon{40};                ///< H, steps, > 0
  double dt{0.05};                ///< [s]
  double noise_variance{4.0};     ///< Sigma_eps = noise_variance * I
  bool clip_noise{false};         ///< reference code: clip each draw
  double noise_clip{1.0};         ///< bound of the clipped draw
  /// rho in [0, 1): each sample's noise is the AR(1) process
  /// e_k = rho e_{k-1} + sqrt(1 - rho^2) n_k (e_0 = n_0; n_k the white draws
  /// of variance noise_variance): the same variance per step, correlated
  /// over the horizon, so samples reach detours a white draw averages away.
  /// 0: white noise, the paper's sampler.
  double noise_correlation{0.0};
  double lambda{0.03};            ///< temperature (with target_ess > 0: unused)
  /// > 0: the temperature of every iteration is chosen so that the weights'
  /// effective sample size is target_ess * M (raw costs, not normalised);
  /// 0: lambda as given (with normalize_costs, relative to max - min).
  double target_ess{0.0};
  bool normalize_costs{true};     ///< (S - min) / (max - min) before the softmax
  Eigen::Vector2d initial_control{-1.0, -1.0};
  std::uint64_t seed{1};
  int threads{0};                 ///< rollout threads; 0: one per core (RolloutThreads)
  /// Evaluate with the plain reference path instead of the batched one.
  bool reference_evaluator{false};
  RolloutPrecision precision{RolloutPrecision::kDouble};  ///< of the batched path
};

/// Everything the planner needs. Throws std::invalid_argument naming the
/// field if a value is out of range.
struct PlannerParams {
  MppiParams mppi{};
  CostParams cost{};
  RobotParams robot{};
  PredictionConfig prediction{};
  PathFollowingParams path_following{};
};
/// Upper bounds of the sizes a planner accepts: beyond them a typo (M = 1e9)
/// would allocate until the process dies or hang its warm-up.
inline constexpr int kMaxSamples = 1'000'000;
inline constexpr int kMaxHorizon = 1000;
inline constexpr int kMaxThreads = 256;
/// The control samples alone take 16 M H bytes (two doubles per step).
inline constexpr double kMaxSampleBytes = 4.0 * (1u << 30);
void ValidatePlannerParams(const PlannerParams& params);

/// The rollout threads mppi.threads asks for: itself, or with 0 one per
/// hardware thread (at least 1).
int RolloutThreads(const MppiParams& mppi);

}  // namespace sigmaplan
