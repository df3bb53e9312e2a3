#include "simulator/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "planner/counter_rng.h"
#include "planner/mppi.h"
#include "planner/robot_model.h"
#include "simulator/episode.h"
#include "simulator/test/small_case1.h"

namespace sigmaplan {
namespace {

Scenario SmallCase1() { return testing::SmallCase1(12); }

TEST(World, StampsAreStepTimesDtInNanoseconds) {
  EXPECT_EQ(StepStampNs(0.05, 0), 0);
  EXPECT_EQ(StepStampNs(0.05, 1), 50'000'000);
  EXPECT_EQ(StepStampNs(0.05, 70), 3'500'000'000);
  EXPECT_EQ(StepStampNs(0.1, 3), 300'000'000);
}

// Step is the sequence RunEpisode has always run: clip the command, move the
// people against the robot's position before it moves, then the robot.
TEST(World, StepIsClipThenPeopleThenRobot) {
  const Scenario s = Case1PaperScenario();
  World world(s, 9);
  Eigen::Vector3d robot = s.robot_start;
  TruthAgents truth = InitialTruthAgents(s);
  EXPECT_EQ(world.robot(), robot);
  EXPECT_EQ(world.agents().position, truth.position);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(world.step(), k);
    EXPECT_EQ(world.stamp_ns(), k * 50'000'000LL);
    const Eigen::Vector2d command(-7.0 + k, 0.3 * k);  // x beyond u_max at first
    const Eigen::Vector2d u = ClipControl(s.planner.robot, command);
    StepTruthAgents(s, 9, k, robot.head<2>(), &truth);
    robot = RobotStep(s.planner.robot.kind, robot, u, s.dt);
    EXPECT_EQ(world.Step(command), u);
    EXPECT_EQ(world.robot(), robot);
    EXPECT_EQ(world.agents().position, truth.position);
    EXPECT_EQ(world.agents().velocity, truth.velocity);
  }
  EXPECT_EQ(ClipControl(s.planner.robot, Eigen::Vector2d(-7.0, 0.0)).x(), -4.0);
}

TEST(World, ExactSensorByDefault) {
  const Scenario s = Case1PaperScenario();
  World world(s, 1);
  world.Step(Eigen::Vector2d(-1.0, -1.0));
  const std::vector<Detection> d = world.Detections();
  ASSERT_EQ(d.size(), s.agents.size());
  for (size_t a = 0; a < d.size(); ++a) {
    EXPECT_EQ(d[a].id, a);
    EXPECT_EQ(d[a].position, world.agents().position[a]);
    EXPECT_FALSE(d[a].has_covariance);
  }
}

// The noise is std * the first two normals of key (seed, step, kSensor,
// agent): a pure function of the state, so any process gets the same bits.
TEST(World, NoisySensorIsKeyedByStepAndAgent) {
  Scenario s = Case1PaperScenario();
  s.sensor.position_std = 0.2;
  World world(s, 3);
  world.Step(Eigen::Vector2d::Zero());
  world.Step(Eigen::Vector2d::Zero());
  const std::vector<Detection> d = world.Detections();
  const std::vector<Detection> again = world.Detections();
  ASSERT_EQ(d.size(), s.agents.size());
  for (size_t a = 0; a < d.size(); ++a) {
    const auto n = Normals4({3, 2, 0, 0, RngPurpose::kSensor, static_cast<std::uint32_t>(a)});
    EXPECT_EQ(d[a].position, world.agents().position[a] + 0.2 * Eigen::Vector2d(n[0], n[1]));
    EXPECT_EQ(again[a].position, d[a].position);
    EXPECT_TRUE(d[a].has_covariance);
    EXPECT_EQ(d[a].covariance, Eigen::Matrix2d((0.2 * 0.2) * Eigen::Matrix2d::Identity()));
  }
  // The sensor stream is not the ground-truth stream of the same step.
  const auto truth = Normals4({3, 2, 0, 0, RngPurpose::kTruth, 0});
  const auto sensor = Normals4({3, 2, 0, 0, RngPurpose::kSensor, 0});
  EXPECT_NE(truth[0], sensor[0]);
}

// Sample statistics of the sensor noise over 10 agents x 400 steps (8000
// draws): mean within 4 standard errors of 0 and variance within 4 standard
// errors of std² (normal: se of the variance is std² sqrt(2 / n)).
TEST(World, SensorNoiseHasTheConfiguredSpread) {
  Scenario s = Case1PaperScenario();
  s.sensor.position_std = 0.3;
  s.truth.model.noise_alpha = 0.0;
  World world(s, 11);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    const std::vector<Detection> d = world.Detections();
    for (size_t a = 0; a < d.size(); ++a) {
      const Eigen::Vector2d e = d[a].position - world.agents().position[a];
      sum += e.x() + e.y();
      sum_sq += e.squaredNorm();
      n += 2;
    }
    world.Step(Eigen::Vector2d::Zero());
  }
  const double var = 0.09;
  EXPECT_NEAR(sum / n, 0.0, 4.0 * std::sqrt(var / n));
  EXPECT_NEAR(sum_sq / n, var, 4.0 * var * std::sqrt(2.0 / n));
}

TEST(World, RefusesABadScenario) {
  Scenario s = Case1PaperScenario();
  s.sensor.position_std = -0.1;
  try {
    World world(s, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "sensor.position_std must be >= 0, got -0.1");
  }
  s = Case1PaperScenario();
  s.tracker.belief_variance = -1.0;
  EXPECT_THROW(World(s, 1), std::invalid_argument);
  s = Case1PaperScenario();
  s.tracker.max_agents = 9;
  try {
    ValidateScenario(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker.max_agents must be at least the number of agents (10), got 9");
  }
}

// A person walks their route at their speed, heads for the next waypoint
// within kWaypointReached of one, and stops at the end unless it loops.
TEST(World, PeopleWalkTheirRoutesAtTheirSpeed) {
  Scenario s;
  s.truth.model.noise_alpha = 0.0;  // deterministic: positions by hand
  s.truth.model.gain = 0.0;         // no field: the desired velocity is the velocity
  s.truth.model.u_max = 10.0;
  AgentStart a;
  a.position = {0.0, 0.0};
  a.route = {{1.0, 0.0}, {1.0, 1.0}};
  a.speed = 2.0;
  s.agents = {a};
  int next = 0;
  EXPECT_EQ(DesiredVelocity(s, a, {0.0, 0.0}, &next), Eigen::Vector2d(2.0, 0.0));
  EXPECT_EQ(next, 0);
  // Within reach of the first waypoint: towards the second.
  const Eigen::Vector2d v = DesiredVelocity(s, a, {0.8, 0.0}, &next);
  EXPECT_EQ(next, 1);
  EXPECT_NEAR(v.norm(), 2.0, 1e-12);
  EXPECT_NEAR(std::atan2(v.y(), v.x()), std::atan2(1.0, 0.2), 1e-12);
  // Past the last waypoint: stopped; with a loop: the first again.
  EXPECT_EQ(DesiredVelocity(s, a, {1.0, 0.9}, &next), Eigen::Vector2d::Zero());
  EXPECT_EQ(next, 2);
  a.loop = true;
  next = 1;
  const Eigen::Vector2d back = DesiredVelocity(s, a, {1.0, 0.9}, &next);
  EXPECT_EQ(next, 0);
  EXPECT_NEAR(back.x(), 0.0, 1e-12);
  EXPECT_NEAR(back.y(), -2.0, 1e-12);
  // No route: the model's u_nominal, rescaled to the person's speed if set.
  AgentStart plain;
  EXPECT_EQ(DesiredVelocity(s, plain, {5.0, 5.0}, &next), s.truth.model.u_nominal);
  plain.speed = 1.5;
  EXPECT_NEAR((DesiredVelocity(s, plain, {5.0, 5.0}, &next) -
               1.5 * s.truth.model.u_nominal.normalized()).norm(), 0.0, 1e-15);

  // Stepped by the World: 0.1 m per step along x, then up the second leg.
  s.agents[0].loop = false;
  s.planner.robot.u_max = {1e-9, 1e-9};
  World world(s, 1);
  for (int k = 0; k < 5; ++k) world.Step({0.0, 0.0});
  EXPECT_NEAR(world.agents().position[0].x(), 0.5, 1e-12);
  EXPECT_NEAR(world.agents().position[0].y(), 0.0, 1e-12);
  for (int k = 0; k < 40; ++k) world.Step({0.0, 0.0});
  EXPECT_EQ(world.agents().waypoint[0], 2);  // arrived and stopped
  EXPECT_NEAR((world.agents().position[0] - Eigen::Vector2d(1.0, 1.0)).norm(), 0.0,
              kWaypointReached);
}

// A person with an enter_time is not there before it: not detected, not in
// the metrics, not moving; then they appear at their start.
TEST(World, PeopleEnterAtTheirTime) {
  Scenario s;
  s.truth.model.noise_alpha = 0.0;
  AgentStart early, late;
  early.position = {-3.0, 0.0};
  late.position = {3.0, 0.0};
  late.enter_time = 0.1;  // step 2 at dt 0.05
  s.agents = {early, late};
  World world(s, 1);
  ASSERT_EQ(world.Detections().size(), 1u);
  EXPECT_EQ(world.Detections()[0].id, 0u);
  std::vector<std::uint32_t> ids;
  EXPECT_EQ(world.agents().Present(&ids).size(), 1u);
  world.Step({0.0, 0.0});
  world.Step({0.0, 0.0});
  EXPECT_EQ(world.agents().position[1], late.position);  // not moved while away
  ASSERT_EQ(world.Detections().size(), 2u);
  EXPECT_EQ(world.Detections()[1].id, 1u);
  world.Step({0.0, 0.0});
  EXPECT_NE(world.agents().position[1], late.position);
  EXPECT_EQ(world.agents().Present(&ids).size(), 2u);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0, 1}));
}

