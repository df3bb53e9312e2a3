// The RViz markers of the planner and the predictor: sampled trajectories are
// the rollouts' own robot trajectories, colours and picks follow the costs,
// and every marker is one RViz draws (frame, stamp, unit quaternion, non-zero
// scale and alpha, lifetime, stable ids after a DELETEALL per namespace).
#include "services/nodes/markers.h"

#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "planner/mppi.h"
#include "planner/robot_model.h"
#include "planner/test/test_problems.h"

namespace sigmaplan::nodes {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Every sample's trajectory equals the robot states RolloutEvaluator rolled
// out for that sample's cost (same recursion, same clipped controls), bit
// for bit, for both robot models; and the costs are those of these samples.
void ExpectTrajectoriesAreTheRollouts(RobotKind kind) {
  testing::Case1Problem problem;
  problem.params.mppi.samples = 24;
  problem.params.mppi.reference_evaluator = true;  // costs bit-equal to the trace's
  problem.params.robot.kind = kind;
  // A nominal beyond the bounds: the samples are clipped, and so must the
  // trajectories be.
  problem.params.mppi.initial_control = {-6.0, 3.0};
  MppiPlanner planner(problem.params, problem.model, problem.obstacles);
  const PlanResult result = planner.Plan(problem.robot, problem.agents);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.message;

  RolloutEvaluator reference(problem.params, problem.model, problem.obstacles);
  reference.SetInput(planner.input());
  const ControlSamples& samples = planner.samples();
  for (int m = 0; m < problem.params.mppi.samples; ++m) {
    RolloutTrace trace;
    const double cost = reference.EvaluateSample(samples, m, &trace, nullptr);
    EXPECT_EQ(cost, planner.costs()[m]) << "sample " << m;
    const std::vector<Eigen::Vector3d> x =
        SampleTrajectory(kind, problem.params.mppi.dt, planner.input().robot, samples, m);
    ASSERT_EQ(x.size(), trace.robot.size());
    for (size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k], trace.robot[k]) << "sample " << m << " step " << k;
    }
  }
}

TEST(SampleTrajectory, IsTheRolloutsRobotTrajectorySingleIntegrator) {
  ExpectTrajectoriesAreTheRollouts(RobotKind::kSingleIntegrator);
}

TEST(SampleTrajectory, IsTheRolloutsRobotTrajectoryUnicycle) {
  ExpectTrajectoriesAreTheRollouts(RobotKind::kUnicycle);
}

// Manufactured: constant controls give a straight line (single integrator)
// and a straight line along the heading (unicycle, omega = 0).
TEST(SampleTrajectory, ConstantControlsGiveStraightLines) {
  ControlSamples s;
  s.ux = Eigen::ArrayXXd::Constant(2, 4, 0.5);
  s.uy = Eigen::ArrayXXd::Constant(2, 4, -0.25);
  s.uy.row(1).setZero();
  const auto si = SampleTrajectory(RobotKind::kSingleIntegrator, 0.1, {1.0, 2.0, 0.3}, s, 0);
  ASSERT_EQ(si.size(), 5u);
  for (int k = 0; k <= 4; ++k) {
    EXPECT_NEAR(si[k].x(), 1.0 + 0.05 * k, 1e-15);
    EXPECT_NEAR(si[k].y(), 2.0 - 0.025 * k, 1e-15);
    EXPECT_EQ(si[k].z(), 0.3);
  }
  const auto uni = SampleTrajectory(RobotKind::kUnicycle, 0.1, {0.0, 0.0, M_PI / 2}, s, 1);
  for (int k = 0; k <= 4; ++k) {
    EXPECT_NEAR(uni[k].x(), 0.0, 1e-15);
    EXPECT_NEAR(uni[k].y(), 0.05 * k, 1e-15);
    EXPECT_EQ(uni[k].z(), M_PI / 2);
  }
}

