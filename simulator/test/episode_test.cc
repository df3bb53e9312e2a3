#include "simulator/episode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "simulator/test/small_case1.h"

namespace sigmaplan {
namespace {

Scenario SmallCase1() { return testing::SmallCase1(15); }

TEST(Episode, SameSeedSameTrajectoryDifferentSeedDifferent) {
  const Scenario s = SmallCase1();
  EpisodeOptions o;
  o.seed = 4;
  const EpisodeResult a = RunEpisode(s, o), b = RunEpisode(s, o);
  o.seed = 5;
  const EpisodeResult c = RunEpisode(s, o);
  ASSERT_EQ(a.steps.size(), 15u);
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].robot, b.steps[i].robot);
    EXPECT_EQ(a.steps[i].agents, b.steps[i].agents);
  }
  EXPECT_NE(a.steps.back().robot, c.steps.back().robot);
}

TEST(Episode, SummaryAgreesWithTheSteps) {
  const EpisodeResult r = RunEpisode(SmallCase1(), EpisodeOptions{});
  double min_agent = 1e9, min_obstacle = 1e9, cost = 0.0;
  int below = 0;
  for (const StepMetrics& m : r.steps) {
    min_agent = std::min(min_agent, m.min_agent_distance);
    min_obstacle = std::min(min_obstacle, m.min_obstacle_distance);
    cost += m.stage_cost;
    below += m.min_agent_distance < 0.5;
    EXPECT_TRUE(std::isfinite(m.predicted_min_lcb));
  }
  EXPECT_EQ(r.summary.min_agent_distance, min_agent);
  EXPECT_EQ(r.summary.min_obstacle_distance, min_obstacle);
  EXPECT_NEAR(r.summary.cumulative_cost, cost, 1e-9 * cost);
  EXPECT_EQ(r.summary.agent_steps_below[2], below);
  EXPECT_NEAR(r.steps.back().time, 15 * 0.05, 1e-12);
}

TEST(Episode, StopsAtTheGoal) {
  // No people, no obstacles, the goal 1 m away: MPPI drives there, then the
  // goal checker holds the robot (zero command, no planner call) to the end.
  Scenario s = testing::SmallCase1(60);
  s.agents.clear();
  s.obstacles.clear();
  s.robot_start = {0.0, 0.0, 0.0};
  s.planner.cost.goal = {1.0, 0.0};
  s.planner.cost.goal_weight = 2.0;
  s.goal_checker.xy_tolerance = 0.2;
  const EpisodeResult r = RunEpisode(s, EpisodeOptions{});
  ASSERT_TRUE(r.summary.goal_reached);
  size_t reached = 0;
  while ((r.steps[reached].robot.head<2>() - s.planner.cost.goal).norm() > 0.2) ++reached;
  ASSERT_LT(reached + 1, r.steps.size());
  // The step after the robot first stood within the tolerance: zero from then on.
  for (size_t i = reached + 1; i < r.steps.size(); ++i) {
    EXPECT_EQ(r.steps[i].command, Eigen::Vector2d::Zero()) << "step " << i;
    EXPECT_EQ(r.steps[i].planner_ms, 0.0) << "step " << i;
    EXPECT_EQ(r.steps[i].robot, r.steps[reached].robot) << "step " << i;
  }
}