// A person's own modes replace the model's: one who never attends walks
// past the robot at their nominal velocity, one who does is pushed aside.
TEST(World, PeopleWithModesOfTheirOwn) {
  Scenario s;
  s.truth.model.noise_alpha = 0.0;
  s.robot_start = {0.5, 0.2, 0.0};
  AgentStart attends, distracted;
  distracted.modes = std::vector<Mode>{Mode{"inattentive", {}, false}};
  s.agents = {attends, distracted};
  World world(s, 1);
  world.Step({0.0, 0.0});
  const double dt = s.dt;
  EXPECT_NEAR((world.agents().position[1] - dt * s.truth.model.u_nominal).norm(), 0.0, 1e-12);
  EXPECT_GT((world.agents().position[0] - dt * s.truth.model.u_nominal).norm(), 1e-3);
  // The last mode has activations: the modes do not cover every state.
  s.agents[1].modes = std::vector<Mode>{Mode{"attentive", {Activation{}}, true}};
  EXPECT_THROW(World(s, 1), std::invalid_argument);
}

TEST(World, RefusesABadRoute) {
  Scenario s;
  AgentStart a;
  a.loop = true;
  s.agents = {a};
  EXPECT_THROW(World(s, 1), std::invalid_argument);  // a loop without a route
  s.agents[0].loop = false;
  s.agents[0].route = {{std::nan(""), 0.0}};
  EXPECT_THROW(World(s, 1), std::invalid_argument);
  s.agents[0].route.clear();
  s.agents[0].speed = -1.0;
  EXPECT_THROW(World(s, 1), std::invalid_argument);
}