TEST(CostColour, GreenToYellowToRedClampedNanGrey) {
  using C = std::array<float, 4>;
  EXPECT_EQ(CostColour(0.0, 0.7f), (C{0.0f, 1.0f, 0.0f, 0.7f}));
  EXPECT_EQ(CostColour(0.5, 0.7f), (C{1.0f, 1.0f, 0.0f, 0.7f}));
  EXPECT_EQ(CostColour(1.0, 0.7f), (C{1.0f, 0.0f, 0.0f, 0.7f}));
  EXPECT_EQ(CostColour(0.25, 1.0f), (C{0.5f, 1.0f, 0.0f, 1.0f}));
  EXPECT_EQ(CostColour(-3.0, 1.0f), CostColour(0.0, 1.0f));
  EXPECT_EQ(CostColour(7.0, 1.0f), CostColour(1.0, 1.0f));
  EXPECT_EQ(CostColour(kNan, 1.0f), (C{0.5f, 0.5f, 0.5f, 1.0f}));
}

TEST(PickSamplesByCost, EvenlySpacedRanksOfTheFiniteCosts) {
  //                          0    1     2    3    4     5    6    7
  const std::vector<double> c{5.0, kNan, 1.0, 9.0, kInf, 3.0, 7.0, -kInf};
  // Finite, by cost: 2 (1), 5 (3), 0 (5), 6 (7), 3 (9).
  EXPECT_EQ(PickSamplesByCost(c, 3), (std::vector<int>{2, 0, 3}));
  EXPECT_EQ(PickSamplesByCost(c, 2), (std::vector<int>{2, 3}));
  EXPECT_EQ(PickSamplesByCost(c, 1), (std::vector<int>{2}));
  EXPECT_EQ(PickSamplesByCost(c, 5), (std::vector<int>{2, 5, 0, 6, 3}));
  EXPECT_EQ(PickSamplesByCost(c, 50), (std::vector<int>{2, 5, 0, 6, 3}));
  EXPECT_TRUE(PickSamplesByCost(c, 0).empty());
  EXPECT_TRUE(PickSamplesByCost({kNan, kInf}, 3).empty());
  // Ties keep the index order.
  EXPECT_EQ(PickSamplesByCost({2.0, 1.0, 1.0, 2.0}, 4), (std::vector<int>{1, 2, 0, 3}));
}

// What RViz needs of every marker of an array.
void ExpectDrawable(const msgs::MarkerArray& array, const msgs::Header& header,
                    std::int64_t lifetime_ns) {
  std::set<std::pair<std::string, std::int32_t>> ids;
  for (const msgs::Marker& m : array.markers) {
    EXPECT_EQ(m.header.frame_id, header.frame_id);
    EXPECT_EQ(m.header.stamp_ns, header.stamp_ns);
    EXPECT_FALSE(m.ns.empty());
    if (m.action == msgs::Marker::kDeleteAll) continue;
    EXPECT_EQ(m.action, msgs::Marker::kAdd);
    EXPECT_TRUE(ids.insert({m.ns, m.id}).second) << m.ns << " " << m.id << " twice";
    EXPECT_EQ(m.yaw, 0.0);  // identity orientation: quaternion (0, 0, 0, 1)
    EXPECT_EQ(m.position, Eigen::Vector3d::Zero());
    EXPECT_GT(m.scale.x(), 0.0);
    if (m.type == msgs::Marker::kSphereList) {
      EXPECT_GT(m.scale.y(), 0.0);
      EXPECT_GT(m.scale.z(), 0.0);
    }
    EXPECT_GT(m.color[3], 0.0f);
    EXPECT_EQ(m.lifetime_ns, lifetime_ns);
    EXPECT_GE(m.points.size(), m.type == msgs::Marker::kLineStrip ? 2u : 1u);
    for (const Eigen::Vector3d& p : m.points) EXPECT_TRUE(p.allFinite());
  }
}