TEST(Episode, RecordedForecastsReadThePlannerAndChangeNothing) {
  Scenario s = SmallCase1();
  s.planner.prediction.max_predicted = 3;  // the nearest three of the ten people
  EpisodeOptions o;
  o.seed = 3;
  const EpisodeResult plain = RunEpisode(s, o);
  o.record_forecasts = true;
  o.recorded_samples = 5;
  const EpisodeResult r = RunEpisode(s, o);
  EXPECT_TRUE(plain.forecasts.empty());
  ASSERT_EQ(r.steps.size(), plain.steps.size());
  ASSERT_EQ(r.forecasts.size(), r.steps.size());
  const int h = s.planner.mppi.horizon;
  for (size_t i = 0; i < r.steps.size(); ++i) {
    SCOPED_TRACE("step " + std::to_string(i));
    EXPECT_EQ(r.steps[i].robot, plain.steps[i].robot);
    EXPECT_EQ(r.steps[i].command, plain.steps[i].command);
    EXPECT_EQ(r.steps[i].agents, plain.steps[i].agents);
    EXPECT_EQ(r.steps[i].predicted_min_lcb, plain.steps[i].predicted_min_lcb);
    const StepForecast& f = r.forecasts[i];
    const Eigen::Vector2d robot =
        i == 0 ? Eigen::Vector2d(s.robot_start.head<2>()) : r.steps[i - 1].robot.head<2>();
    // The people as the planner planned: where the previous step left them.
    if (i > 0) {
      EXPECT_EQ(f.truth, r.steps[i - 1].agents);
    }
    EXPECT_EQ(f.truth.size(), f.truth_ids.size());
    ASSERT_EQ(f.plan.cols(), h + 1);
    EXPECT_EQ(Eigen::Vector2d(f.plan.col(0)), robot);
    // The nearest three (exact sensor, direct tracker: beliefs at the true positions).
    ASSERT_EQ(f.predicted_ids.size(), 3u);
    ASSERT_EQ(f.moments.size(), static_cast<size_t>(h + 1));
    for (const std::vector<AgentMoments>& at_k : f.moments) ASSERT_EQ(at_k.size(), 3u);
    double farthest = 0.0;
    for (const AgentMoments& m : f.moments[0]) {
      farthest = std::max(farthest, (m.mean - robot).norm());
      EXPECT_EQ(m.cov, s.tracker.belief_variance * Eigen::Matrix2d::Identity());
    }
    for (size_t a = 0; a < f.truth.size(); ++a) {
      const bool predicted =
          std::count(f.predicted_ids.begin(), f.predicted_ids.end(), f.truth_ids[a]) > 0;
      if (!predicted) {
        EXPECT_GE((f.truth[a] - robot).norm(), farthest);
      }
    }
    // Five of M = 48, evenly spread, each from the robot.
    EXPECT_EQ(f.sample_index, (std::vector<int>{0, 11, 23, 35, 47}));
    ASSERT_EQ(f.samples.size(), 5u);
    for (size_t j = 0; j < f.samples.size(); ++j) {
      ASSERT_EQ(f.samples[j].cols(), h + 1);
      EXPECT_EQ(Eigen::Vector2d(f.samples[j].col(0)), robot);
      EXPECT_TRUE(std::isfinite(f.sample_cost[j]));
      EXPECT_GE(f.sample_weight[j], 0.0);
      EXPECT_LE(f.sample_weight[j], 1.0);
    }
  }
}

Scenario NoiselessOpenWorld() {
  Scenario s = Case1PaperScenario();
  s.truth.model.noise_alpha = 0.0;
  s.obstacles.clear();
  s.agents.resize(1);  // placed by OneAgentAt
  return s;
}

TruthAgents OneAgentAt(const Scenario& s, const Eigen::Vector2d& p) {
  TruthAgents t = InitialTruthAgents(s);
  t.position = {p};
  return t;
}

// Without noise and far from robot and obstacles, a true agent walks at u_nom.
TEST(TruthAgents, NoiselessAgentsWalkAtTheNominalVelocity) {
  const Scenario s = NoiselessOpenWorld();
  TruthAgents t = OneAgentAt(s, {-20.0, 0.0});
  StepTruthAgents(s, 1, 0, Eigen::Vector2d(10.0, 10.0), &t);
  EXPECT_NEAR(
      (t.position[0] - (Eigen::Vector2d(-20.0, 0.0) + s.dt * s.truth.model.u_nominal)).norm(), 0.0,
      1e-15);
}

// The ground truth reacts to the actual robot: an agent next to it is pushed
// away, with the potential field and with social forces.
TEST(TruthAgents, ReactToTheRobot) {
  for (bool social_force : {false, true}) {
    Scenario s = NoiselessOpenWorld();
    s.truth.social_force = social_force;
    TruthAgents pushed = OneAgentAt(s, Eigen::Vector2d::Zero());
    TruthAgents free = pushed;
    StepTruthAgents(s, 1, 0, Eigen::Vector2d(0.0, -0.5), &pushed);
    StepTruthAgents(s, 1, 0, Eigen::Vector2d(0.0, -5.0), &free);
    EXPECT_GT(pushed.position[0].y(), free.position[0].y() + 1e-3)
        << "social force " << social_force;
  }
}

// Social force: from rest, the velocity relaxes to the desired one with time
// constant tau (exact discrete solution v_k = v_d (1 - (1 - dt/tau)^k)).
TEST(SocialForceAgents, RelaxToTheDesiredVelocity) {
  Scenario s = NoiselessOpenWorld();
  s.truth.social_force = true;
  TruthAgents t = OneAgentAt(s, {-20.0, 0.0});
  t.velocity[0].setZero();
  const Eigen::Vector2d far_robot(50.0, 50.0);
  for (int k = 0; k < 10; ++k) StepTruthAgents(s, 1, k, far_robot, &t);
  const double expected = 1.0 - std::pow(1.0 - s.dt / s.truth.force.relaxation_time, 10);
  EXPECT_NEAR(t.velocity[0].x(), s.truth.model.u_nominal.x() * expected, 1e-9);
  EXPECT_NEAR(t.velocity[0].y(), 0.0, 1e-12);
}

