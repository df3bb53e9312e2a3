#include "planner/mppi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "planner/robot_model.h"
#include "planner/test/test_problems.h"

namespace sigmaplan {
namespace {

PlannerParams EmptyMapParams(int samples, std::uint64_t seed) {
  PlannerParams p;
  p.mppi.samples = samples;
  p.mppi.horizon = 30;
  p.mppi.seed = seed;
  p.mppi.initial_control = {0.0, 0.0};
  p.cost.goal = {2.0, 1.0};
  return p;
}

/// Closed loop: plan, apply the command, repeat. Returns the robot path.
std::vector<Eigen::Vector3d> CloseLoop(MppiPlanner* planner, Eigen::Vector3d x, int steps) {
  std::vector<Eigen::Vector3d> path{x};
  for (int i = 0; i < steps; ++i) {
    const PlanResult r = planner->Plan(x, {});
    x = RobotStep(planner->params().robot.kind, x, ClipControl(planner->params().robot, r.command),
                  planner->params().mppi.dt);
    path.push_back(x);
  }
  return path;
}

TEST(Mppi, ReachesTheGoalOnAnEmptyMap) {
  constexpr double kGoalTolerance = 0.1;  // [m]
  MppiPlanner planner(EmptyMapParams(256, 1), AgentModelParams{}, {});
  const auto path = CloseLoop(&planner, Eigen::Vector3d::Zero(), 60);
  EXPECT_LT((path.back().head<2>() - Eigen::Vector2d(2.0, 1.0)).norm(), kGoalTolerance);
}

TEST(Mppi, UnicycleReachesTheGoal) {
  constexpr double kGoalTolerance = 0.2;  // [m]
  PlannerParams p = EmptyMapParams(256, 2);
  p.robot.kind = RobotKind::kUnicycle;
  p.robot.u_max = {1.5, 3.0};
  p.mppi.horizon = 40;
  MppiPlanner planner(p, AgentModelParams{}, {});
  const auto path = CloseLoop(&planner, Eigen::Vector3d::Zero(), 100);
  EXPECT_LT((path.back().head<2>() - Eigen::Vector2d(2.0, 1.0)).norm(), kGoalTolerance);
}

// The barrier gamma3/h acts everywhere, so the closed loop settles where the
// goal gradient 2 gamma1 d balances the barrier gradient gamma3 / h^2, on the
// ray from the obstacle centre through the goal. With the paper's gamma3 = 10
// the barrier outweighs the goal term in front of the obstacle and the robot
// stays there (a property of the cost); gamma3 = 1 leaves a way round.
TEST(Mppi, AvoidsASingleObstacleAndSettlesAtTheCostMinimum) {
  constexpr double kSettleTolerance = 0.1;  // [m] MPPI noise around the minimum
  PlannerParams p = EmptyMapParams(512, 3);
  p.cost.goal = {4.0, 0.0};
  p.cost.obstacle_weight = 1.0;
  const Circle obstacle{{2.0, 0.3}, 0.6};  // blocks the straight line to the goal
  MppiPlanner planner(p, AgentModelParams{}, {obstacle});
  const auto path = CloseLoop(&planner, Eigen::Vector3d::Zero(), 100);
  double closest = std::numeric_limits<double>::infinity();
  for (const auto& x : path) closest = std::min(closest, (x.head<2>() - obstacle.center).norm());
  EXPECT_GT(closest, obstacle.radius) << "the path entered the obstacle";
  // Minimum of gamma1 d^2 + gamma3 / (|g - c| + d - r) over d >= 0, by bisection.
  const Eigen::Vector2d away = (p.cost.goal - obstacle.center).normalized();
  const double base = (p.cost.goal - obstacle.center).norm() - obstacle.radius;
  double lo = 0.0, hi = 2.0;
  for (int i = 0; i < 60; ++i) {
    const double d = 0.5 * (lo + hi);
    const double gradient =
        2.0 * p.cost.goal_weight * d - p.cost.obstacle_weight / std::pow(base + d, 2);
    (gradient > 0.0 ? hi : lo) = d;
  }
  const Eigen::Vector2d minimum = p.cost.goal + lo * away;
  EXPECT_LT((path.back().head<2>() - minimum).norm(), kSettleTolerance)
      << "ended at " << path.back().head<2>().transpose() << ", cost minimum at "
      << minimum.transpose();
}

TEST(Mppi, SameSeedSamePlanDifferentSeedDifferentPlan) {
  auto plan = [](std::uint64_t seed) {
    MppiPlanner planner(EmptyMapParams(64, seed), AgentModelParams{}, {});
    planner.Plan(Eigen::Vector3d::Zero(), {});
    return planner.Plan(Eigen::Vector3d(0.1, 0.0, 0.0), {}).plan;
  };
  EXPECT_TRUE(plan(5) == plan(5));
  EXPECT_FALSE(plan(5) == plan(6));
}

TEST(Mppi, ReferenceAndBatchedEvaluatorsGiveTheSamePlan) {
  constexpr double kTolerance = 1e-9;  // costs agree to < 1e-9 relative (rollout_test)
  PlannerParams p = EmptyMapParams(100, 9);
  std::vector<AgentBelief> agents(1);
  agents[0].mean = {1.0, 0.6};
  agents[0].cov = 0.05 * Eigen::Matrix2d::Identity();
  AgentModelParams model;
  model.u_nominal = {-1.0, 0.0};
  MppiPlanner batched(p, model, {Circle{{1.0, -0.5}, 0.3}});
  p.mppi.reference_evaluator = true;
  MppiPlanner reference(p, model, {Circle{{1.0, -0.5}, 0.3}});
  ASSERT_TRUE(batched.batched());
  ASSERT_FALSE(reference.batched());
  const PlanResult a = batched.Plan(Eigen::Vector3d::Zero(), agents);
  const PlanResult b = reference.Plan(Eigen::Vector3d::Zero(), agents);
  EXPECT_LT((a.plan - b.plan).cwiseAbs().maxCoeff(), kTolerance);
}

// The issue-5 bound: with float rollouts the chosen control (the command) of
// case 1 stays within 1e-4 of the reference's (costs within 1e-4 relative:
// rollout_test). The rest of the plan, which only warm-starts the next
// iteration, differs by up to 1.5e-4 (measured), bounded here at 1e-3.
TEST(Mppi, FloatRolloutsChooseTheReferenceControl) {
  constexpr double kControlTolerance = 1e-4;  // [m/s]
  constexpr double kPlanTolerance = 1e-3;     // [m/s]
  testing::Case1Problem problem;
  problem.params.mppi.samples = 1000;
  problem.params.mppi.precision = RolloutPrecision::kFloat;
  MppiPlanner single(problem.params, problem.model, problem.obstacles);
  problem.params.mppi.reference_evaluator = true;
  MppiPlanner reference(problem.params, problem.model, problem.obstacles);
  Eigen::Vector3d robot = problem.robot;
  for (int i = 0; i < 3; ++i) {  // three iterations: warm starts included
    const PlanResult a = single.Plan(robot, problem.agents);
    const PlanResult b = reference.Plan(robot, problem.agents);
    const double command = (a.command - b.command).cwiseAbs().maxCoeff();
    const double plan = (a.plan - b.plan).cwiseAbs().maxCoeff();
    std::cout << "iteration " << i << ": command differs by " << command << " m/s, plan by " << plan
              << " m/s\n";
    EXPECT_LE(command, kControlTolerance);
    EXPECT_LE(plan, kPlanTolerance);
    robot.head<2>() += problem.params.mppi.dt * b.command;
  }
}

// A warm-up leaves no trace: the plans that follow are bit for bit those of
// a planner that was not warmed up.
TEST(Mppi, WarmUpChangesNoLaterPlan) {
  testing::Case1Problem problem;
  problem.params.mppi.samples = 203;
  MppiPlanner warmed(problem.params, problem.model, problem.obstacles);
  MppiPlanner cold(problem.params, problem.model, problem.obstacles);
  std::vector<AgentBelief> elsewhere = problem.agents;
  for (AgentBelief& b : elsewhere) b.mean.x() += 1.0;
  EXPECT_TRUE(warmed.WarmUp(Eigen::Vector3d(0.0, -1.0, 0.0), elsewhere));
  Eigen::Vector3d robot = problem.robot;
  for (int i = 0; i < 2; ++i) {
    const PlanResult a = warmed.Plan(robot, problem.agents);
    const PlanResult b = cold.Plan(robot, problem.agents);
    EXPECT_EQ(a.iteration, b.iteration);
    EXPECT_TRUE(a.plan == b.plan) << "iteration " << i;
    robot.head<2>() += problem.params.mppi.dt * a.command;
  }
}

// A planner made for other walls (a new map) takes over where the old one
// was: with the same walls it plans as the old one would have, bit for bit.
TEST(Mppi, ContinueFromCarriesOnWithTheWarmStartGoalAndIteration) {
  testing::Case1Problem problem;
  problem.params.mppi.samples = 203;
  MppiPlanner old_planner(problem.params, problem.model, problem.obstacles);
  MppiPlanner reference(problem.params, problem.model, problem.obstacles);
  Eigen::Vector3d robot = problem.robot;
  for (int i = 0; i < 3; ++i) {
    const PlanResult r = old_planner.Plan(robot, problem.agents);
    reference.Plan(robot, problem.agents);
    robot.head<2>() += problem.params.mppi.dt * r.command;
  }
  old_planner.SetGoal({5.0, 0.5});
  reference.SetGoal({5.0, 0.5});
  MppiPlanner next(problem.params, problem.model, problem.obstacles);
  next.ContinueFrom(old_planner);
  EXPECT_EQ(next.iteration(), 3u);
  EXPECT_EQ(next.goal(), Eigen::Vector2d(5.0, 0.5));
  EXPECT_TRUE(next.nominal() == reference.nominal());
  const PlanResult a = next.Plan(robot, problem.agents);
  const PlanResult b = reference.Plan(robot, problem.agents);
  EXPECT_EQ(a.iteration, b.iteration);
  EXPECT_TRUE(a.plan == b.plan);
  PlannerParams shorter = problem.params;
  shorter.mppi.horizon -= 1;
  MppiPlanner other(shorter, problem.model, problem.obstacles);
  EXPECT_THROW(other.ContinueFrom(old_planner), std::invalid_argument);
}

// A warm-up asked to stop gives up between two chunks and changes nothing.
TEST(Mppi, WarmUpStopsWhenCancelled) {
  testing::Case1Problem problem;
  problem.params.mppi.samples = 3 * MppiPlanner::kWarmUpChunk;
  MppiPlanner planner(problem.params, problem.model, problem.obstacles);
  MppiPlanner cold(problem.params, problem.model, problem.obstacles);
  int asked = 0;
  EXPECT_FALSE(planner.WarmUp(problem.robot, problem.agents, [&] { return ++asked == 2; }));
  EXPECT_EQ(asked, 2);  // one chunk evaluated, then it stopped
  EXPECT_TRUE(planner.Plan(problem.robot, problem.agents).plan ==
              cold.Plan(problem.robot, problem.agents).plan);
}

// Samples are sharded over threads; each cost is independent of the split, so
// the plan is bit-identical for any thread count.
TEST(Mppi, PlanIsTheSameForAnyThreadCount) {
  std::vector<AgentBelief> agents(2);
  agents[0].mean = {1.0, 0.6};
  agents[1].mean = {0.5, -0.8};
  for (auto& a : agents) a.cov = 0.05 * Eigen::Matrix2d::Identity();
  for (const RolloutPrecision precision : {RolloutPrecision::kDouble, RolloutPrecision::kFloat}) {
    Eigen::Matrix2Xd plans[3];
    for (int threads = 1; threads <= 3; ++threads) {
      PlannerParams p = EmptyMapParams(203, 4);
      p.mppi.threads = threads;
      p.mppi.precision = precision;
      MppiPlanner planner(p, AgentModelParams{}, {Circle{{1.0, -0.5}, 0.3}});
      planner.Plan(Eigen::Vector3d::Zero(), agents);
      plans[threads - 1] = planner.Plan(Eigen::Vector3d(0.1, 0.0, 0.0), agents).plan;
    }
    EXPECT_TRUE(plans[0] == plans[1]);
    EXPECT_TRUE(plans[0] == plans[2]);
  }
}

// The stages of Plan with costs from separate RolloutWorkers (as remote
// processes evaluate them), in uneven shards not aligned to the lanes: the
// plan is bit-identical to Plan's, iteration after iteration.
TEST(Mppi, ShardsFromSeparateWorkersGiveThePlanBitForBit) {
  const testing::Case1Problem problem;
  PlannerParams p = problem.params;
  p.mppi.samples = 203;
  MppiPlanner whole(p, problem.model, problem.obstacles);
  MppiPlanner sharded(p, problem.model, problem.obstacles);
  RolloutWorker first(p, problem.model, problem.obstacles);
  p.mppi.threads = 2;  // a worker's thread count does not change its costs
  RolloutWorker second(p, problem.model, problem.obstacles);
  Eigen::Vector3d robot = problem.robot;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const PlanResult expected = whole.Plan(robot, problem.agents);
    PlanResult result;
    ASSERT_TRUE(sharded.Begin(robot, problem.agents, &result));
    std::vector<double> costs(p.mppi.samples);
    RepairStats stats;
    first.SetInput(sharded.input(), 0, 61);
    first.Evaluate(0, 61, costs.data(), &stats);
    second.SetInput(sharded.input(), 61, 150);
    second.Evaluate(61, 150, costs.data(), &stats);
    sharded.SetCosts(0, 150, costs.data());
    sharded.EvaluateLocal(150, p.mppi.samples, &result);  // the rest locally
    sharded.Finish(&result);
    ASSERT_EQ(result.status, PlanStatus::kOk);
    EXPECT_TRUE(result.plan == expected.plan) << "iteration " << iteration;
    EXPECT_EQ(result.min_cost, expected.min_cost);
    robot.head<2>() += 0.05 * result.command;
  }
}

TEST(MppiWeights, BestSampleHasWeightOneAndNormalisationIsScaleFree) {
  MppiParams p;
  p.lambda = 0.5;
  p.normalize_costs = true;
  std::vector<double> w1, w2;
  const double s1 = MppiWeights(p, {3.0, 1.0, 2.0}, &w1);
  const double s2 = MppiWeights(p, {30.0, 10.0, 20.0}, &w2);
  EXPECT_EQ(w1[1], 1.0);
  EXPECT_DOUBLE_EQ(w1[2], std::exp(-0.5 / 0.5));
  EXPECT_DOUBLE_EQ(s1, s2);
  // All equal: uniform weights, no division by zero.
  MppiWeights(p, {4.0, 4.0}, &w1);
  EXPECT_EQ(w1[0], 1.0);
  EXPECT_EQ(w1[1], 1.0);
  p.normalize_costs = false;
  MppiWeights(p, {3.0, 1.0}, &w1);
  EXPECT_DOUBLE_EQ(w1[0], std::exp(-2.0 / 0.5));
}

TEST(MppiWeights, TargetEssSetsTheEffectiveSampleSizeWhateverTheCostScale) {
  MppiParams p;
  p.target_ess = 0.1;
  // Manufactured costs: 1000 samples, a quadratic spread with a few huge
  // outliers (saturated barriers), which with max - min normalisation flatten
  // every weight; here the temperature follows the good samples.
  std::vector<double> costs(1000);
  for (size_t m = 0; m < costs.size(); ++m) costs[m] = 100.0 + 0.01 * m * m;
  costs[7] = costs[500] = 1e6;
  costs[9] = std::numeric_limits<double>::infinity();  // weight 0, not counted
  auto ess = [](const std::vector<double>& w) {
    double s = 0.0, s2 = 0.0;
    for (double x : w) s += x, s2 += x * x;
    return s * s / s2;
  };
  std::vector<double> w1, w2;
  MppiWeights(p, costs, &w1);
  constexpr double kEssTolerance = 1e-3;  // relative: the bisection ends within 2e-5 in T
  EXPECT_NEAR(ess(w1), 100.0, 100.0 * kEssTolerance);
  EXPECT_EQ(w1[0], 1.0);
  EXPECT_EQ(w1[9], 0.0);
  for (double& c : costs) c = 1000.0 * c - 5.0;  // an affine change of the costs
  MppiWeights(p, costs, &w2);
  for (size_t m = 0; m < w1.size(); ++m) EXPECT_NEAR(w2[m], w1[m], 1e-3) << m;
}

// More samples do not raise the expected cost of the resulting plan. One MPPI
// iteration from the same initial guess with M = 16 and M = 512 on 30 seeds;
// the cost of each plan is evaluated exactly (no agents: deterministic).
// One-sided paired test at 99%: mean(J16 - J512) > -2.33 SE.
//
// This holds for the paper's softmax exp(-(S - min)/lambda). It does NOT hold
// for the reference code's normalisation (S - min)/(max - min): more samples
// bring worse outliers, a wider range and flatter weights (measured: mean
// J(16) 348 vs J(512) 398 on these seeds), see docs/RESULTS.md.
TEST(Mppi, MoreSamplesDoNotRaiseTheExpectedCost) {
  constexpr int kSeeds = 30;
  constexpr double kZ99 = 2.33;
  const Circle obstacle{{1.0, 0.5}, 0.4};
  auto plan_cost = [&](int samples, std::uint64_t seed) {
    PlannerParams p = EmptyMapParams(samples, seed);
    p.mppi.normalize_costs = false;
    p.mppi.lambda = 1.0;
    MppiPlanner planner(p, AgentModelParams{}, {obstacle});
    const PlanResult r = planner.Plan(Eigen::Vector3d::Zero(), {});
    RolloutEvaluator exact(p, AgentModelParams{}, {obstacle});
    exact.SetInput({Eigen::Vector3d::Zero(), {}, r.plan, p.cost.goal, seed, 0});
    ControlSamples one;
    one.ux = r.plan.row(0).array();
    one.uy = r.plan.row(1).array();
    return exact.EvaluateSample(one, 0, nullptr, nullptr);
  };
  double sum = 0.0, sum2 = 0.0, small_mean = 0.0, large_mean = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    const std::uint64_t seed = 1000 + s;
    const double small = plan_cost(16, seed), large = plan_cost(512, seed);
    sum += small - large;
    sum2 += (small - large) * (small - large);
    small_mean += small / kSeeds;
    large_mean += large / kSeeds;
  }
  const double mean = sum / kSeeds;
  const double se = std::sqrt((sum2 / kSeeds - mean * mean) / (kSeeds - 1));
  std::cout << "seeds 1000.." << 1000 + kSeeds - 1 << ": mean J(16) " << small_mean
            << ", mean J(512) " << large_mean << ", paired difference " << mean << " (SE " << se
            << ")\n";
  EXPECT_GT(mean, -kZ99 * se);
}