TEST(SampleMarkers, CheapestGreenDearestRedChosenPlanOnTop) {
  testing::Case1Problem problem;
  problem.params.mppi.samples = 40;
  MppiPlanner planner(problem.params, problem.model, problem.obstacles);
  const PlanResult result = planner.Plan(problem.robot, problem.agents);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.message;
  const int horizon = problem.params.mppi.horizon;
  Eigen::Matrix3Xd plan(3, horizon + 1);
  plan.col(0) = problem.robot;
  for (int k = 0; k < horizon; ++k) {
    plan.col(k + 1) =
        RobotStep(RobotKind::kSingleIntegrator, plan.col(k),
                  ClipControl(problem.params.robot, result.plan.col(k)), problem.params.mppi.dt);
  }
  SampleMarkerOptions options;
  options.count = 10;
  const msgs::Header header{123'000'000'000, "map"};
  const msgs::MarkerArray array =
      SampleMarkers(header, RobotKind::kSingleIntegrator, problem.params.mppi.dt,
                    planner.input().robot, planner.samples(), planner.costs(), plan, options);
  ExpectDrawable(array, header, options.lifetime_ns);

  ASSERT_EQ(array.markers.size(), 2u + 10u + 1u);
  EXPECT_EQ(array.markers[0].action, msgs::Marker::kDeleteAll);
  EXPECT_EQ(array.markers[0].ns, kSampledNamespace);
  EXPECT_EQ(array.markers[1].action, msgs::Marker::kDeleteAll);
  EXPECT_EQ(array.markers[1].ns, kChosenPlanNamespace);
  const std::vector<int> picked = PickSamplesByCost(planner.costs(), 10);
  for (int i = 0; i < 10; ++i) {
    const msgs::Marker& m = array.markers[2 + i];
    EXPECT_EQ(m.ns, kSampledNamespace);
    EXPECT_EQ(m.id, i);
    EXPECT_EQ(m.type, msgs::Marker::kLineStrip);
    const auto x = SampleTrajectory(RobotKind::kSingleIntegrator, problem.params.mppi.dt,
                                    planner.input().robot, planner.samples(), picked[i]);
    ASSERT_EQ(m.points.size(), x.size());
    for (size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(m.points[k], Eigen::Vector3d(x[k].x(), x[k].y(), 0.0));
    }
  }
  EXPECT_EQ(array.markers[2].color, CostColour(0.0, options.alpha));   // the cheapest
  EXPECT_EQ(array.markers[11].color, CostColour(1.0, options.alpha));  // the dearest
  const msgs::Marker& chosen = array.markers.back();
  EXPECT_EQ(chosen.ns, kChosenPlanNamespace);
  EXPECT_EQ(chosen.id, 0);
  ASSERT_EQ(chosen.points.size(), static_cast<size_t>(horizon + 1));
  EXPECT_EQ(chosen.points.front(), Eigen::Vector3d(problem.robot.x(), problem.robot.y(), 0.01));
  EXPECT_GT(chosen.scale.x(), options.line_width);
}

TEST(SampleMarkers, EqualCostsAreGreenNonFiniteAreLeftOut) {
  ControlSamples s;
  s.ux = Eigen::ArrayXXd::Constant(4, 3, 1.0);
  s.uy = Eigen::ArrayXXd::Zero(4, 3);
  SampleMarkerOptions options;
  options.count = 30;
  const msgs::MarkerArray array =
      SampleMarkers({0, "map"}, RobotKind::kSingleIntegrator, 0.1, Eigen::Vector3d::Zero(), s,
                    {2.0, kNan, 2.0, kInf}, Eigen::Matrix3Xd(3, 0), options);
  ASSERT_EQ(array.markers.size(), 2u + 2u);  // no chosen plan given
  EXPECT_EQ(array.markers[2].color, CostColour(0.0, options.alpha));
  EXPECT_EQ(array.markers[3].color, CostColour(0.0, options.alpha));
  options.count = 0;
  EXPECT_EQ(SampleMarkers({0, "map"}, RobotKind::kSingleIntegrator, 0.1, Eigen::Vector3d::Zero(), s,
                          {1.0, 2.0, 3.0, 4.0}, Eigen::Matrix3Xd(3, 0), options)
                .markers.size(),
            2u);
}

// Every outline point x satisfies (x - mean)' cov^-1 (x - mean) = sigmas².
TEST(CovarianceEllipse, PointsOnTheTwoSigmaEllipseClosed) {
  const Eigen::Vector2d mean(1.0, -2.0);
  Eigen::Matrix2d cov;
  cov << 0.5, 0.2, 0.2, 0.3;
  const auto outline = CovarianceEllipse(mean, cov, 2.0, 24);
  ASSERT_EQ(outline.size(), 25u);
  EXPECT_EQ(outline.front(), outline.back());
  for (const Eigen::Vector3d& p : outline) {
    const Eigen::Vector2d d = p.head<2>() - mean;
    EXPECT_NEAR(d.dot(cov.inverse() * d), 4.0, 1e-12);
    EXPECT_EQ(p.z(), 0.0);
  }
  // Semi-axes 2 sqrt(4) = 4 and 2 sqrt(1) = 2 of a diagonal covariance.
  const auto diag = CovarianceEllipse(Eigen::Vector2d::Zero(),
                                      Eigen::Matrix2d(Eigen::Vector2d(4.0, 1.0).asDiagonal()));
  double max_x = 0.0, max_y = 0.0;
  for (const Eigen::Vector3d& p : diag) {
    max_x = std::max(max_x, std::abs(p.x()));
    max_y = std::max(max_y, std::abs(p.y()));
  }
  EXPECT_NEAR(max_x, 4.0, 1e-12);
  EXPECT_NEAR(max_y, 2.0, 1e-12);
}

msgs::AgentForecast Forecast(int agents, int steps, bool sigma_points) {
  msgs::AgentForecast f;
  for (int a = 0; a < agents; ++a) {
    msgs::AgentPrediction p;
    p.id = static_cast<std::uint32_t>(a);
    for (int k = 0; k < steps; ++k) {
      msgs::ForecastStep s;
      s.mean = {a + 0.1 * k, -0.05 * k};
      s.covariance = (0.01 + 0.001 * k) * Eigen::Matrix2d::Identity();
      if (sigma_points) {
        for (int i = 0; i < 5; ++i) s.sigma_points.push_back(s.mean + Eigen::Vector2d(0.01 * i, 0));
      }
      p.steps.push_back(s);
    }
    f.agents.push_back(p);
  }
  return f;
}

TEST(ForecastMarkers, EllipseAndSigmaPointsEveryTenthStepStableIds) {
  const msgs::Header header{5, "map"};
  const msgs::MarkerArray array = ForecastMarkers(header, Forecast(2, 40, true), 10, 1'000'000'000);
  ExpectDrawable(array, header, 1'000'000'000);
  // Two DELETEALLs, then per agent steps 9, 19, 29, 39: an ellipse and a sphere list each.
  ASSERT_EQ(array.markers.size(), 2u + 2u * 4u * 2u);
  EXPECT_EQ(array.markers[0].ns, kEllipseNamespace);
  EXPECT_EQ(array.markers[0].action, msgs::Marker::kDeleteAll);
  EXPECT_EQ(array.markers[1].ns, kSigmaPointNamespace);
  EXPECT_EQ(array.markers[1].action, msgs::Marker::kDeleteAll);
  const msgs::Marker& ellipse = array.markers[2];
  EXPECT_EQ(ellipse.ns, kEllipseNamespace);
  EXPECT_EQ(ellipse.type, msgs::Marker::kLineStrip);
  EXPECT_EQ(ellipse.id, 9);
  const msgs::Marker& points = array.markers[3];
  EXPECT_EQ(points.ns, kSigmaPointNamespace);
  EXPECT_EQ(points.type, msgs::Marker::kSphereList);
  EXPECT_EQ(points.id, 9);
  EXPECT_EQ(points.points.size(), 5u);
  EXPECT_EQ(array.markers.back().id, 40 + 39);  // agent 1, step 39
}

TEST(ForecastMarkers, NoSigmaPointsNoSphereListsNonFiniteStepsSkipped) {
  msgs::AgentForecast f = Forecast(1, 20, false);
  f.agents[0].steps[9].covariance(0, 0) = kNan;
  const msgs::MarkerArray array = ForecastMarkers({0, "map"}, f, 10, 0);
  ASSERT_EQ(array.markers.size(), 2u + 1u);  // only the ellipse of step 19
  EXPECT_EQ(array.markers[2].id, 19);
  EXPECT_EQ(array.markers[2].type, msgs::Marker::kLineStrip);
}

}  // namespace
}  // namespace sigmaplan::nodes