TEST(WorldMetrics, Distances) {
  const Eigen::Vector2d p(0.0, 0.0);
  EXPECT_EQ(MinAgentDistance(p, {Eigen::Vector2d(3.0, 4.0), Eigen::Vector2d(0.0, -2.0)}), 2.0);
  EXPECT_EQ(MinAgentDistance(p, {}), std::numeric_limits<double>::infinity());
  // Bodies: 5 - (0.3 + 0.5) = 4.2 and 2 - (0.3 + 0.1) = 1.6.
  EXPECT_NEAR(MinAgentClearance(p, 0.3, {Eigen::Vector2d(3.0, 4.0), Eigen::Vector2d(0.0, -2.0)},
                                {0.5, 0.1}),
              1.6, 1e-15);
  EXPECT_EQ(MinAgentClearance(p, 0.3, {}, {}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(MinObstacleDistance(p, {Circle{{0.0, 3.0}, 1.0}, Circle{{0.5, 0.0}, 1.0}}), -0.5);
}

// What the process pipeline will run in lockstep (world -> detections ->
// tracker -> beliefs -> planner -> command), written out by hand, gives the
// same bits as RunEpisode, for the paper defaults and for a noisy sensor
// with a Kalman tracker.
TEST(World, HandWrittenLoopReproducesRunEpisode) {
  for (const bool noisy : {false, true}) {
    SCOPED_TRACE(noisy ? "noisy sensor, kalman" : "paper defaults");
    Scenario s = SmallCase1();
    if (noisy) {
      s.sensor.position_std = 0.1;
      s.tracker.kind = TrackerKind::kKalman;
    }
    EpisodeOptions options;
    options.seed = 5;
    const EpisodeResult episode = RunEpisode(s, options);

    PlannerParams params = s.planner;
    params.mppi.seed = options.seed;
    MppiPlanner planner(params, s.predictor_model, s.obstacles);
    World world(s, options.seed);
    AgentTracker tracker(s.tracker);
    ASSERT_EQ(episode.steps.size(), static_cast<size_t>(s.episode_steps));
    for (int k = 0; k < s.episode_steps; ++k) {
      const TrackerUpdate update = tracker.Update(world.stamp_ns(), world.Detections());
      EXPECT_EQ(update.accepted, 10);
      std::vector<AgentBelief> beliefs;
      for (const TrackedBelief& t : tracker.Beliefs(world.stamp_ns())) {
        beliefs.push_back(AgentBelief{t.mean, t.cov, t.velocity});
      }
      const PlanResult plan = planner.Plan(world.robot(), beliefs);
      EXPECT_EQ(world.Step(plan.command), episode.steps[k].command);
      EXPECT_EQ(world.robot(), episode.steps[k].robot);
      EXPECT_EQ(world.agents().position, episode.steps[k].agents);
    }
  }
}

// The noisy sensor and the Kalman tracker change what the planner sees.
TEST(World, SensorAndTrackerOptionsChangeTheEpisode) {
  const Scenario paper = SmallCase1();
  Scenario noisy = paper;
  noisy.sensor.position_std = 0.1;
  Scenario kalman = paper;
  kalman.tracker.kind = TrackerKind::kKalman;
  const EpisodeResult a = RunEpisode(paper, EpisodeOptions{});
  const EpisodeResult b = RunEpisode(noisy, EpisodeOptions{});
  const EpisodeResult c = RunEpisode(kalman, EpisodeOptions{});
  EXPECT_NE(a.steps.back().robot, b.steps.back().robot);
  EXPECT_NE(a.steps.back().robot, c.steps.back().robot);
  // The people do not depend on the sensor until the robot moves differently.
  EXPECT_EQ(a.steps[0].agents, b.steps[0].agents);
}

}  // namespace
}  // namespace sigmaplan