// Social force: an obstacle ahead deflects the agent; speed stays bounded.
TEST(SocialForceAgents, ObstaclesRepelAndSpeedIsBounded) {
  Scenario s = NoiselessOpenWorld();
  s.truth.social_force = true;
  s.obstacles = {Circle{{0.5, 0.1}, 0.3}};
  TruthAgents t = OneAgentAt(s, Eigen::Vector2d::Zero());
  const Eigen::Vector2d far_robot(50.0, 50.0);
  for (int k = 0; k < 10; ++k) {
    StepTruthAgents(s, 1, k, far_robot, &t);
    EXPECT_LE(t.velocity[0].norm(),
              s.truth.force.max_speed_factor * s.truth.model.u_nominal.norm() + 1e-12);
  }
  EXPECT_LT(t.position[0].y(), 0.0);  // pushed below the obstacle centre line
}

// Contacts with each person's own radius, by hand: two people who stand
// still (no nominal velocity, gain or noise) by a robot that stays at the
// origin, cost.robot_radius 0.2. A at (0.5, 0) with radius 0.2: clearance
// 0.5 - 0.4 = 0.1, no contact (closer than the 0.6 m of two 0.3 m bodies
// all the same); B at (0, 0.45) with the default cost.agent_radius 0.3:
// 0.45 - 0.5 = -0.05, a contact.
// A person who does not stop for the robot (gain 0) walks straight at it
// while it stands at its goal: it stays and is walked into with
// goal_give_way_time 0 (Nav2's stop), and steps aside with the default 2 s.
TEST(Episode, GivesWayAtTheGoalToAPersonWalkingIntoIt) {
  Scenario s = testing::SmallCase1(160);
  s.planner.mppi.samples = 256;
  s.obstacles.clear();
  s.robot_start = {0.0, 0.0, 0.0};
  s.planner.cost.goal = {0.0, 0.0};
  s.planner.cost.goal_weight = 2.0;
  s.planner.cost.robot_radius = 0.2;
  s.planner.cost.agent_radius = 0.2;
  for (AgentModelParams* m : {&s.truth.model, &s.predictor_model}) {
    m->u_nominal = {-1.0, 0.0};
    m->gain = 0.0;
    m->noise_alpha = 0.1;  // a realistic person's, not the paper's 80
  }
  s.agents.assign(1, AgentStart{});
  s.agents[0].position = {3.0, 0.05};
  Scenario stays = s;
  stays.goal_checker.give_way_time = 0.0;
  const EpisodeResult stayed = RunEpisode(stays, EpisodeOptions{});
  ASSERT_TRUE(stayed.summary.goal_reached);
  EXPECT_GT(stayed.summary.contact_steps, 0);
  for (const StepMetrics& m : stayed.steps) EXPECT_EQ(m.command, Eigen::Vector2d::Zero());

  ASSERT_EQ(s.goal_checker.give_way_time, 2.0);  // the default
  const EpisodeResult gave_way = RunEpisode(s, EpisodeOptions{});
  EXPECT_EQ(gave_way.summary.contact_steps, 0);
  EXPECT_GT(gave_way.summary.min_agent_clearance, 0.0);
  // The person is 5 m past the goal at the end: the robot is back at it
  // (within the tolerance, plus the last step's travel).
  EXPECT_GT((gave_way.steps[60].robot - s.robot_start).head<2>().norm(), 0.5);
  EXPECT_LT(gave_way.steps.back().robot.head<2>().norm(), s.goal_checker.xy_tolerance + 0.05);
  EXPECT_EQ(gave_way.steps.back().command, Eigen::Vector2d::Zero());
}