// Bad input is refused with its own status and message, the robot is told
// to stop, the warm start is kept, and the next good input plans again.
TEST(MppiPlanner, RefusesNonFiniteInputAndRecovers) {
  MppiPlanner planner(EmptyMapParams(64, 1), AgentModelParams{}, {});
  planner.Plan(Eigen::Vector3d::Zero(), {});
  const Eigen::Matrix2Xd before = planner.nominal();
  std::vector<AgentBelief> agents(2);
  agents[1].mean.y() = std::nan("");
  PlanResult r = planner.Plan(Eigen::Vector3d::Zero(), agents);
  EXPECT_EQ(r.status, PlanStatus::kInvalidBelief);
  EXPECT_EQ(r.message, "agents[1].mean is not finite");
  EXPECT_EQ(r.command, Eigen::Vector2d::Zero());
  EXPECT_TRUE(planner.nominal() == before);
  agents[1].mean.y() = 0.0;
  agents[0].cov(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner.Plan(Eigen::Vector3d::Zero(), agents).message,
            "agents[0].covariance is not finite");
  agents[0].cov(0, 1) = 0.0;
  agents[1].radius = std::nan("");
  EXPECT_EQ(planner.Plan(Eigen::Vector3d::Zero(), agents).message,
            "agents[1].radius is not finite");
  r = planner.Plan(Eigen::Vector3d(std::nan(""), 0.0, 0.0), {});
  EXPECT_EQ(r.status, PlanStatus::kInvalidRobotState);
  EXPECT_STREQ(PlanStatusName(r.status), "invalid_robot_state");
  r = planner.Plan(Eigen::Vector3d::Zero(), {});
  EXPECT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(r.command.allFinite());
  EXPECT_GT(r.command.norm(), 0.0);
}

