// RViz markers of the planner and the predictor workers: the sampled robot
// trajectories of an MPPI iteration coloured by cost, the chosen plan, and
// the forecast ellipses with their sigma points (docs/ROS2.md, "Topics,
// types and QoS").
// Pure functions of the planner's data, so the maths is unit-tested here and
// the processes only publish.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "planner/params.h"
#include "planner/rollout.h"
#include "services/transport/messages.h"

namespace sigmaplan::nodes {

/// Robot states x_0..x_H of sample m: x_0 = start and x_{k+1} =
/// RobotStep(kind, x_k, u^m_k, dt), with u^m_k = samples.At(m, k) as
/// SampleControls drew it (already clipped to the robot's bounds). This is the
/// recursion RolloutEvaluator::EvaluateSample rolls the robot with, so the
/// trajectory drawn is the one the sample's cost was computed on.
std::vector<Eigen::Vector3d> SampleTrajectory(RobotKind kind, double dt,
                                              const Eigen::Vector3d& start,
                                              const ControlSamples& samples, int m);

/// RGBA of a normalised cost t (clamped to [0, 1]): green (0, 1, 0) at 0,
/// yellow at 0.5, red (1, 0, 0) at 1; NaN gives grey.
std::array<float, 4> CostColour(double t, float alpha);

/// At most `count` samples with a finite cost, at evenly spaced ranks of the
/// cost order (ties by index): the cheapest and the most expensive are
/// always included when count >= 2. Cheapest first. Non-finite costs (weight
/// 0 in the update) are never picked.
std::vector<int> PickSamplesByCost(const std::vector<double>& costs, int count);

struct SampleMarkerOptions {
  int count{30};                            ///< sampled trajectories drawn, >= 0
  double line_width{0.01};                  ///< [m] of a sampled trajectory
  double plan_width{0.04};                  ///< [m] of the chosen plan
  float alpha{0.7f};                        ///< of the sampled trajectories
  std::int64_t lifetime_ns{1'000'000'000};  ///< RViz drops them after this
};

/// The planner's marker namespaces.
inline constexpr const char* kSampledNamespace = "sampled_trajectories";
inline constexpr const char* kChosenPlanNamespace = "chosen_plan";

/// One iteration's MarkerArray: a DELETEALL per namespace (so strips of an
/// earlier, larger array vanish), then PickSamplesByCost(costs, count) as
/// LINE_STRIPs in namespace kSampledNamespace (id = rank among the drawn
/// ones, 0 the cheapest), coloured by CostColour((S - min) / (max - min)) over
/// the iteration's finite costs (0 when they are all equal), and the chosen
/// plan's states as one blue LINE_STRIP (kChosenPlanNamespace, id 0) 1 cm
/// above them. Every marker carries `header`, a unit quaternion and the
/// lifetime of `options`.
msgs::MarkerArray SampleMarkers(const msgs::Header& header, RobotKind kind, double dt,
                                const Eigen::Vector3d& start, const ControlSamples& samples,
                                const std::vector<double>& costs,
                                const Eigen::Matrix3Xd& plan_states,
                                const SampleMarkerOptions& options);

/// The predictor's marker namespaces.
inline constexpr const char* kEllipseNamespace = "forecast_ellipses";
inline constexpr const char* kSigmaPointNamespace = "forecast_sigma_points";

/// RViz view of a forecast: a DELETEALL per namespace, then for every agent a
/// and every `every`-th step k (k = every - 1, 2 every - 1, ...: 0.5, 1.0, ...
/// s ahead at dt 0.05 and every 10) the 2-sigma ellipse of the step's
/// covariance as an orange LINE_STRIP (kEllipseNamespace) and its sigma
/// points as a purple SPHERE_LIST (kSigmaPointNamespace, omitted when the
/// step has none, as for Monte Carlo prediction), both with id a * H' + k,
/// H' the longest agent's step count (stable ids: one per agent and step).
msgs::MarkerArray ForecastMarkers(const msgs::Header& header, const msgs::AgentForecast& forecast,
                                  int every, std::int64_t lifetime_ns);

/// Outline of the `sigmas`-sigma ellipse of a 2x2 covariance around `mean`:
/// points + 1 points (closed: the last equals the first), z = 0. The
/// covariance is symmetrised and negative eigenvalues are taken as 0.
std::vector<Eigen::Vector3d> CovarianceEllipse(const Eigen::Vector2d& mean,
                                               const Eigen::Matrix2d& cov, double sigmas = 2.0,
                                               int points = 24);

}  // namespace sigmaplan::nodes