TEST(Episode, ContactsUseEachPersonsRadius) {
  Scenario s = testing::SmallCase1(2);
  s.obstacles.clear();
  s.robot_start = {0.0, 0.0, 0.0};
  s.planner.cost.goal = {0.0, 0.0};
  s.planner.cost.robot_radius = 0.2;
  s.planner.cost.agent_radius = 0.3;
  s.truth.model.u_nominal = {0.0, 0.0};
  s.truth.model.gain = 0.0;
  s.truth.model.noise_alpha = 0.0;
  s.agents.assign(2, AgentStart{});
  s.agents[0].position = {0.5, 0.0};
  s.agents[0].radius = 0.2;
  s.agents[1].position = {0.0, 0.45};
  World world(s, 1);
  EpisodeResult r = StartEpisode(s);
  RecordStep(world, world.Step(Eigen::Vector2d::Zero()), 0.0, 0.0, &r);
  ASSERT_EQ(r.steps.size(), 1u);
  ASSERT_EQ(r.steps[0].agents[0], Eigen::Vector2d(0.5, 0.0));
  ASSERT_EQ(r.steps[0].agents[1], Eigen::Vector2d(0.0, 0.45));
  EXPECT_NEAR(r.steps[0].min_agent_clearance, -0.05, 1e-12);
  EXPECT_NEAR(r.steps[0].min_agent_distance, 0.45, 1e-12);
  EXPECT_EQ(r.summary.contact_steps, 1);
  // The robot stands at its goal: reached at this step, so the next
  // contact is one after the goal.
  EXPECT_EQ(r.summary.contact_steps_before_goal, 1);
  EXPECT_TRUE(r.summary.goal_reached);
  // The true stage cost measures each person with their radius too.
  double total, qc;
  const std::vector<double> radii{0.2, 0.3};
  TrueStageCost(s.planner.cost, s.obstacles, Eigen::Vector2d::Zero(), r.steps[0].agents, &total,
                &qc, &radii);
  EXPECT_EQ(r.steps[0].stage_cost, total);
  RecordStep(world, world.Step(Eigen::Vector2d::Zero()), 0.0, 0.0, &r);
  EXPECT_EQ(r.summary.contact_steps, 2);
  EXPECT_EQ(r.summary.contact_steps_before_goal, 1);

  s.agents[1].radius = 0.1;  // B: 0.45 - 0.3 = 0.15; A's 0.1 is the closest
  World smaller(s, 1);
  EpisodeResult q = StartEpisode(s);
  RecordStep(smaller, smaller.Step(Eigen::Vector2d::Zero()), 0.0, 0.0, &q);
  EXPECT_NEAR(q.steps[0].min_agent_clearance, 0.1, 1e-12);
  EXPECT_EQ(q.summary.contact_steps, 0);
  EXPECT_NEAR(q.summary.min_agent_clearance, 0.1, 1e-12);
  const std::vector<AgentBelief> start = StartBeliefs(s);  // the tracker's first beliefs
  ASSERT_EQ(start.size(), 2u);
  EXPECT_EQ(start[0].radius, 0.2);
  EXPECT_EQ(start[1].radius, 0.1);
  s.agents[1].radius.reset();
  EXPECT_EQ(StartBeliefs(s)[1].radius, 0.3);
}

// The in-process planner's beliefs carry each person's radius: everybody
// with radius R plans the same bits as nobody with one and
// cost.agent_radius R (the planner sees the same), and not as with their
// default radius.
TEST(Episode, BeliefsCarryThePersonsRadius) {
  Scenario own = SmallCase1();
  own.planner.cost.agent_radius = 0.1;
  for (AgentStart& a : own.agents) a.radius = 0.4;
  Scenario global = SmallCase1();
  global.planner.cost.agent_radius = 0.4;
  Scenario unset = SmallCase1();
  unset.planner.cost.agent_radius = 0.1;
  const EpisodeResult a = RunEpisode(own, EpisodeOptions{});
  const EpisodeResult b = RunEpisode(global, EpisodeOptions{});
  const EpisodeResult c = RunEpisode(unset, EpisodeOptions{});
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].robot, b.steps[i].robot) << "step " << i;
    EXPECT_EQ(a.steps[i].min_agent_clearance, b.steps[i].min_agent_clearance);
  }
  EXPECT_NE(a.steps.back().robot, c.steps.back().robot);
}

TEST(Scenario, ValidationNamesTheField) {
  Scenario s = Case1PaperScenario();
  s.obstacles[1].radius = -1.0;
  try {
    ValidateScenario(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "world.obstacles[1].radius must be > 0, got -1");
  }
  s = Case1PaperScenario();
  s.planner.mppi.dt = 0.1;
  EXPECT_THROW(ValidateScenario(s), std::invalid_argument);
  s = Case1PaperScenario();
  s.agents[0].position.x() = std::nan("");
  EXPECT_THROW(RunEpisode(s, EpisodeOptions{}), std::invalid_argument);
  s = Case1PaperScenario();
  s.truth.force.relaxation_time = 0.0;
  try {
    ValidateScenario(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "truth_social_force.relaxation_time must be > 0, got 0");
  }
  s = Case1PaperScenario();
  s.agents[2].radius = 0.0;
  try {
    ValidateScenario(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "agents[2].radius must be > 0, got 0");
  }
  s.agents[2].radius = std::nan("");
  EXPECT_THROW(ValidateScenario(s), std::invalid_argument);
}

}  // namespace
}  // namespace sigmaplan