TEST(MppiWeights, NonFiniteCostsGetWeightZero) {
  MppiParams p;
  std::vector<double> w;
  const double nan = std::nan("");
  EXPECT_DOUBLE_EQ(MppiWeights(p, {2.0, nan, 1.0, std::numeric_limits<double>::infinity()}, &w),
                   1.0 + std::exp(-1.0 / p.lambda));
  EXPECT_EQ(w[1], 0.0);
  EXPECT_EQ(w[2], 1.0);
  EXPECT_EQ(w[3], 0.0);
  EXPECT_EQ(MppiWeights(p, {nan, nan}, &w), 0.0);
}

TEST(MppiWeights, FiniteForCostsThatSpanMoreThanTheDoubleRange) {
  // A shard of +-1e308 (a faulty worker): max - min overflows; every weight
  // must stay finite, the best sample weighs 1, for every weighting.
  const std::vector<double> costs{1e308, -1e308, 5.0, 1e308, -std::numeric_limits<double>::infinity()};
  for (const bool normalize : {true, false}) {
    for (const double target : {0.0, 0.3}) {
      MppiParams p;
      p.normalize_costs = normalize;
      p.target_ess = target;
      std::vector<double> w;
      const double sum = MppiWeights(p, costs, &w);
      SCOPED_TRACE(std::string(normalize ? "normalised" : "raw") + ", target_ess " +
                   std::to_string(target));
      EXPECT_TRUE(std::isfinite(sum));
      for (double x : w) EXPECT_TRUE(std::isfinite(x));
      EXPECT_EQ(w[1], 1.0);
      EXPECT_EQ(w[4], 0.0);
    }
  }
}

