#include "planner/rollout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <tuple>

#include "planner/rollout_batch.h"
#include "planner/test/test_problems.h"
#include "predictor/test/test_maps.h"

namespace sigmaplan {
namespace {

using testing::Case1Problem;
using testing::MakeSamples;

// A late belief carried forward: the const-velocity forecast, to a fraction
// of a step; a whole number of steps is ConstVelocityMoments' forecast.
TEST(PredictedBelief, ConstVelocityToAFractionOfAStep) {
  constexpr double kTol = 1e-15;
  AgentBelief b;
  b.mean = {1.0, -2.0};
  b.velocity = {0.5, 1.5};
  b.cov << 0.2, 0.05, 0.05, 0.1;
  PredictionConfig prediction;
  prediction.cv_variance_per_step = 0.01;
  const double dt = 0.05;
  const AgentBelief p = PredictedBelief(b, 0.075, dt, prediction);  // 1.5 steps
  EXPECT_NEAR(p.mean.x(), 1.0 + 0.075 * 0.5, kTol);
  EXPECT_NEAR(p.mean.y(), -2.0 + 0.075 * 1.5, kTol);
  EXPECT_NEAR(p.cov(0, 0), 0.2 + 1.5 * 0.01, kTol);
  EXPECT_NEAR(p.cov(1, 1), 0.1 + 1.5 * 0.01, kTol);
  EXPECT_NEAR(p.cov(0, 1), 0.05, kTol);
  EXPECT_EQ(p.velocity, b.velocity);
  const AgentBelief two = PredictedBelief(b, 2 * dt, dt, prediction);
  const AgentMoments m = ConstVelocityMoments(b, 2, dt, prediction);
  EXPECT_LT((two.mean - m.mean).norm(), kTol);
  EXPECT_LT((two.cov - m.cov).norm(), kTol);
}

TEST(DistanceLcb, WeightedMeanMinusAlphaStd) {
  CostParams cost;
  cost.risk_alpha = 2.0;
  cost.robot_radius = 0.1;
  cost.agent_radius = 0.2;
  // Points at distance 1 and 3 from the origin, weights 1/2: distances minus
  // radii 0.7 and 2.7, mean 1.7, std 1.0, LCB = 1.7 - 2 * 1.0.
  const Eigen::Vector2d pts[2] = {{1.0, 0.0}, {0.0, 3.0}};
  const double w[2] = {0.5, 0.5};
  EXPECT_NEAR(DistanceLcb(cost, Eigen::Vector2d::Zero(), pts, w, 2), -0.3, 1e-15);
  // An agent's own radius in place of cost.agent_radius: 0.2 m more.
  EXPECT_NEAR(DistanceLcb(cost, 0.4, Eigen::Vector2d::Zero(), pts, w, 2), -0.5, 1e-15);
  AgentBelief b;
  EXPECT_EQ(AgentRadius(cost, b), 0.2);  // unset: cost.agent_radius
  b.radius = 0.0;
  EXPECT_EQ(AgentRadius(cost, b), 0.0);
}

TEST(SafetyCost, MinAndSumFormsWithFloors) {
  CostParams cost;
  cost.agent_weight = 10.0;
  cost.obstacle_weight = 4.0;
  cost.barrier_floor = 0.01;
  const std::vector<double> lcbs{0.5, 2.0, -1.0};
  // min form: 10 / max(-1, 0.01) + 4 / 2.
  cost.risk_form = RiskForm::kMin;
  EXPECT_DOUBLE_EQ(SafetyCost(cost, lcbs, 2.0, cost.agent_weight), 10.0 / 0.01 + 2.0);
  // sum form: (10/3) (1/0.5 + 1/2 + 1/0.01) + 4 / 0.01 (floored clearance).
  cost.risk_form = RiskForm::kSum;
  EXPECT_DOUBLE_EQ(SafetyCost(cost, lcbs, -0.3, cost.agent_weight),
                   10.0 / 3.0 * (2.0 + 0.5 + 100.0) + 400.0);
  // No agents, no obstacles: nothing.
  EXPECT_EQ(SafetyCost(cost, {}, std::numeric_limits<double>::infinity(), cost.agent_weight), 0.0);
}

TEST(GoalCost, QuadraticOrLinearInTheDistance) {
  CostParams cost;
  cost.goal = {1.0, 2.0};
  cost.goal_weight = 3.0;
  const Eigen::Vector2d p(4.0, 6.0);  // 5 m from the goal
  EXPECT_DOUBLE_EQ(GoalCost(cost, nullptr, p), 75.0);
  cost.linear_goal = true;
  EXPECT_DOUBLE_EQ(GoalCost(cost, nullptr, p), 15.0);
}

TEST(GoalCost, AGoalTooFarForTheGeodesicGridIsFlagged) {
  CostParams cost;
  const std::vector<Circle> obstacles{Circle{{0.0, 0.0}, 1.0}};
  EXPECT_TRUE(GoalFieldFits(cost, obstacles, {1e5, 1e5}));  // straight distance: any goal
  cost.geodesic_goal = true;
  EXPECT_TRUE(GoalFieldFits(cost, obstacles, {5.0, 0.0}));
  EXPECT_FALSE(GoalFieldFits(cost, obstacles, {1e5, 1e5}));
  EXPECT_THROW(MakeGoalField(cost, obstacles, {1e5, 1e5}), std::invalid_argument);
}

TEST(SafetyCost, BarrierRangeEndsEveryBarrierContinuously) {
  CostParams cost;
  cost.agent_weight = 10.0;
  cost.obstacle_weight = 4.0;
  cost.barrier_range = 2.0;
  // Within range: w (1 - d/2)² / d; at and beyond it: nothing.
  EXPECT_DOUBLE_EQ(SafetyCost(cost, {0.5}, 1.0, 10.0), 10.0 * 0.5625 / 0.5 + 4.0 * 0.25 / 1.0);
  EXPECT_EQ(SafetyCost(cost, {2.0}, 2.0, 10.0), 0.0);
  EXPECT_EQ(SafetyCost(cost, {7.0}, 30.0, 10.0), 0.0);
  // Its slope vanishes at the range: (B(2 - e) - B(2)) / e -> 0.
  constexpr double e = 1e-4;
  EXPECT_LT(SafetyCost(cost, {}, 2.0 - e, 10.0) / e, 1e-3);
  // The sum form cuts each person's term.
  cost.risk_form = RiskForm::kSum;
  EXPECT_DOUBLE_EQ(SafetyCost(cost, {0.5, 5.0}, 30.0, 10.0), 5.0 * 0.5625 / 0.5);
}

TEST(SafetyCost, RiskDiscountWeighsStepKByDeltaToTheK) {
  CostParams cost;
  cost.agent_weight = 10.0;
  EXPECT_EQ(AgentWeightAt(cost, 0), 10.0);  // undiscounted: the paper
  EXPECT_EQ(AgentWeightAt(cost, 39), 10.0);
  cost.risk_discount = 0.5;
  EXPECT_EQ(AgentWeightAt(cost, 0), 10.0);
  EXPECT_EQ(AgentWeightAt(cost, 3), 1.25);  // 10 / 2^3, exact in binary
  // The obstacle term is not discounted: only the forecasts are uncertain.
  cost.obstacle_weight = 4.0;
  EXPECT_DOUBLE_EQ(SafetyCost(cost, {1.0}, 2.0, AgentWeightAt(cost, 3)), 1.25 + 2.0);
}

// Obstruction's hand-computed values: a person at the origin walking along
// +x at 1.2 m/s, the range 2 m.
TEST(Obstruction, HandComputedCases) {
  constexpr double kTol = 1e-14;  // fast::TanhNonNegative against std::tanh
  auto at = [](double x, double y, double ux = 1.2, double uy = 0.0) {
    return Obstruction(x, y, ux, uy, 2.0);
  };
  EXPECT_NEAR(at(1.0, 0.0), std::tanh(1.0), kTol);  // straight in their way
  EXPECT_NEAR(at(0.5, 0.0), std::tanh(2.0), kTol);
  // 45 degrees off their way at sqrt(2) m: tanh(1/sqrt 2) cos 45.
  EXPECT_NEAR(at(1.0, 1.0), std::tanh(1.0 / std::sqrt(2.0)) / std::sqrt(2.0), kTol);
  EXPECT_NEAR(at(1.0, -1.0), at(1.0, 1.0), kTol);
  EXPECT_EQ(at(0.0, 1.0), 0.0);    // beside them
  EXPECT_EQ(at(-1.0, 0.0), 0.0);   // behind them
  EXPECT_EQ(at(2.0, 0.0), 0.0);    // at the range: outside
  EXPECT_GT(at(1.99, 0.0), 0.45);  // just inside: tanh(1/1.99), the model's step
  EXPECT_EQ(at(1.0, 0.0, 0.0, 0.0), 0.0);  // standing still: no way to be in
  // On the person: the distance floor, and no direction (0 / floor).
  EXPECT_EQ(at(0.0, 0.0), 0.0);
  // The same in float, to its precision.
  EXPECT_NEAR(Obstruction(1.0f, 1.0f, 1.2f, 0.0f, 2.0f), at(1.0, 1.0), 1e-6);
}

// Manufactured solution: one person from (2, 0) walking towards -x at 1 m/s
// (const-velocity, so their mean is known), the robot standing still with
// no other cost. In their way at (1, 0), step k costs w tanh(1/d_k) with
// d_k = 1 - 0.05 (k + 1) the distance after k + 1 steps; beside them at
// (2, 1.5) (then behind their front) nothing; with w = 0 nothing.
TEST(RolloutEvaluator, ObstructionCostsStandingInAPersonsWay) {
  constexpr double kTol = 1e-12;  // sigma points of the forecast and back, fast tanh
  Case1Problem problem;
  problem.params.mppi.samples = 1;
  problem.params.mppi.horizon = 10;
  problem.params.cost.goal_weight = 0.0;
  problem.params.cost.agent_weight = 0.0;
  problem.params.prediction = ParsePredictionVariant("const-velocity");
  problem.params.prediction.nominal_from_belief = true;
  problem.obstacles.clear();
  AgentBelief person;
  person.mean = {2.0, 0.0};
  person.cov = 0.01 * Eigen::Matrix2d::Identity();
  person.velocity = {-1.0, 0.0};
  ControlSamples still;
  still.ux = Eigen::MatrixXd::Zero(1, problem.params.mppi.horizon);
  still.uy = still.ux;
  auto cost_at = [&](double weight, double x, double y, double scale = 1.0) {
    problem.params.cost.obstruction_weight = weight;
    RolloutInput input = problem.Input(1, 1);
    input.agents = {person};
    input.obstruction_scale = scale;
    input.robot = {x, y, 0.0};
    RolloutEvaluator evaluator(problem.params, problem.model, problem.obstacles);
    evaluator.SetInput(input);
    return evaluator.EvaluateSample(still, 0, nullptr, nullptr);
  };
  double want = 0.0;
  for (int k = 0; k < problem.params.mppi.horizon; ++k) want += 5.0 * std::tanh(1.0 / (0.95 - 0.05 * k));
  EXPECT_NEAR(cost_at(5.0, 1.0, 0.0), want, kTol * want);
  EXPECT_NEAR(cost_at(5.0, 1.0, 0.0, 25.0), 25.0 * want, kTol * 25.0 * want);  // a standoff
  EXPECT_EQ(cost_at(0.0, 1.0, 0.0, 25.0), 0.0);
  EXPECT_EQ(cost_at(5.0, 2.0, 1.5), 0.0);
  EXPECT_EQ(cost_at(0.0, 1.0, 0.0), 0.0);
}

TEST(ObstacleClearance, BoundaryOrCentre) {
  CostParams cost;
  const std::vector<Circle> obs{Circle{{3.0, 0.0}, 1.0}, Circle{{0.0, 5.0}, 2.0}};
  EXPECT_DOUBLE_EQ(ObstacleClearance(cost, obs, Eigen::Vector2d::Zero()), 2.0);
  cost.obstacle_center_distance = true;
  EXPECT_DOUBLE_EQ(ObstacleClearance(cost, obs, Eigen::Vector2d::Zero()), 3.0);
}

// Manufactured solution: no agents, no obstacles, constant control; the
// cost is the goal term along the known straight line plus the terminal term.
TEST(RolloutEvaluator, GoalCostOfAStraightLine) {
  PlannerParams p;
  p.mppi.samples = 1;
  p.mppi.horizon = 10;
  p.cost.goal = {1.0, 0.0};
  RolloutEvaluator eval(p, AgentModelParams{}, {});
  RolloutInput in{Eigen::Vector3d::Zero(), {}, Eigen::Matrix2Xd::Zero(2, 10), p.cost.goal, 1, 0};
  eval.SetInput(in);
  ControlSamples s;
  s.ux = Eigen::ArrayXXd::Constant(1, 10, 2.0);
  s.uy = Eigen::ArrayXXd::Zero(1, 10);
  double expected = 0.0;
  for (int k = 1; k <= 10; ++k) expected += 0.2 * std::pow(1.0 - 0.1 * k, 2);
  expected += 0.2 * std::pow(1.0 - 1.0, 2);
  RolloutTrace trace;
  EXPECT_NEAR(eval.EvaluateSample(s, 0, &trace, nullptr), expected, 1e-12);
  EXPECT_NEAR(trace.robot.back().x(), 1.0, 1e-12);
}

TEST(SampleControls, DeterministicSplitInvariantAndBounded) {
  Case1Problem problem;
  const RolloutInput in = problem.Input(11, 4);
  const ControlSamples all = MakeSamples(problem.params, in);
  ControlSamples halves = all;
  halves.ux.setZero();
  halves.uy.setZero();
  const int m = problem.params.mppi.samples;
  SampleControls(problem.params, in.nominal, 11, 4, m / 2, m, &halves);
  SampleControls(problem.params, in.nominal, 11, 4, 0, m / 2, &halves);
  EXPECT_TRUE((all.ux == halves.ux).all() && (all.uy == halves.uy).all());
  EXPECT_LE(all.ux.abs().maxCoeff(), problem.params.robot.u_max.x());
  EXPECT_LE(all.uy.abs().maxCoeff(), problem.params.robot.u_max.y());
  EXPECT_GT(all.ux.abs().maxCoeff(), 3.0);  // noise variance 4: draws reach the bound
}

// Correlated sampling noise (MppiParams::noise_correlation): the AR(1)
// process keeps the per-step variance and has lag-1 correlation rho. With M
// independent samples the estimates' standard errors are sigma^2 sqrt(2/M)
// for the variance and (1 - rho^2)/sqrt(M) for the correlation (normal
// theory); each is checked within kStandardErrors of them.
TEST(SampleControls, CorrelatedNoiseKeepsItsVarianceAndCorrelation) {
  constexpr double kStandardErrors = 5.0;
  constexpr std::uint64_t kSeed = 23;
  std::cout << "seed " << kSeed << "\n";
  PlannerParams params;
  params.mppi.samples = 8192;
  params.mppi.horizon = 30;
  params.mppi.noise_variance = 0.5;
  params.robot.u_max = {1e6, 1e6};  // no clipping
  const Eigen::Matrix2Xd nominal = Eigen::Matrix2Xd::Zero(2, params.mppi.horizon);
  const double m = params.mppi.samples;
  for (const double rho : {0.0, 0.6, 0.9}) {
    SCOPED_TRACE("rho " + std::to_string(rho));
    params.mppi.noise_correlation = rho;
    ControlSamples s;
    s.ux.resize(params.mppi.samples, params.mppi.horizon);
    s.uy.resize(params.mppi.samples, params.mppi.horizon);
    SampleControls(params, nominal, kSeed, 0, 0, params.mppi.samples, &s);
    ControlSamples halves = s;
    SampleControls(params, nominal, kSeed, 0, 64, params.mppi.samples, &halves);
    SampleControls(params, nominal, kSeed, 0, 0, 64, &halves);
    EXPECT_TRUE((halves.ux == s.ux).all() && (halves.uy == s.uy).all());
    for (const Eigen::ArrayXXd* u : {&s.ux, &s.uy}) {
      for (const int k : {0, params.mppi.horizon - 1}) {
        const double var = u->col(k).square().mean();
        EXPECT_NEAR(var, 0.5, kStandardErrors * 0.5 * std::sqrt(2.0 / m)) << "step " << k;
      }
      const int k = params.mppi.horizon / 2;
      const double corr = (u->col(k) * u->col(k + 1)).mean() /
                          std::sqrt(u->col(k).square().mean() * u->col(k + 1).square().mean());
      EXPECT_NEAR(corr, rho, kStandardErrors * (1.0 - rho * rho) / std::sqrt(m));
    }
  }
}

TEST(SampleControls, CorrelatedNoiseStartsFromTheWhiteDraw) {
  Case1Problem problem;
  const RolloutInput in = problem.Input(5, 2);
  const ControlSamples white = MakeSamples(problem.params, in);
  problem.params.mppi.noise_correlation = 0.5;
  const ControlSamples correlated = MakeSamples(problem.params, in);
  // Step 0 has no past: the same draws; later steps differ.
  EXPECT_TRUE((white.ux.col(0) == correlated.ux.col(0)).all());
  EXPECT_FALSE((white.ux.col(1) == correlated.ux.col(1)).all());
}

// The batched evaluator equals the reference on every sample of a fixed
// problem, for every variant and the options that change its code path.
struct BatchCase {
  const char* name;
  const char* variant;
  void (*configure)(PlannerParams*, AgentModelParams*);
};

void Paper(PlannerParams*, AgentModelParams*) {}
void ReferenceProfile(PlannerParams* p, AgentModelParams* m) {
  p->cost.risk_form = RiskForm::kSum;
  p->cost.risk_alpha = 2.0;
  p->cost.obstacle_center_distance = true;
  p->prediction.diagonal_covariance = true;
  p->mppi.clip_noise = true;
  p->mppi.noise_variance = 3.0;
  m->noise = NoiseModel::kConstant;
  m->u_nominal = {2.5, 0.0};
}
void FieldOfView(PlannerParams* p, AgentModelParams* m) {
  m->modes = {Mode{"attentive", {Activation{Activation::Kind::kFieldOfView, 2.0, 1.0}}, true},
              Mode{"inattentive", {}, false}};
  p->cost.robot_radius = 0.2;
  p->cost.control_weight = 0.5;
}
void Discounted(PlannerParams* p, AgentModelParams*) { p->cost.risk_discount = 0.9; }
void DiscountedSum(PlannerParams* p, AgentModelParams* m) {
  ReferenceProfile(p, m);
  p->cost.risk_discount = 0.8;
}
void Geodesic(PlannerParams* p, AgentModelParams*) {
  p->cost.geodesic_goal = true;
  p->cost.robot_radius = 0.2;
  p->cost.barrier_range = 1.5;
}
void LinearGoal(PlannerParams* p, AgentModelParams*) { p->cost.linear_goal = true; }
void LinearGeodesic(PlannerParams* p, AgentModelParams* m) {
  Geodesic(p, m);
  p->cost.linear_goal = true;
}
void RangedSum(PlannerParams* p, AgentModelParams* m) {
  ReferenceProfile(p, m);
  p->cost.barrier_range = 2.0;
}
// A wall map: a 6 m wall along x = 1.8 from y = -2 to 4 (between the
// robot's start and the goal), with the geodesic goal around it.
std::shared_ptr<const DistanceField> WallMap() {
  OccupancyGrid g = testing::FreeGrid(0.1, {-8.0, -6.0}, 140, 120);
  for (int j = 40; j < 100; ++j) g.cells[static_cast<std::size_t>(j) * g.width + 98] = 100;
  return std::make_shared<const DistanceField>(g);
}
void Walls(PlannerParams* p, AgentModelParams*) {
  p->cost.map = WallMap();
  p->cost.geodesic_goal = true;
  p->cost.robot_radius = 0.2;
}
void NearestThree(PlannerParams* p, AgentModelParams*) { p->prediction.max_predicted = 3; }
void Courteous(PlannerParams* p, AgentModelParams* m) {
  Discounted(p, m);
  p->cost.obstruction_weight = 25.0;
}
void CourteousOwnWays(PlannerParams* p, AgentModelParams* m) {
  Courteous(p, m);
  p->prediction.nominal_from_belief = true;
  p->prediction.max_predicted = 3;
}
void Unicycle(PlannerParams* p, AgentModelParams*) {
  p->robot.kind = RobotKind::kUnicycle;
  p->robot.u_max = {1.5, 2.0};
}

/// Every sample's cost from the reference (want) and the batched (got) path.
struct BothEvaluators {
  std::vector<double> want, got;
  RepairStats want_stats, got_stats;
};

BothEvaluators EvaluateBoth(const Case1Problem& problem, const RolloutInput& in) {
  const ControlSamples samples = MakeSamples(problem.params, in);
  RolloutEvaluator reference(problem.params, problem.model, problem.obstacles);
  BatchRolloutEvaluator batch(problem.params, problem.model, problem.obstacles);
  reference.SetInput(in);
  batch.SetInput(in);
  const int m = problem.params.mppi.samples;
  BothEvaluators e{std::vector<double>(m), std::vector<double>(m, -1.0), {}, {}};
  reference.Evaluate(samples, 0, m, e.want.data(), &e.want_stats);
  batch.Evaluate(samples, 0, m, e.got.data(), &e.got_stats);
  return e;
}

// Tolerances of the batched path against the reference, per precision:
// fast_math differs from libm by < 1e-14 relative, which through 40 steps of
// ECUT and the barrier costs stays far below 1e-9; float rounds at 6e-8 and
// its elementary functions within 1e-6 (FastMath.FloatAccuracyAgainstLibm),
// bounded at 1e-4 on every sample (measured: docs/PERFORMANCE.md, "Rollout
// precision").
constexpr double kDoubleTolerance = 1e-9;
constexpr double kFloatTolerance = 1e-4;

double ToleranceOf(RolloutPrecision precision) {
  return precision == RolloutPrecision::kFloat ? kFloatTolerance : kDoubleTolerance;
}

/// Whether the batched path supports the combination (ecut-mean: double only).
bool Supported(const BatchCase& c, RolloutPrecision precision) {
  return precision == RolloutPrecision::kDouble || std::string(c.variant) != "ecut-mean";
}

class BatchMatchesReference
    : public ::testing::TestWithParam<std::tuple<BatchCase, RolloutPrecision>> {};

TEST_P(BatchMatchesReference, OnEverySample) {
  const auto& [batch_case, precision] = GetParam();
  Case1Problem problem;
  problem.params.mppi.samples = 203;  // not a multiple of the lane width
  problem.params.mppi.precision = precision;
  problem.params.prediction = ParsePredictionVariant(batch_case.variant);
  batch_case.configure(&problem.params, &problem.model);
  if (!Supported(batch_case, precision)) {
    EXPECT_THROW(ValidatePlannerParams(problem.params), std::invalid_argument);
    return;
  }
  const BothEvaluators e = EvaluateBoth(problem, problem.Input(99, 2));
  double worst = 0.0;
  for (size_t i = 0; i < e.got.size(); ++i) {
    ASSERT_TRUE(std::isfinite(e.got[i])) << "sample " << i;
    worst = std::max(worst, std::abs(e.got[i] - e.want[i]) / std::abs(e.want[i]));
  }
  std::cout << batch_case.name << ": worst relative difference " << worst << "\n";
  EXPECT_LE(worst, ToleranceOf(precision));
  EXPECT_EQ(e.want_stats.jittered, e.got_stats.jittered);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, BatchMatchesReference,
    ::testing::Combine(
        ::testing::Values(BatchCase{"aware", "ecut-aware", Paper},
                          BatchCase{"mean", "ecut-mean", Paper},
                          BatchCase{"unaware", "ecut-unaware", Paper},
                          BatchCase{"mc", "mc-7", Paper}, BatchCase{"cv", "const-velocity", Paper},
                          BatchCase{"aware_reference_profile", "ecut-aware", ReferenceProfile},
                          BatchCase{"mc_reference_profile", "mc-4", ReferenceProfile},
                          BatchCase{"aware_field_of_view", "ecut-aware", FieldOfView},
                          BatchCase{"mean_field_of_view", "ecut-mean", FieldOfView},
                          BatchCase{"aware_unicycle", "ecut-aware", Unicycle},
                          BatchCase{"aware_discounted", "ecut-aware", Discounted},
                          BatchCase{"aware_geodesic_ranged", "ecut-aware", Geodesic},
                          BatchCase{"aware_ranged_sum", "ecut-aware", RangedSum},
                          BatchCase{"aware_linear_goal", "ecut-aware", LinearGoal},
                          BatchCase{"aware_linear_geodesic", "ecut-aware", LinearGeodesic},
                          BatchCase{"aware_walls", "ecut-aware", Walls},
                          BatchCase{"unaware_walls", "ecut-unaware", Walls},
                          BatchCase{"mc_walls", "mc-4", Walls},
                          BatchCase{"aware_nearest3", "ecut-aware", NearestThree},
                          BatchCase{"mean_nearest3", "ecut-mean", NearestThree},
                          BatchCase{"unaware_nearest3", "ecut-unaware", NearestThree},
                          BatchCase{"mc_nearest3", "mc-4", NearestThree},
                          BatchCase{"cv_nearest3", "const-velocity", NearestThree},
                          BatchCase{"mc_discounted_sum", "mc-4", DiscountedSum},
                          BatchCase{"aware_courteous", "ecut-aware", Courteous},
                          BatchCase{"aware_courteous_own_ways", "ecut-aware", CourteousOwnWays},
                          BatchCase{"mc_courteous", "mc-4", Courteous},
                          BatchCase{"cv_courteous", "const-velocity", Courteous}),
        ::testing::Values(RolloutPrecision::kDouble, RolloutPrecision::kFloat)),
    [](const auto& p) {
      const bool single = std::get<1>(p.param) == RolloutPrecision::kFloat;
      return std::string(std::get<0>(p.param).name) + (single ? "_float" : "_double");
    });

// A standoff's obstruction scale (RolloutInput::obstruction_scale) reaches
// both paths alike, and changes the costs.
TEST(BatchRolloutEvaluator, TakesTheStandoffsObstructionScaleAsTheReference) {
  for (const RolloutPrecision precision : {RolloutPrecision::kDouble, RolloutPrecision::kFloat}) {
    Case1Problem problem;
    problem.params.mppi.samples = 203;
    problem.params.mppi.precision = precision;
    Courteous(&problem.params, &problem.model);
    RolloutInput in = problem.Input(99, 2);
    const BothEvaluators plain = EvaluateBoth(problem, in);
    in.obstruction_scale = 25.0;
    const BothEvaluators standoff = EvaluateBoth(problem, in);
    int changed = 0;
    for (size_t i = 0; i < standoff.got.size(); ++i) {
      EXPECT_NEAR(standoff.got[i], standoff.want[i],
                  ToleranceOf(precision) * std::abs(standoff.want[i]))
          << "sample " << i;
      changed += standoff.want[i] > plain.want[i] ? 1 : 0;
    }
    EXPECT_GT(changed, 0);
  }
}

// The batched path lets agents that no sample's robot comes near follow one
// trajectory shared by all samples, and switches a block of samples to its
// own agent state once a robot gets within attention range. With the robot
// next to the crowd (agents attend from the first step), at the start of
// case 1 (they attend later, or never) and far away (never), it must still
// equal the reference on every sample.
TEST(BatchRolloutEvaluator, SharedAgentTrajectoriesMatchReference) {
  const Eigen::Vector3d robots[] = {{-1.0, -0.2, 0.0}, {2.7, 1.3, 0.0}, {30.0, 30.0, 0.0}};
  for (const RolloutPrecision precision : {RolloutPrecision::kDouble, RolloutPrecision::kFloat}) {
    for (const char* variant : {"ecut-aware", "ecut-mean", "ecut-unaware"}) {
      if (!Supported(BatchCase{"", variant, Paper}, precision)) continue;
      for (const Eigen::Vector3d& robot : robots) {
        Case1Problem problem;
        problem.robot = robot;
        problem.params.mppi.samples = 96;
        problem.params.mppi.precision = precision;
        problem.params.prediction = ParsePredictionVariant(variant);
        const BothEvaluators e = EvaluateBoth(problem, problem.Input(5, 1));
        const double tolerance = ToleranceOf(precision);
        for (size_t i = 0; i < e.got.size(); ++i) {
          ASSERT_LE(std::abs(e.got[i] - e.want[i]), tolerance * std::abs(e.want[i]))
              << variant << " robot " << robot.transpose() << " sample " << i;
        }
        EXPECT_EQ(e.want_stats.jittered, e.got_stats.jittered) << variant;
      }
    }
  }
}

// prediction.nominal_from_belief: each agent walks its own belief velocity.
// Both paths agree with each other on agents walking every way; with every
// velocity equal to the model's u_nominal they give the same bits as
// without the option; a far robot leaves each mean moving by dt v per step.
TEST(RolloutEvaluator, NominalVelocityFromEachBelief) {
  for (const RolloutPrecision precision : {RolloutPrecision::kDouble, RolloutPrecision::kFloat}) {
    for (const char* variant : {"ecut-aware", "ecut-unaware", "mc-4"}) {
      Case1Problem problem;
      problem.params.mppi.samples = 96;
      problem.params.mppi.precision = precision;
      problem.params.prediction = ParsePredictionVariant(variant);
      const RolloutInput same = problem.Input(5, 1);
      const BothEvaluators off = EvaluateBoth(problem, same);
      problem.params.prediction.nominal_from_belief = true;
      const BothEvaluators on = EvaluateBoth(problem, same);
      EXPECT_EQ(off.want, on.want) << variant;
      EXPECT_EQ(off.got, on.got) << variant;

      RolloutInput own = same;
      for (size_t a = 0; a < own.agents.size(); ++a) {
        const double angle = 0.7 * static_cast<double>(a);
        own.agents[a].velocity = 1.5 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      }
      const BothEvaluators e = EvaluateBoth(problem, own);
      const double tolerance = ToleranceOf(precision);
      int changed = 0;
      for (size_t i = 0; i < e.got.size(); ++i) {
        ASSERT_LE(std::abs(e.got[i] - e.want[i]), tolerance * std::abs(e.want[i]))
            << variant << " sample " << i;
        changed += e.want[i] != off.want[i];
      }
      EXPECT_GT(changed, 0) << variant;
      EXPECT_EQ(e.want_stats.jittered, e.got_stats.jittered) << variant;
    }
  }
  Case1Problem problem;
  problem.robot = {30.0, 30.0, 0.0};
  problem.params.prediction.nominal_from_belief = true;
  RolloutInput in = problem.Input(5, 1);
  in.agents.resize(1);  // (-6.7, -1.5): beyond every obstacle's field
  in.agents[0].velocity = {0.5, -1.0};
  RolloutEvaluator reference(problem.params, problem.model, problem.obstacles);
  reference.SetInput(in);
  const ControlSamples samples = MakeSamples(problem.params, in);
  RolloutTrace trace;
  reference.EvaluateSample(samples, 0, &trace, nullptr);
  const double dt = problem.params.mppi.dt;
  for (int k : {0, 9, 39}) {
    const Eigen::Vector2d want = in.agents[0].mean + (k + 1) * dt * in.agents[0].velocity;
    EXPECT_LT((trace.agents[k][0].mean - want).norm(), 1e-12) << "step " << k;
  }
}

// Each agent's own body radius (AgentBelief::radius) in the risk term.
// Every agent given cost.agent_radius as their own gives the same bits as
// none given, and every agent given one radius the same bits as that
// radius as cost.agent_radius, on both paths; with radii that differ per
// agent the two paths agree with each other, and the costs change.
TEST(RolloutEvaluator, PerAgentRadii) {
  for (const RolloutPrecision precision : {RolloutPrecision::kDouble, RolloutPrecision::kFloat}) {
    for (const char* variant :
         {"ecut-aware", "ecut-mean", "ecut-unaware", "mc-4", "const-velocity"}) {
      if (!Supported(BatchCase{"", variant, Paper}, precision)) continue;
      Case1Problem problem;
      problem.robot = {-1.0, 0.3, 0.0};  // next to the crowd
      problem.params.mppi.samples = 96;
      problem.params.mppi.precision = precision;
      problem.params.prediction = ParsePredictionVariant(variant);
      problem.params.cost.robot_radius = 0.2;
      problem.params.cost.agent_radius = 0.25;
      const RolloutInput unset = problem.Input(5, 1);
      const BothEvaluators base = EvaluateBoth(problem, unset);

      RolloutInput given = unset;
      for (AgentBelief& b : given.agents) b.radius = 0.25;
      const BothEvaluators same = EvaluateBoth(problem, given);
      EXPECT_EQ(base.want, same.want) << variant;
      EXPECT_EQ(base.got, same.got) << variant;

      for (AgentBelief& b : given.agents) b.radius = 0.35;
      const BothEvaluators own = EvaluateBoth(problem, given);
      Case1Problem wider = problem;
      wider.params.cost.agent_radius = 0.35;
      const BothEvaluators global = EvaluateBoth(wider, unset);
      EXPECT_EQ(own.want, global.want) << variant;
      EXPECT_EQ(own.got, global.got) << variant;

      RolloutInput mixed = unset;
      for (size_t a = 0; a < mixed.agents.size(); ++a) {
        mixed.agents[a].radius = 0.15 + 0.03 * static_cast<double>(a);  // 0.15 ... 0.42 m
      }
      const BothEvaluators e = EvaluateBoth(problem, mixed);
      const double tolerance = ToleranceOf(precision);
      int changed = 0;
      for (size_t i = 0; i < e.got.size(); ++i) {
        ASSERT_TRUE(std::isfinite(e.got[i])) << variant << " sample " << i;
        ASSERT_LE(std::abs(e.got[i] - e.want[i]), tolerance * std::abs(e.want[i]))
            << variant << " sample " << i;
        changed += e.want[i] != base.want[i];
      }
      EXPECT_GT(changed, 0) << variant;
      EXPECT_EQ(e.want_stats.jittered, e.got_stats.jittered) << variant;
    }
  }
}

// The K people nearest the robot are predicted, ties by index; the others
// keep their beliefs at every step.
TEST(RolloutEvaluator, PredictsOnlyTheNearest) {
  RolloutInput in;
  in.robot = {0.0, 0.0, 0.0};
  for (const double x : {5.0, -1.0, 3.0, 1.0, -3.0}) {
    AgentBelief b;
    b.mean = {x, 0.0};
    b.cov = 0.05 * Eigen::Matrix2d::Identity();
    in.agents.push_back(b);
  }
  auto predicted = [&](int k) {
    std::vector<std::size_t> order;
    std::vector<char> out;
    PredictedAgents(in, k, &order, &out);
    return out;
  };
  EXPECT_EQ(predicted(2), (std::vector<char>{0, 1, 0, 1, 0}));  // |x| = 1, 1
  EXPECT_EQ(predicted(3), (std::vector<char>{0, 1, 1, 1, 0}));  // then 3 (index 2)
  EXPECT_EQ(predicted(0), std::vector<char>(5, 1));
  EXPECT_EQ(predicted(9), std::vector<char>(5, 1));

  Case1Problem problem;
  problem.params.prediction.max_predicted = 1;
  const RolloutInput input = problem.Input(5, 1);
  RolloutEvaluator reference(problem.params, problem.model, problem.obstacles);
  reference.SetInput(input);
  RolloutTrace trace;
  reference.EvaluateSample(MakeSamples(problem.params, input), 0, &trace, nullptr);
  std::vector<std::size_t> order;
  std::vector<char> nearest;
  PredictedAgents(input, 1, &order, &nearest);
  for (size_t a = 0; a < input.agents.size(); ++a) {
    const bool moved = (trace.agents.back()[a].mean - input.agents[a].mean).norm() > 1e-9;
    EXPECT_EQ(moved, nearest[a] != 0) << "agent " << a;
  }
}

TEST(BatchRolloutEvaluator, FloatRejectsEcutMean) {
  Case1Problem problem;
  problem.params.mppi.precision = RolloutPrecision::kFloat;
  problem.params.prediction = ParsePredictionVariant("ecut-mean");
  try {
    ValidatePlannerParams(problem.params);
    FAIL() << "float with ecut-mean accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mppi.precision float"), std::string::npos) << e.what();
  }
}

