#include "services/nodes/markers.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "planner/mppi.h"
#include "planner/robot_model.h"

namespace sigmaplan::nodes {
namespace {

msgs::Marker DeleteAll(const msgs::Header& header, const char* ns) {
  // RViz 2 Humble's DELETEALL clears the whole display; one per namespace
  // also covers viewers that clear only the marker's namespace.
  msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.action = msgs::Marker::kDeleteAll;
  return m;
}

msgs::Marker Strip(const msgs::Header& header, const char* ns, std::int32_t id, std::int32_t type,
                   double width, std::int64_t lifetime_ns) {
  msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = msgs::Marker::kAdd;
  m.yaw = 0.0;  // identity pose: a unit quaternion on the wire
  m.scale = {width, width, width};
  m.lifetime_ns = lifetime_ns;
  return m;
}

}  // namespace

std::vector<Eigen::Vector3d> SampleTrajectory(RobotKind kind, double dt,
                                              const Eigen::Vector3d& start,
                                              const ControlSamples& samples, int m) {
  const auto horizon = static_cast<int>(samples.ux.cols());
  std::vector<Eigen::Vector3d> states;
  states.reserve(horizon + 1);
  states.push_back(start);
  for (int k = 0; k < horizon; ++k)
    states.push_back(RobotStep(kind, states.back(), samples.At(m, k), dt));
  return states;
}

std::array<float, 4> CostColour(double t, float alpha) {
  if (std::isnan(t)) return {0.5f, 0.5f, 0.5f, alpha};
  const double c = std::clamp(t, 0.0, 1.0);
  return {static_cast<float>(std::min(1.0, 2.0 * c)),
          static_cast<float>(std::min(1.0, 2.0 * (1.0 - c))), 0.0f, alpha};
}

std::vector<int> PickSamplesByCost(const std::vector<double>& costs, int count) {
  std::vector<int> finite;
  for (size_t m = 0; m < costs.size(); ++m) {
    if (std::isfinite(costs[m])) finite.push_back(static_cast<int>(m));
  }
  std::stable_sort(finite.begin(), finite.end(), [&](int a, int b) { return costs[a] < costs[b]; });
  const int n = static_cast<int>(finite.size());
  if (count <= 0 || n == 0) return {};
  if (count >= n) return finite;
  std::vector<int> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    // Ranks round(i (n - 1) / (count - 1)): strictly increasing for count <= n.
    const long rank = count == 1 ? 0 : std::lround(static_cast<double>(i) * (n - 1) / (count - 1));
    out.push_back(finite[rank]);
  }
  return out;
}

msgs::MarkerArray SampleMarkers(const msgs::Header& header, RobotKind kind, double dt,
                                const Eigen::Vector3d& start, const ControlSamples& samples,
                                const std::vector<double>& costs,
                                const Eigen::Matrix3Xd& plan_states,
                                const SampleMarkerOptions& options) {
  msgs::MarkerArray out;
  out.markers.push_back(DeleteAll(header, kSampledNamespace));
  out.markers.push_back(DeleteAll(header, kChosenPlanNamespace));
  const auto [lo, hi] = FiniteRange(costs);
  const std::vector<int> picked = PickSamplesByCost(costs, options.count);
  for (size_t i = 0; i < picked.size(); ++i) {
    const int m = picked[i];
    msgs::Marker strip = Strip(header, kSampledNamespace, static_cast<std::int32_t>(i),
                               msgs::Marker::kLineStrip, options.line_width, options.lifetime_ns);
    strip.color = CostColour(hi > lo ? (costs[m] - lo) / (hi - lo) : 0.0, options.alpha);
    for (const Eigen::Vector3d& x : SampleTrajectory(kind, dt, start, samples, m)) {
      strip.points.emplace_back(x.x(), x.y(), 0.0);
    }
    out.markers.push_back(std::move(strip));
  }
  if (plan_states.cols() >= 2) {
    msgs::Marker plan = Strip(header, kChosenPlanNamespace, 0, msgs::Marker::kLineStrip,
                              options.plan_width, options.lifetime_ns);
    plan.color = {0.1f, 0.3f, 1.0f, 1.0f};
    for (Eigen::Index k = 0; k < plan_states.cols(); ++k) {
      plan.points.emplace_back(plan_states(0, k), plan_states(1, k), 0.01);
    }
    out.markers.push_back(std::move(plan));
  }
  return out;
}

msgs::MarkerArray ForecastMarkers(const msgs::Header& header, const msgs::AgentForecast& forecast,
                                  int every, std::int64_t lifetime_ns) {
  msgs::MarkerArray out;
  out.markers.push_back(DeleteAll(header, kEllipseNamespace));
  out.markers.push_back(DeleteAll(header, kSigmaPointNamespace));
  if (every <= 0) return out;
  size_t steps = 0;
  for (const msgs::AgentPrediction& p : forecast.agents) steps = std::max(steps, p.steps.size());
  for (size_t a = 0; a < forecast.agents.size(); ++a) {
    const std::vector<msgs::ForecastStep>& s = forecast.agents[a].steps;
    for (size_t k = every - 1; k < s.size(); k += every) {
      if (!s[k].mean.allFinite() || !s[k].covariance.allFinite()) continue;  // RViz refuses NaN
      const auto id = static_cast<std::int32_t>(a * steps + k);
      msgs::Marker ellipse =
          Strip(header, kEllipseNamespace, id, msgs::Marker::kLineStrip, 0.02, lifetime_ns);
      ellipse.color = {1.0f, 0.4f, 0.0f, 0.8f};
      ellipse.points = CovarianceEllipse(s[k].mean, s[k].covariance);
      out.markers.push_back(std::move(ellipse));
      if (s[k].sigma_points.empty()) continue;
      msgs::Marker points =
          Strip(header, kSigmaPointNamespace, id, msgs::Marker::kSphereList, 0.05, lifetime_ns);
      points.color = {0.8f, 0.0f, 0.8f, 1.0f};
      for (const Eigen::Vector2d& p : s[k].sigma_points)
        points.points.emplace_back(p.x(), p.y(), 0.0);
      out.markers.push_back(std::move(points));
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> CovarianceEllipse(const Eigen::Vector2d& mean,
                                               const Eigen::Matrix2d& cov, double sigmas,
                                               int points) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (cov + cov.transpose()));
  const Eigen::Matrix2d axes =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points + 1);
  for (int i = 0; i <= points; ++i) {
    const double a = 2.0 * M_PI * (i % points) / points;
    const Eigen::Vector2d p = mean + sigmas * axes * Eigen::Vector2d(std::cos(a), std::sin(a));
    out.emplace_back(p.x(), p.y(), 0.0);
  }
  return out;
}

}  // namespace sigmaplan::nodes