TEST(MppiPlanner, RejectsBadParameters) {
  PlannerParams p;
  p.mppi.samples = -3;
  try {
    MppiPlanner planner(p, AgentModelParams{}, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mppi.samples must be in [1, 1000000], got -3");
  }
  p = PlannerParams{};
  p.mppi.lambda = std::nan("");
  EXPECT_THROW(MppiPlanner(p, AgentModelParams{}, {}), std::invalid_argument);
  for (const double rho : {-0.1, 1.0, std::nan("")}) {
    p = PlannerParams{};
    p.mppi.noise_correlation = rho;
    EXPECT_THROW(MppiPlanner(p, AgentModelParams{}, {}), std::invalid_argument) << rho;
  }
  // Sizes beyond what a process should try to allocate.
  p = PlannerParams{};
  p.mppi.samples = 1'000'000;
  p.mppi.horizon = 1000;
  try {
    MppiPlanner planner(p, AgentModelParams{}, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "mppi.samples * mppi.horizon must be at most 2^28: the control samples alone "
                 "would take 15258 MiB, more than 4 GiB, got 1000000000");
  }
  p = PlannerParams{};
  p.mppi.threads = 100'000;
  EXPECT_THROW(MppiPlanner(p, AgentModelParams{}, {}), std::invalid_argument);
  // Standoffs: the ring of time / dt positions is bounded, the gain raises.
  for (const StandoffParams& standoff :
       {StandoffParams{-1.0, 0.3, 25.0, 0.2}, StandoffParams{5001.0, 0.3, 25.0, 0.2},  // > 1e5 dt
        StandoffParams{1.0, 0.0, 25.0, 0.2}, StandoffParams{1.0, 0.3, 0.5, 0.2},
        StandoffParams{1.0, 0.3, NAN, 0.2}, StandoffParams{1.0, 0.3, 25.0, 0.0},
        StandoffParams{1.0, 0.3, 25.0, 1.5}}) {
    p = PlannerParams{};
    p.cost.standoff = standoff;
    EXPECT_THROW(MppiPlanner(p, AgentModelParams{}, {}), std::invalid_argument)
        << standoff.time << " " << standoff.distance << " " << standoff.obstruction_gain << " "
        << standoff.held_back;
  }
}

// Standoffs (cost.standoff): once the robot has moved less than `distance`
// over `time` with someone held back near it, the iteration's obstruction
// scale is the gain, and stays so for `time` after the last such
// iteration; Reset starts over; a warm-up changes nothing.
TEST(MppiPlanner, StandoffRaisesTheObstructionScaleAfterStandingStill) {
  PlannerParams p = EmptyMapParams(16, 1);
  p.cost.standoff = {0.25, 0.3, 25.0, 0.2};  // 5 periods of 0.05 s: a ring of 6 positions
  const AgentModelParams model;              // u_nominal (3, 0), influence radius 2 m
  // A person 1 m ahead of the robot, walking its way at `speed` [m/s].
  auto scale_at = [&](MppiPlanner* planner, double x, double speed = 0.0, double ahead = 1.0) {
    AgentBelief person;
    person.mean = {x + ahead, 0.0};
    person.velocity = {speed, 0.0};
    PlanResult r;
    EXPECT_TRUE(planner->Begin(Eigen::Vector3d(x, 0.0, 0.0), {person}, &r));
    return planner->input().obstruction_scale;
  };
  MppiPlanner planner(p, model, {});
  // Creeping at 0.29 m per 0.25 s: below the distance.
  std::vector<double> scales;
  for (int i = 0; i < 6; ++i) scales.push_back(scale_at(&planner, 0.058 * i));
  EXPECT_EQ(scales, (std::vector<double>{1, 1, 1, 1, 1, 25}));
  EXPECT_TRUE(planner.WarmUp(Eigen::Vector3d(9.0, 9.0, 0.0), {}));  // a jump: would end it
  // Moving on, 0.5 m a period: 5 more periods at the gain, then 1.
  scales.clear();
  for (int i = 0; i < 7; ++i) scales.push_back(scale_at(&planner, 1.0 + 0.5 * i));
  EXPECT_EQ(scales, (std::vector<double>{25, 25, 25, 25, 25, 1, 1}));
  // Standing still again, then Reset: the ring must fill again first.
  for (int i = 0; i < 6; ++i) scale_at(&planner, 5.0);
  EXPECT_EQ(scale_at(&planner, 5.0), 25.0);
  planner.Reset();
  scales.clear();
  for (int i = 0; i < 6; ++i) scales.push_back(scale_at(&planner, 5.0));
  EXPECT_EQ(scales, (std::vector<double>{1, 1, 1, 1, 1, 25}));
  // Not a standoff: moved exactly the distance (binary-exact values); the
  // person walking at more than 0.2 of the nominal speed (0.6 m/s), or 2 m
  // away (the influence radius), or nobody; or the planner takes each
  // person's velocity as their nominal one.
  auto never = [&](const PlannerParams& q, double step, double speed, double ahead,
                   bool anybody = true) {
    MppiPlanner fresh(q, model, {});
    for (int i = 0; i < 8; ++i) {
      if (anybody) {
        EXPECT_EQ(scale_at(&fresh, step * i, speed, ahead), 1.0) << i;
      } else {
        PlanResult r;
        fresh.Begin(Eigen::Vector3d::Zero(), {}, &r);
        EXPECT_EQ(fresh.input().obstruction_scale, 1.0) << i;
      }
    }
  };
  PlannerParams exact = p;
  exact.cost.standoff.distance = 0.3125;
  never(exact, 0.0625, 0.0, 1.0);
  never(p, 0.0, 0.61, 1.0);
  never(p, 0.0, 0.0, 2.0);
  never(p, 0.0, 0.0, 1.0, false);
  PlannerParams own_ways = p;
  own_ways.prediction.nominal_from_belief = true;
  never(own_ways, 0.0, 0.0, 1.0);
  // Off (time 0, the default): always 1.
  never(EmptyMapParams(16, 1), 0.0, 0.0, 1.0);
  // Just below 0.2 of the nominal speed: held back.
  MppiPlanner slow(p, model, {});
  for (int i = 0; i < 5; ++i) scale_at(&slow, 0.0, 0.599);
  EXPECT_EQ(scale_at(&slow, 0.0, 0.599), 25.0);
}

}  // namespace
}  // namespace sigmaplan
