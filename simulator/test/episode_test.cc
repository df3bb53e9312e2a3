#include "simulator/episode.h"

#include <cmath>

#include <gtest/gtest.h>

namespace sigmaplan {
namespace {

/// Case 1 cut down so that an episode takes well under a second.
Scenario SmallCase1() {
  Scenario s = Case1PaperScenario();
  s.planner.mppi.samples = 48;
  s.planner.mppi.horizon = 20;
  s.episode_steps = 15;
  return s;
}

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

// Without noise and far from robot and obstacles, a true agent walks at u_nom.
TEST(TruthAgents, NoiselessAgentsWalkAtTheNominalVelocity) {
  Scenario s = Case1PaperScenario();
  s.truth.model.noise_alpha = 0.0;
  s.obstacles.clear();
  const std::vector<Eigen::Vector2d> start{{-20.0, 0.0}};
  const auto next = StepTruthAgents(s, 1, 0, Eigen::Vector2d(10.0, 10.0), start);
  EXPECT_NEAR((next[0] - (start[0] + s.dt * s.truth.model.u_nominal)).norm(), 0.0, 1e-15);
}

// The ground truth reacts to the actual robot: an agent next to it is pushed away.
TEST(TruthAgents, ReactToTheRobot) {
  Scenario s = Case1PaperScenario();
  s.truth.model.noise_alpha = 0.0;
  s.obstacles.clear();
  const std::vector<Eigen::Vector2d> start{{0.0, 0.0}};
  const auto pushed = StepTruthAgents(s, 1, 0, Eigen::Vector2d(0.0, -0.5), start);
  const auto free = StepTruthAgents(s, 1, 0, Eigen::Vector2d(0.0, -5.0), start);
  EXPECT_GT(pushed[0].y(), free[0].y() + 0.01);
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
}

}  // namespace
}  // namespace sigmaplan