TEST(BatchRolloutEvaluator, RejectsAgentRepulsion) {
  Case1Problem problem;
  problem.model.agent_repulsion = true;
  std::string why;
  EXPECT_FALSE(BatchRolloutEvaluator::Supports(problem.params, problem.model, &why));
  EXPECT_NE(why.find("repulsion"), std::string::npos);
  EXPECT_THROW(BatchRolloutEvaluator(problem.params, problem.model, problem.obstacles),
               std::invalid_argument);
}

// Per-sigma-point switching changes the prediction when the robot is near:
// the aware and unaware costs differ for samples that pass close to agents.
TEST(RolloutEvaluator, VariantsDifferWhereAgentsAttend) {
  Case1Problem problem;
  problem.robot = {-1.0, -0.2, 0.0};  // next to the crowd
  const RolloutInput in = problem.Input(3, 0);
  auto costs = [&](const char* variant) {
    PlannerParams p = problem.params;
    p.prediction = ParsePredictionVariant(variant);
    RolloutEvaluator e(p, problem.model, problem.obstacles);
    e.SetInput(in);
    const ControlSamples s = MakeSamples(p, in);
    std::vector<double> c(p.mppi.samples);
    e.Evaluate(s, 0, p.mppi.samples, c.data(), nullptr);
    return c;
  };
  const auto aware = costs("ecut-aware"), unaware = costs("ecut-unaware");
  int differ = 0;
  for (size_t i = 0; i < aware.size(); ++i) differ += std::abs(aware[i] - unaware[i]) > 1e-9;
  EXPECT_GT(differ, static_cast<int>(aware.size()) / 2);
}

}  // namespace
}  // namespace sigmaplan
