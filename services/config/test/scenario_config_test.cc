#include "services/config/scenario_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "services/config/recording.h"

namespace sigmaplan {
namespace {

#ifndef SIGMAPLAN_DEPLOY_CONFIG_DIR
#error "SIGMAPLAN_DEPLOY_CONFIG_DIR must point at deploy/config"
#endif

const std::string kDeployDir = SIGMAPLAN_DEPLOY_CONFIG_DIR;

/// The ConfigError message of parsing `text` as "t.pbtxt", or "" if it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioText(text, "t.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr double kPi = 3.14159265358979323846;

// --- defaults ----------------------------------------------------------------

TEST(ScenarioConfig, EmptyTextKeepsStructDefaults) {
  const Scenario s = ParseScenarioText("", "empty.pbtxt");
  const Scenario d;
  EXPECT_EQ(s.name, d.name);
  EXPECT_EQ(s.dt, d.dt);
  EXPECT_EQ(s.episode_steps, d.episode_steps);
  EXPECT_EQ(s.robot_start, d.robot_start);
  EXPECT_EQ(s.goal_checker.xy_tolerance, d.goal_checker.xy_tolerance);
  EXPECT_EQ(s.tracker.belief_variance, d.tracker.belief_variance);
  EXPECT_EQ(s.tracker.kind, TrackerKind::kDirect);
  EXPECT_EQ(s.sensor.position_std, 0.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.agents.empty());
  EXPECT_EQ(s.predictor_model.u_nominal, d.predictor_model.u_nominal);
  EXPECT_EQ(s.predictor_model.noise_alpha, d.predictor_model.noise_alpha);
  ASSERT_EQ(s.predictor_model.modes.size(), 2u);
  EXPECT_EQ(s.predictor_model.modes[0].name, "attentive");
  EXPECT_EQ(s.planner.mppi.samples, d.planner.mppi.samples);
  EXPECT_EQ(s.planner.mppi.lambda, d.planner.mppi.lambda);
  EXPECT_EQ(s.planner.cost.risk_alpha, d.planner.cost.risk_alpha);
  EXPECT_EQ(s.planner.prediction.variant, d.planner.prediction.variant);
  EXPECT_EQ(s.planner.prediction.mc_particles, d.planner.prediction.mc_particles);
}

TEST(ScenarioConfig, UnsetFieldsKeepDefaultsInsideSetMessages) {
  const Scenario s = ParseScenarioText(
      "mppi { samples: 100 }\n"
      "cost { risk_form: SUM }\n"
      "predictor_model { noise { constant {} } }\n",
      "t.pbtxt");
  EXPECT_EQ(s.planner.mppi.samples, 100);
  EXPECT_EQ(s.planner.mppi.horizon, 40);
  EXPECT_EQ(s.planner.mppi.noise_variance, 4.0);
  EXPECT_EQ(s.planner.cost.risk_form, RiskForm::kSum);
  EXPECT_EQ(s.planner.cost.risk_alpha, 1.96);
  EXPECT_EQ(s.predictor_model.noise, NoiseModel::kConstant);
  EXPECT_EQ(s.predictor_model.noise_constant_variance, 4.0);
  EXPECT_EQ(s.predictor_model.gain, 2.0);
}

// Walls without a map: drawn into a grid around them, which every obstacle
// term then uses (the distance to a 0.2 m thick wall, to a cell).
TEST(ScenarioConfig, WallsAsSegmentsAndPolygons) {
  const Scenario s = ParseScenarioText(
      "world {\n"
      "  walls { points { x: 0 y: -1 } points { x: 0 y: 1 } thickness: 0.2 }\n"
      "  walls { points { x: 3 y: 0 } points { x: 4 y: 0 } points { x: 4 y: 1 } closed: true }\n"
      "}\n",
      "t.pbtxt");
  ASSERT_NE(s.planner.cost.map, nullptr);
  EXPECT_TRUE(s.planner.cost.map->Occupied({0.0, 0.0}));
  EXPECT_TRUE(s.planner.cost.map->Occupied({3.8, 0.3}));  // inside the triangle
  EXPECT_FALSE(s.planner.cost.map->Occupied({1.5, 0.0}));
  EXPECT_NEAR(s.planner.cost.map->Distance({1.0, 0.0}), 0.9, 0.075);
  EXPECT_NEAR(s.planner.cost.map->resolution(), 0.05, 1e-12);
  // Kept as given, for drawing; no map file.
  ASSERT_EQ(s.walls.size(), 2u);
  EXPECT_EQ(s.walls[0].points, (std::vector<Eigen::Vector2d>{{0.0, -1.0}, {0.0, 1.0}}));
  EXPECT_EQ(s.walls[0].thickness, 0.2);
  EXPECT_FALSE(s.walls[0].closed);
  EXPECT_TRUE(s.walls[1].closed);
  EXPECT_TRUE(s.map_file.empty());
  // 3 m around the walls.
  EXPECT_LE(s.planner.cost.map->lo().x(), -3.1);
  EXPECT_GE(s.planner.cost.map->hi().x(), 7.0);
  EXPECT_EQ(ParseScenarioText("world { walls { points { x: 0 y: 0 } points { x: 1 y: 0 } } "
                              "wall_resolution: 0.1 }",
                              "t.pbtxt")
                .planner.cost.map->resolution(),
            0.1);
}

TEST(ScenarioConfig, BadWallsAreRefusedWithTheirPlace) {
  EXPECT_EQ(ErrorOf("world {\n  walls { points { x: 0 y: 0 } }\n}"),
            "t.pbtxt:2:11: world.walls[0].points: has 1 points, at least 2");
  EXPECT_EQ(ErrorOf("world { walls { points { x: 0 y: 0 } points { x: 1 y: 0 } closed: true } }"),
            "t.pbtxt:1:17: world.walls[0].points: has 2 points, at least 3 for a closed wall");
  EXPECT_EQ(ErrorOf("world { walls { points { x: 0 y: 0 } points { x: nan y: 0 } } }"),
            "t.pbtxt:1:47: world.walls[0].points[1].x: must be finite, got nan");
  EXPECT_EQ(ErrorOf("world { walls { points { x: 0 y: 0 } points { x: 1 y: 0 } thickness: -1 } }"),
            "t.pbtxt:1:59: world.walls[0].thickness: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("world { walls { points { x: 0 y: 0 } points { x: 1 y: 0 } } "
                    "wall_resolution: 2 }"),
            "t.pbtxt:1:61: world.wall_resolution: must be in [0.01, 1] m, got 2");
  EXPECT_NE(ErrorOf("world { walls { points { x: 0 y: 0 } points { x: 1e6 y: 1e6 } } }")
                .find("world.walls: walls: they span"),
            std::string::npos);
}

TEST(ScenarioConfig, DtDrivesSimulationAndPlanner) {
  const Scenario s = ParseScenarioText("dt: 0.1", "t.pbtxt");
  EXPECT_EQ(s.dt, 0.1);
  EXPECT_EQ(s.planner.mppi.dt, 0.1);
}

TEST(ScenarioConfig, MapsModesAndActivations) {
  const Scenario s = ParseScenarioText(
      "truth_model {\n"
      "  modes { name: \"looking\" attentive: true\n"
      "          activations { field_of_view { range: 3.0 half_angle_deg: 45 } }\n"
      "          activations { sensing_radius { range: 1.5 } } }\n"
      "  modes { name: \"rest\" }\n"
      "}\n",
      "t.pbtxt");
  const std::vector<Mode>& modes = s.truth.model.modes;
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[0].name, "looking");
  EXPECT_TRUE(modes[0].attentive);
  ASSERT_EQ(modes[0].activations.size(), 2u);
  EXPECT_EQ(modes[0].activations[0].kind, Activation::Kind::kFieldOfView);
  EXPECT_EQ(modes[0].activations[0].range, 3.0);
  EXPECT_NEAR(modes[0].activations[0].half_angle, kPi / 4.0, 1e-15);
  EXPECT_EQ(modes[0].activations[1].kind, Activation::Kind::kSensingRadius);
  EXPECT_EQ(modes[0].activations[1].range, 1.5);
  EXPECT_EQ(modes[1].name, "rest");
  EXPECT_FALSE(modes[1].attentive);
  EXPECT_TRUE(modes[1].activations.empty());
  // The predictor model is untouched.
  EXPECT_EQ(s.predictor_model.modes[0].name, "attentive");
}

TEST(ScenarioConfig, ParsesEveryVariant) {
  auto variant = [](const std::string& name) {
    return ParseScenarioText("prediction { variant: \"" + name + "\" }", "t.pbtxt")
        .planner.prediction;
  };
  EXPECT_EQ(variant("ecut-aware").variant, PredictionVariant::kEcutAware);
  EXPECT_EQ(variant("ecut-mean").variant, PredictionVariant::kEcutMean);
  EXPECT_EQ(variant("ecut-unaware").variant, PredictionVariant::kEcutUnaware);
  EXPECT_EQ(variant("const-velocity").variant, PredictionVariant::kConstVelocity);
  const PredictionConfig mc = variant("mc-200");
  EXPECT_EQ(mc.variant, PredictionVariant::kMonteCarlo);
  EXPECT_EQ(mc.mc_particles, 200);
  EXPECT_EQ(variant("mc-1").mc_particles, 1);
}

TEST(ScenarioConfig, SocialForceTruthIsOffUnlessGiven) {
  EXPECT_FALSE(ParseScenarioText("", "t.pbtxt").truth.social_force);
  const Scenario s =
      ParseScenarioText("truth_social_force { relaxation_time: 0.8 agent_range: 0.4 }", "t.pbtxt");
  EXPECT_TRUE(s.truth.social_force);
  EXPECT_EQ(s.truth.force.relaxation_time, 0.8);
  EXPECT_EQ(s.truth.force.agent_range, 0.4);
  EXPECT_EQ(s.truth.force.agent_strength, SocialForceParams{}.agent_strength);
  EXPECT_TRUE(ParseScenarioText("truth_social_force {}", "t.pbtxt").truth.social_force);
}

TEST(ScenarioConfig, SensorNoise) {
  EXPECT_EQ(ParseScenarioText("sensor { position_std: 0.15 }", "t.pbtxt").sensor.position_std,
            0.15);
  EXPECT_EQ(ParseScenarioText("sensor {}", "t.pbtxt").sensor.position_std, 0.0);
}

TEST(ScenarioConfig, TrackerFields) {
  const Scenario s = ParseScenarioText(
      "tracker {\n"
      "  kind: KALMAN\n"
      "  belief_variance: 0.07\n"
      "  measurement_std: 0.2\n"
      "  accel_noise_psd: 2.5\n"
      "  initial_velocity_variance: 9\n"
      "  track_timeout_ns: 250000000\n"
      "  max_agents: 12\n"
      "  max_position: 50\n"
      "}\n",
      "t.pbtxt");
  EXPECT_EQ(s.tracker.kind, TrackerKind::kKalman);
  EXPECT_EQ(s.tracker.belief_variance, 0.07);
  EXPECT_EQ(s.tracker.measurement_std, 0.2);
  EXPECT_EQ(s.tracker.accel_noise_psd, 2.5);
  EXPECT_EQ(s.tracker.initial_velocity_variance, 9.0);
  EXPECT_EQ(s.tracker.track_timeout_ns, 250'000'000);
  EXPECT_EQ(s.tracker.max_agents, 12);
  EXPECT_EQ(s.tracker.max_position, 50.0);
  // Unset fields keep the defaults; agents.belief_variance is the same value.
  const Scenario d = ParseScenarioText("tracker { kind: DIRECT }", "t.pbtxt");
  EXPECT_EQ(d.tracker.kind, TrackerKind::kDirect);
  EXPECT_EQ(d.tracker.max_agents, TrackerParams{}.max_agents);
  EXPECT_EQ(d.tracker.track_timeout_ns, TrackerParams{}.track_timeout_ns);
  EXPECT_EQ(
      ParseScenarioText("agents { belief_variance: 0.03 }", "t.pbtxt").tracker.belief_variance,
      0.03);
}

// --- errors ------------------------------------------------------------------

TEST(ScenarioConfig, PeopleWithRoutesFollowTheStartOnes) {
  const Scenario s = ParseScenarioText(
      "agents {\n"
      "  start { x: 1 y: 2 }\n"
      "  person { start { x: 3 y: 4 } route { x: 5 y: 6 } route { x: 7 y: 8 } loop: true "
      "speed: 1.25 }\n"
      "  person { start { x: -1 y: 0 } enter_time: 2.5 modes { name: \"away\" } }\n"
      "}\n"
      "prediction { nominal_from_belief: true }",
      "t.pbtxt");
  ASSERT_EQ(s.agents.size(), 3u);
  EXPECT_EQ(s.agents[0].position, Eigen::Vector2d(1, 2));
  EXPECT_TRUE(s.agents[0].route.empty());
  EXPECT_FALSE(s.agents[0].speed.has_value());
  EXPECT_EQ(s.agents[1].position, Eigen::Vector2d(3, 4));
  ASSERT_EQ(s.agents[1].route.size(), 2u);
  EXPECT_EQ(s.agents[1].route[1], Eigen::Vector2d(7, 8));
  EXPECT_TRUE(s.agents[1].loop);
  EXPECT_EQ(s.agents[1].speed, 1.25);
  EXPECT_FALSE(s.agents[2].loop);
  EXPECT_EQ(s.agents[2].enter_time, 2.5);
  ASSERT_TRUE(s.agents[2].modes.has_value());
  ASSERT_EQ(s.agents[2].modes->size(), 1u);
  EXPECT_EQ((*s.agents[2].modes)[0].name, "away");
  EXPECT_FALSE(s.agents[1].modes.has_value());
  EXPECT_TRUE(s.planner.prediction.nominal_from_belief);
  EXPECT_FALSE(ParseScenarioText("", "t.pbtxt").planner.prediction.nominal_from_belief);
}

// A person's radius: their own, else (unset, and for the people of
// `start`) cost.agent_radius, wherever the cost block is in the file.
TEST(ScenarioConfig, PersonRadiusDefaultsToTheAgentRadius) {
  const Scenario s = ParseScenarioText(
      "agents {\n"
      "  start { x: 1 y: 2 }\n"
      "  person { start { x: 3 y: 4 } radius: 0.35 }\n"
      "  person { start { x: 5 y: 6 } }\n"
      "}\n"
      "cost { agent_radius: 0.3 }",
      "t.pbtxt");
  ASSERT_EQ(s.agents.size(), 3u);
  EXPECT_FALSE(s.agents[0].radius.has_value());
  EXPECT_EQ(s.agents[1].radius, 0.35);
  EXPECT_FALSE(s.agents[2].radius.has_value());
  EXPECT_EQ(PersonRadius(s, s.agents[0]), 0.3);
  EXPECT_EQ(PersonRadius(s, s.agents[1]), 0.35);
  EXPECT_EQ(PersonRadius(s, s.agents[2]), 0.3);
}

TEST(ScenarioConfigErrors, PersonValues) {
  EXPECT_EQ(ErrorOf("agents { person { speed: 1 } }"),
            "t.pbtxt:1:10: agents.person[0].start: must be set");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 } speed: -1 }\n}"),
            "t.pbtxt:2:32: agents.person[0].speed: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 } loop: true }\n}"),
            "t.pbtxt:2:32: agents.person[0].loop: needs a route");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 } enter_time: -1 }\n}"),
            "t.pbtxt:2:32: agents.person[0].enter_time: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 } radius: 0 }\n}"),
            "t.pbtxt:2:32: agents.person[0].radius: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 } radius: -0.3 }\n}"),
            "t.pbtxt:2:32: agents.person[0].radius: must be > 0, got -0.3");
  EXPECT_EQ(ErrorOf("agents {\n  start { x: 1 y: 1 }\n  person { start { x: 0 y: 0 } "
                    "radius: nan }\n}"),
            "t.pbtxt:3:32: agents.person[0].radius: must be finite, got nan");
  EXPECT_EQ(ErrorOf("agents {\n  person { start { x: 0 y: 0 }\n    modes { name: \"a\" "
                    "activations { sensing_radius {} } }\n  }\n}"),
            "t.pbtxt:3:5: agents.person[0].modes[0]: the last mode (\"a\") must have no "
            "activations, so that the modes cover every state");
  EXPECT_EQ(ErrorOf("agents { person { start { x: 0 y: 0 } route { x: inf y: 0 } } }"),
            "t.pbtxt:1:47: agents.person[0].route[0].x: must be finite, got inf");
}

TEST(ScenarioConfigErrors, SensorValues) {
  EXPECT_EQ(ErrorOf("sensor { position_std: -0.1 }"),
            "t.pbtxt:1:10: sensor.position_std: must be >= 0, got -0.1");
  EXPECT_EQ(ErrorOf("sensor { position_std: nan }"),
            "t.pbtxt:1:10: sensor.position_std: must be finite, got nan");
}

TEST(ScenarioConfigErrors, TrackerValues) {
  EXPECT_EQ(ErrorOf("tracker { kind: KIND_UNSPECIFIED }"),
            "t.pbtxt:1:11: tracker.kind: must be DIRECT or KALMAN, got KIND_UNSPECIFIED");
  EXPECT_EQ(ErrorOf("tracker {\n  belief_variance: 0\n}"),
            "t.pbtxt:2:3: tracker.belief_variance: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("tracker { measurement_std: -1 }"),
            "t.pbtxt:1:11: tracker.measurement_std: must be > 0, got -1");
  EXPECT_EQ(ErrorOf("tracker { accel_noise_psd: inf }"),
            "t.pbtxt:1:11: tracker.accel_noise_psd: must be finite, got inf");
  EXPECT_EQ(ErrorOf("tracker { initial_velocity_variance: 0 }"),
            "t.pbtxt:1:11: tracker.initial_velocity_variance: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("tracker { track_timeout_ns: 0 }"),
            "t.pbtxt:1:11: tracker.track_timeout_ns: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("tracker { track_timeout_ns: -5 }"),
            "t.pbtxt:1:11: tracker.track_timeout_ns: must be > 0, got -5");
  EXPECT_EQ(ErrorOf("tracker { max_agents: 0 }"),
            "t.pbtxt:1:11: tracker.max_agents: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("tracker { max_position: 0 }"),
            "t.pbtxt:1:11: tracker.max_position: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("agents { belief_variance: 0.05 }\ntracker { belief_variance: 0.05 }"),
            "t.pbtxt:2:11: tracker.belief_variance: also set as agents.belief_variance; set one "
            "of the two (they are the same value)");
}

TEST(ScenarioConfigErrors, SocialForceValues) {
  EXPECT_EQ(ErrorOf("truth_social_force { obstacle_range: 0 }"),
            "t.pbtxt:1:22: truth_social_force.obstacle_range: must be > 0, got 0");
}

TEST(ScenarioConfigErrors, NegativeSamples) {
  EXPECT_EQ(ErrorOf("name: \"x\"\nmppi {\n  horizon: 10\n    samples: -3\n}\n"),
            "t.pbtxt:4:5: mppi.samples: must be > 0, got -3");
}

TEST(ScenarioConfig, NoiseCorrelation) {
  EXPECT_EQ(ParseScenarioText("", "t.pbtxt").planner.mppi.noise_correlation, 0.0);
  EXPECT_EQ(ParseScenarioText("mppi { noise_correlation: 0.9 }", "t.pbtxt")
                .planner.mppi.noise_correlation,
            0.9);
  EXPECT_EQ(ErrorOf("mppi {\n  noise_correlation: 1\n}"),
            "t.pbtxt:2:3: mppi.noise_correlation: must be < 1 (1 would never change a "
            "sample's noise), got 1");
  EXPECT_EQ(ErrorOf("mppi { noise_correlation: -0.5 }"),
            "t.pbtxt:1:8: mppi.noise_correlation: must be >= 0, got -0.5");
}

TEST(ScenarioConfigErrors, NanAndInfinity) {
  EXPECT_EQ(ErrorOf("cost { agent_weight: nan }"),
            "t.pbtxt:1:8: cost.agent_weight: must be finite, got nan");
  EXPECT_EQ(ErrorOf("dt: inf"), "t.pbtxt:1:1: dt: must be finite, got inf");
  EXPECT_EQ(ErrorOf("goal { x: 1 y: -inf }"), "t.pbtxt:1:13: goal.y: must be finite, got -inf");
  // Positions beyond 1e6 m (every sampled cost would be infinite).
  EXPECT_EQ(ErrorOf("goal { x: 1e200 y: 0 }"),
            "t.pbtxt:1:8: goal.x: must be within 1e6 m of the origin, got 1e+200");
  EXPECT_EQ(ErrorOf("robot { start { x: 0 y: -2e6 } }"),
            "t.pbtxt:1:22: robot.start.y: must be within 1e6 m of the origin, got -2000000");
  EXPECT_EQ(ErrorOf("agents { person { start { x: 0 y: 0 } route { x: 1e7 y: 0 } } }"),
            "t.pbtxt:1:47: agents.person[0].route[0].x: must be within 1e6 m of the origin, got "
            "10000000");
  EXPECT_EQ(ErrorOf("world { obstacles { center { x: 0 y: 1e9 } radius: 1 } }"),
            "t.pbtxt:1:35: world.obstacles[0].center.y: must be within 1e6 m of the origin, got "
            "1000000000");
  EXPECT_EQ(ParseScenarioText("goal { x: 1e6 y: -1e6 }", "t.pbtxt").planner.cost.goal,
            Eigen::Vector2d(1e6, -1e6));  // the bound itself is allowed
}

TEST(ScenarioConfigErrors, UnknownField) {
  EXPECT_EQ(ErrorOf("name: \"x\"\n\nmppi {\n  sampels: 3\n}\n"),
            "t.pbtxt:4:3: unknown field \"sampels\" in sigmaplan.config.Mppi");
  EXPECT_EQ(ErrorOf("dtt: 1"), "t.pbtxt:1:1: unknown field \"dtt\" in sigmaplan.config.Scenario");
}

TEST(ScenarioConfigErrors, SyntaxError) {
  EXPECT_EQ(ErrorOf("name: \"x\"\nmppi {\n  samples {\n}\n"),
            "t.pbtxt:3:11: Expected \":\", found \"{\".");
  EXPECT_EQ(ErrorOf("mppi { samples: 1.5 }"), "t.pbtxt:1:17: Expected integer, got: 1.5");
  EXPECT_EQ(ErrorOf("dt: 1\ndt: 2\n"),
            "t.pbtxt:2:3: Non-repeated field \"dt\" is specified multiple times.");
  // Protobuf reports a bad enum name at the token after it.
  EXPECT_EQ(ErrorOf("cost { risk_form: MAX }"),
            "t.pbtxt:1:23: Unknown enumeration value of \"MAX\" for field \"risk_form\".");
}

TEST(ScenarioConfig, RolloutPrecision) {
  EXPECT_EQ(ParseScenarioText("", "t.pbtxt").planner.mppi.precision, RolloutPrecision::kDouble);
  EXPECT_EQ(ParseScenarioText("mppi { precision: FLOAT }", "t.pbtxt").planner.mppi.precision,
            RolloutPrecision::kFloat);
  EXPECT_EQ(ErrorOf("mppi { precision: PRECISION_UNSPECIFIED }"),
            "t.pbtxt:1:8: mppi.precision: must be DOUBLE or FLOAT, got PRECISION_UNSPECIFIED");
}

TEST(ScenarioConfigErrors, BadVariant) {
  const std::string expected_tail =
      "\"; expected ecut-aware, ecut-mean, ecut-unaware, const-velocity or mc-K (K an "
      "integer, 1 <= K <= 1000000)";
  EXPECT_EQ(ErrorOf("prediction {\n  variant: \"ecut\"\n}"),
            "t.pbtxt:2:3: prediction.variant: unknown variant \"ecut" + expected_tail);
  for (const char* bad : {"mc-0", "mc-", "mc-x", "mc--3", "mc-2.5", "mc-99999999", "ECUT-AWARE"}) {
    EXPECT_EQ(
        ErrorOf(std::string("prediction { variant: \"") + bad + "\" }"),
        std::string("t.pbtxt:1:14: prediction.variant: unknown variant \"") + bad + expected_tail)
        << bad;
  }
}

TEST(ScenarioConfigErrors, HalfAngleOutOfRange) {
  const auto text = [](const std::string& deg) {
    return "predictor_model {\n"
           "  modes {\n"
           "    name: \"fov\"\n"
           "    activations { field_of_view { range: 2 half_angle_deg: " +
           deg +
           " } }\n"
           "  }\n"
           "  modes { name: \"rest\" }\n"
           "}\n";
  };
  EXPECT_EQ(ErrorOf(text("190")),
            "t.pbtxt:4:44: predictor_model.modes[0].activations[0].field_of_view.half_angle_deg: "
            "must be in (0, 180] degrees, got 190");
  EXPECT_EQ(ErrorOf(text("0")),
            "t.pbtxt:4:44: predictor_model.modes[0].activations[0].field_of_view.half_angle_deg: "
            "must be in (0, 180] degrees, got 0");
  EXPECT_EQ(ErrorOf(text("180")), "");
}

TEST(ScenarioConfigErrors, ModeOrdering) {
  // A mode without activations before the last one.
  EXPECT_EQ(ErrorOf("predictor_model {\n"
                    "  modes { name: \"always\" }\n"
                    "  modes { name: \"never\" activations { sensing_radius { range: 2 } } }\n"
                    "}\n"),
            "t.pbtxt:2:3: predictor_model.modes[0]: mode \"always\" has no activations but is "
            "not the last mode; it would always be active and the modes after it unreachable "
            "(only the last mode may have no activations)");
  // The last mode with activations.
  EXPECT_EQ(ErrorOf("truth_model {\n"
                    "  modes { name: \"near\" activations { sensing_radius { range: 2 } } }\n"
                    "}\n"),
            "t.pbtxt:2:3: truth_model.modes[0]: the last mode (\"near\") must have no "
            "activations, so that the modes cover every state");
  EXPECT_EQ(ErrorOf("predictor_model {\n"
                    "  modes { name: \"a\" activations { sensing_radius {} } }\n"
                    "  modes { name: \"a\" }\n"
                    "}\n"),
            "t.pbtxt:3:11: predictor_model.modes[1].name: duplicate mode name \"a\"");
  EXPECT_EQ(ErrorOf("predictor_model { modes { attentive: true } }"),
            "t.pbtxt:1:19: predictor_model.modes[0].name: must be set");
  EXPECT_EQ(ErrorOf("predictor_model {\n"
                    "  modes { name: \"a\" activations {} }\n"
                    "  modes { name: \"b\" }\n"
                    "}\n"),
            "t.pbtxt:2:21: predictor_model.modes[0].activations[0]: must set one of "
            "sensing_radius, field_of_view");
}

TEST(ScenarioConfigErrors, OtherRanges) {
  EXPECT_EQ(ErrorOf("mppi { threads: -1 }"), "t.pbtxt:1:8: mppi.threads: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("mppi { lambda: 0 }"), "t.pbtxt:1:8: mppi.lambda: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("episode_steps: 0"), "t.pbtxt:1:1: episode_steps: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("agents { belief_variance: -0.05 }"),
            "t.pbtxt:1:10: agents.belief_variance: must be > 0, got -0.05");
  EXPECT_EQ(ErrorOf("agents {\n  start { x: 1 y: 2 }\n  start { x: nan y: 2 }\n}"),
            "t.pbtxt:3:11: agents.start[1].x: must be finite, got nan");
  EXPECT_EQ(ErrorOf("agents { start { x: 1 } }"), "t.pbtxt:1:10: agents.start[0].y: must be set");
  EXPECT_EQ(ErrorOf("world { obstacles { center { x: 0 y: 0 } radius: 0 } }"),
            "t.pbtxt:1:42: world.obstacles[0].radius: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("world { obstacles { radius: 1 } }"),
            "t.pbtxt:1:9: world.obstacles[0].center: must be set");
  EXPECT_EQ(ErrorOf("robot { u_max { x: 4 y: -1 } }"),
            "t.pbtxt:1:22: robot.u_max.y: must be > 0, got -1");
  EXPECT_EQ(ErrorOf("robot { kind: KIND_UNSPECIFIED }"),
            "t.pbtxt:1:9: robot.kind: must be SINGLE_INTEGRATOR or UNICYCLE, got "
            "KIND_UNSPECIFIED");
  EXPECT_EQ(ErrorOf("cost { barrier_floor: 0 }"),
            "t.pbtxt:1:8: cost.barrier_floor: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("cost { barrier_range: -1 }"),
            "t.pbtxt:1:8: cost.barrier_range: must be > 0, got -1");
  EXPECT_EQ(ErrorOf("cost { goal_weight: -1 }"),
            "t.pbtxt:1:8: cost.goal_weight: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("cost { obstruction_weight: -2 }"),
            "t.pbtxt:1:8: cost.obstruction_weight: must be >= 0, got -2");
  EXPECT_EQ(ErrorOf("cost { obstruction_weight: nan }"),
            "t.pbtxt:1:8: cost.obstruction_weight: must be finite, got nan");
  EXPECT_EQ(ParseScenarioText("cost { obstruction_weight: 250 }", "t.pbtxt")
                .planner.cost.obstruction_weight,
            250.0);
  // Standoffs: off unless present; present, each field its own default.
  EXPECT_EQ(ParseScenarioText("name: \"t\"", "t.pbtxt").planner.cost.standoff.time, 0.0);
  const StandoffParams on =
      ParseScenarioText("cost { standoff {} }", "t.pbtxt").planner.cost.standoff;
  EXPECT_EQ(on.time, 1.0);
  EXPECT_EQ(on.distance, 0.3);
  EXPECT_EQ(on.obstruction_gain, 25.0);
  EXPECT_EQ(on.held_back, 0.2);
  const StandoffParams set =
      ParseScenarioText(
          "cost { standoff { time: 2 distance: 0.5 obstruction_gain: 4 held_back: 1 } }", "t.pbtxt")
          .planner.cost.standoff;
  EXPECT_EQ(set.time, 2.0);
  EXPECT_EQ(set.distance, 0.5);
  EXPECT_EQ(set.obstruction_gain, 4.0);
  EXPECT_EQ(set.held_back, 1.0);
  EXPECT_EQ(ErrorOf("cost { standoff { held_back: 0 } }"),
            "t.pbtxt:1:19: cost.standoff.held_back: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("cost { standoff { held_back: 1.5 } }"),
            "t.pbtxt:1:19: cost.standoff.held_back: must be <= 1, got 1.5");
  EXPECT_EQ(ErrorOf("cost { standoff { time: 0 } }"),
            "t.pbtxt:1:19: cost.standoff.time: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("dt: 0.01\ncost { standoff { time: 1001 } }"),
            "t.pbtxt:2:19: cost.standoff.time: must be at most 100000 dt (1000 s), got 1001");
  EXPECT_EQ(ErrorOf("cost { standoff { distance: -1 } }"),
            "t.pbtxt:1:19: cost.standoff.distance: must be > 0, got -1");
  EXPECT_EQ(ErrorOf("cost { standoff { obstruction_gain: 0.5 } }"),
            "t.pbtxt:1:19: cost.standoff.obstruction_gain: must be >= 1, got 0.5");
  EXPECT_EQ(ErrorOf("cost { standoff { obstruction_gain: inf } }"),
            "t.pbtxt:1:19: cost.standoff.obstruction_gain: must be finite, got inf");
  EXPECT_EQ(ErrorOf("predictor_model { noise { state_dependent { beta: 0 } } }"),
            "t.pbtxt:1:45: predictor_model.noise.state_dependent.beta: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("predictor_model { noise {} }"),
            "t.pbtxt:1:19: predictor_model.noise: must set one of state_dependent, constant");
  EXPECT_EQ(ErrorOf("prediction { ut { kappa: -3 } }"),
            "t.pbtxt:1:19: prediction.ut.kappa: alpha^2 * (n + kappa) must be > 0 with n = 2, "
            "got -1");
  EXPECT_EQ(ErrorOf("goal_tolerance: 0"), "t.pbtxt:1:1: goal_tolerance: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("goal_yaw_tolerance: 0"),
            "t.pbtxt:1:1: goal_yaw_tolerance: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("\ngoal_yaw_tolerance: 4"),
            "t.pbtxt:2:1: goal_yaw_tolerance: must be <= pi, got 4");
}

TEST(ScenarioConfig, GeodesicGoal) {
  EXPECT_FALSE(ParseScenarioText("", "t.pbtxt").planner.cost.geodesic_goal);
  EXPECT_FALSE(ParseScenarioText("", "t.pbtxt").planner.cost.linear_goal);
  EXPECT_TRUE(ParseScenarioText("cost { linear_goal: true }", "t.pbtxt").planner.cost.linear_goal);
  const Scenario s = ParseScenarioText("cost { geodesic_goal { resolution: 0.05 } }", "t.pbtxt");
  EXPECT_TRUE(s.planner.cost.geodesic_goal);
  EXPECT_EQ(s.planner.cost.geodesic_resolution, 0.05);
  EXPECT_EQ(s.planner.cost.geodesic_clearance, 0.1);  // default
  EXPECT_EQ(ErrorOf("cost { geodesic_goal { resolution: 0 } }"),
            "t.pbtxt:1:24: cost.geodesic_goal.resolution: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("cost {\n geodesic_goal { clearance: -1 } }"),
            "t.pbtxt:2:18: cost.geodesic_goal.clearance: must be >= 0, got -1");
}

TEST(ScenarioConfig, PathFollowing) {
  EXPECT_FALSE(ParseScenarioText("", "t.pbtxt").planner.path_following.enabled);
  const Scenario s =
      ParseScenarioText("path_following { lookahead: 3 local_points: 12 }", "t.pbtxt");
  const PathFollowingParams& p = s.planner.path_following;
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.lookahead, 3.0);
  EXPECT_EQ(p.local_points, 12);
  EXPECT_EQ(p.weight, 1.0);  // defaults
  EXPECT_EQ(p.resolution, 0.1);
  EXPECT_EQ(p.clearance, 0.1);
  EXPECT_EQ(ErrorOf("path_following { lookahead: 0 }"),
            "t.pbtxt:1:18: path_following.lookahead: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("path_following {\n  local_points: 33 }"),
            "t.pbtxt:2:3: path_following.local_points: must be <= 32, got 33");
  EXPECT_EQ(ErrorOf("path_following { weight: -1 }"),
            "t.pbtxt:1:18: path_following.weight: must be >= 0, got -1");
}

TEST(ScenarioConfig, GoalYawTolerance) {
  EXPECT_LT(ParseScenarioText("", "t.pbtxt").goal_checker.yaw_tolerance,
            0.0);  // heading not checked
  EXPECT_EQ(ParseScenarioText("goal_yaw_tolerance: 0.25", "t.pbtxt").goal_checker.yaw_tolerance,
            0.25);
}

TEST(ScenarioConfig, GoalGiveWay) {
  const GoalCheckerParams defaults = ParseScenarioText("", "t.pbtxt").goal_checker;
  EXPECT_EQ(defaults.give_way_time, 2.0);
  EXPECT_EQ(defaults.give_way_margin, 0.2);
  const GoalCheckerParams set =
      ParseScenarioText("goal_give_way_time: 0 goal_give_way_margin: 0.5", "t.pbtxt").goal_checker;
  EXPECT_EQ(set.give_way_time, 0.0);
  EXPECT_EQ(set.give_way_margin, 0.5);
  EXPECT_EQ(ErrorOf("goal_give_way_time: -1"),
            "t.pbtxt:1:1: goal_give_way_time: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("\n goal_give_way_margin: nan"),
            "t.pbtxt:2:2: goal_give_way_margin: must be finite, got nan");
}

TEST(ScenarioConfigErrors, SizesAreBounded) {
  EXPECT_EQ(ErrorOf("mppi { samples: 1000000000 }"),
            "t.pbtxt:1:8: mppi.samples: must be <= 1000000, got 1000000000");
  EXPECT_EQ(ErrorOf("mppi { horizon: 1000000 }"),
            "t.pbtxt:1:8: mppi.horizon: must be <= 1000, got 1000000");
  EXPECT_EQ(ErrorOf("mppi { threads: 100000 }"),
            "t.pbtxt:1:8: mppi.threads: must be <= 256, got 100000");
  EXPECT_EQ(ErrorOf("tracker { max_agents: 100000 }"),
            "t.pbtxt:1:11: tracker.max_agents: must be <= 10000, got 100000");
  // Each within its bound, together too large: the memory estimate refuses it.
  EXPECT_EQ(ErrorOf("mppi { samples: 1000000 horizon: 1000 }"),
            "t.pbtxt:1:8: mppi.samples: samples x horizon = 1000000000: the control samples "
            "alone would take 15258 MiB, more than 4 GiB");
}

TEST(ScenarioConfigErrors, EmptyFile) {
  const std::string path = testing::TempDir() + "/empty_scenario.pbtxt";
  std::ofstream(path) << "# only a comment\n\n   \n";
  try {
    LoadScenarioFile(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": the scenario is empty (only blanks and comments)");
  }
}

TEST(ScenarioConfigErrors, MissingFile) {
  const std::string path = kDeployDir + "/no_such_file.pbtxt";
  try {
    LoadScenarioFile(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open file: No such file or directory");
  }
}

TEST(ScenarioConfigErrors, FileErrorsNameTheFile) {
  const std::string path = ::testing::TempDir() + "sigmaplan_bad_scenario.pbtxt";
  {
    std::ofstream out(path);
    out << "# comment\nmppi {\n  samples: -3\n}\n";
  }
  try {
    LoadScenarioFile(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3:3: mppi.samples: must be > 0, got -3");
  }
  std::remove(path.c_str());
}

// --- shipped files -----------------------------------------------------------

TEST(ShippedConfigs, Case1Paper) {
  const Scenario s = LoadScenarioFile(kDeployDir + "/case1_paper.pbtxt");
  EXPECT_EQ(s.name, "case1_paper");
  EXPECT_EQ(s.dt, 0.05);
  EXPECT_EQ(s.planner.mppi.dt, 0.05);
  EXPECT_EQ(s.episode_steps, 70);
  EXPECT_EQ(s.goal_checker.xy_tolerance, 0.2);
  EXPECT_EQ(s.planner.cost.goal, Eigen::Vector2d(-3.0, -2.0));
  EXPECT_EQ(s.robot_start, Eigen::Vector3d(2.7, 1.3, 0.0));
  EXPECT_EQ(s.planner.robot.kind, RobotKind::kSingleIntegrator);
  EXPECT_EQ(s.planner.robot.u_max, Eigen::Vector2d(4.0, 4.0));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].center, Eigen::Vector2d(1.5, 1.0));
  EXPECT_EQ(s.obstacles[1].center, Eigen::Vector2d(1.5, -3.5));
  EXPECT_EQ(s.obstacles[1].radius, 1.0);
  ASSERT_EQ(s.agents.size(), 10u);
  EXPECT_EQ(s.agents[0].position, Eigen::Vector2d(-6.7, -1.5));
  EXPECT_EQ(s.agents[5].position, Eigen::Vector2d(-0.7, -1.5));
  EXPECT_EQ(s.agents[9].position, Eigen::Vector2d(-0.2, -1.9));
  EXPECT_EQ(s.tracker.belief_variance, 0.05);
  EXPECT_EQ(s.tracker.kind, TrackerKind::kDirect);
  EXPECT_EQ(s.sensor.position_std, 0.0);
  for (const AgentModelParams* m : {&s.predictor_model, &s.truth.model}) {
    EXPECT_EQ(m->u_nominal, Eigen::Vector2d(3.0, 0.0));
    EXPECT_EQ(m->gain, 2.0);
    EXPECT_EQ(m->influence_radius, 2.0);
    EXPECT_EQ(m->u_max, 4.0);
    EXPECT_EQ(m->noise, NoiseModel::kStateDependent);
    EXPECT_DOUBLE_EQ(m->noise_alpha, 4.0 / 0.05);
    EXPECT_EQ(m->noise_beta, 1.0);
    EXPECT_FALSE(m->agent_repulsion);
    ASSERT_EQ(m->modes.size(), 2u);
    EXPECT_TRUE(m->modes[0].attentive);
    ASSERT_EQ(m->modes[0].activations.size(), 1u);
    EXPECT_EQ(m->modes[0].activations[0].kind, Activation::Kind::kSensingRadius);
    EXPECT_EQ(m->modes[0].activations[0].range, 2.0);
    EXPECT_FALSE(m->modes[1].attentive);
    EXPECT_TRUE(m->modes[1].activations.empty());
  }
  const MppiParams& mppi = s.planner.mppi;
  EXPECT_EQ(mppi.samples, 500);
  EXPECT_EQ(mppi.horizon, 40);
  EXPECT_EQ(mppi.noise_variance, 4.0);
  EXPECT_FALSE(mppi.clip_noise);
  EXPECT_EQ(mppi.lambda, 0.03);
  EXPECT_TRUE(mppi.normalize_costs);
  EXPECT_EQ(mppi.initial_control, Eigen::Vector2d(-1.0, -1.0));
  const CostParams& cost = s.planner.cost;
  EXPECT_EQ(cost.goal_weight, 0.2);
  EXPECT_EQ(cost.agent_weight, 10.0);
  EXPECT_EQ(cost.obstacle_weight, 10.0);
  EXPECT_EQ(cost.risk_alpha, 1.96);
  EXPECT_EQ(cost.risk_form, RiskForm::kMin);
  EXPECT_EQ(cost.barrier_floor, 0.01);
  EXPECT_FALSE(cost.obstacle_center_distance);
  EXPECT_EQ(s.planner.prediction.variant, PredictionVariant::kEcutAware);
  EXPECT_FALSE(s.planner.prediction.diagonal_covariance);
  EXPECT_EQ(s.planner.prediction.ut.alpha, 1.0);
  EXPECT_EQ(s.planner.prediction.ut.beta, 0.0);
  EXPECT_EQ(s.planner.prediction.ut.kappa, 1.0);
}

TEST(ShippedConfigs, Case1Reference) {
  const Scenario s = LoadScenarioFile(kDeployDir + "/case1_reference.pbtxt");
  EXPECT_EQ(s.name, "case1_reference");
  EXPECT_EQ(s.dt, 0.05);
  EXPECT_EQ(s.episode_steps, 49);
  ASSERT_EQ(s.agents.size(), 10u);
  EXPECT_EQ(s.agents[1].position, Eigen::Vector2d(-2.7, -0.7));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.tracker.belief_variance, 0.05);
  EXPECT_EQ(s.tracker.kind, TrackerKind::kDirect);
  EXPECT_EQ(s.sensor.position_std, 0.0);
  for (const AgentModelParams* m : {&s.predictor_model, &s.truth.model}) {
    EXPECT_EQ(m->u_nominal, Eigen::Vector2d(2.5, 0.0));
    EXPECT_EQ(m->noise, NoiseModel::kConstant);
    EXPECT_EQ(m->noise_constant_variance, 4.0);
    EXPECT_TRUE(m->agent_repulsion);
    ASSERT_EQ(m->modes.size(), 2u);
  }
  const MppiParams& mppi = s.planner.mppi;
  EXPECT_EQ(mppi.samples, 1000);
  EXPECT_EQ(mppi.horizon, 40);
  EXPECT_EQ(mppi.noise_variance, 3.0);
  EXPECT_TRUE(mppi.clip_noise);
  EXPECT_EQ(mppi.noise_clip, 1.0);
  EXPECT_EQ(mppi.lambda, 0.03);
  EXPECT_TRUE(mppi.normalize_costs);
  EXPECT_EQ(mppi.initial_control, Eigen::Vector2d(-1.0, -1.0));
  EXPECT_EQ(s.planner.cost.risk_form, RiskForm::kSum);
  EXPECT_EQ(s.planner.cost.risk_alpha, 2.0);
  EXPECT_TRUE(s.planner.cost.obstacle_center_distance);
  EXPECT_TRUE(s.planner.prediction.diagonal_covariance);
  EXPECT_EQ(s.planner.cost.goal, Eigen::Vector2d(-3.0, -2.0));
}

// --- recordings --------------------------------------------------------------

StepMetrics MakeStep(int i) {
  StepMetrics m;
  m.step = i;
  m.time = 0.05 * (i + 1);
  m.robot = Eigen::Vector3d(2.7 - 0.1 * i, 1.3 - 0.07 * i, 0.01 * i);
  m.command = Eigen::Vector2d(-1.0 / 3.0, -2.0 + i);
  for (int a = 0; a < 3; ++a) {
    m.agents.emplace_back(-6.7 + a + 0.1 * i, -1.5 - a);
  }
  m.stage_cost = 1.25 + i;
  m.stage_qc = 0.75 + i;
  m.cumulative_cost = 10.0 * i + 0.1;
  m.cumulative_qc = 5.0 * i + 0.2;
  m.min_agent_distance = 0.3 + 0.01 * i;
  m.min_obstacle_distance = -0.05 + 0.02 * i;
  m.planner_ms = 12.5 + i;
  m.predicted_min_lcb = 0.123456789 * i;
  return m;
}

TEST(Recording, RoundTrip) {
  const std::string path = ::testing::TempDir() + "sigmaplan_recording_roundtrip.bin";
  RecordingInfo info;
  info.scenario_name = "case1_paper";
  info.variant = "mc-20";
  info.seed = 0xFFFFFFFFFFFFFFF1ull;
  info.dt = 0.05;
  info.obstacles = {Circle{{1.5, 1.0}, 1.0}, Circle{{1.5, -3.5}, 0.75}};
  info.goal = Eigen::Vector2d(-3.0, -2.0);
  {
    RecordingWriter writer(path);
    writer.WriteHeader(info);
    for (int i = 0; i < 5; ++i) {
      writer.WriteStep(MakeStep(i));
    }
    StepMetrics empty;  // no agents, all zero
    empty.step = 5;
    writer.WriteStep(empty);
    writer.Close();
  }
  const Recording r = ReadRecording(path);
  EXPECT_EQ(r.header.scenario_name, info.scenario_name);
  EXPECT_EQ(r.header.variant, info.variant);
  EXPECT_EQ(r.header.seed, info.seed);
  EXPECT_EQ(r.header.dt, info.dt);
  ASSERT_EQ(r.header.obstacles.size(), 2u);
  EXPECT_EQ(r.header.obstacles[1].center, info.obstacles[1].center);
  EXPECT_EQ(r.header.obstacles[1].radius, 0.75);
  EXPECT_EQ(r.header.goal, info.goal);
  ASSERT_EQ(r.steps.size(), 6u);
  for (int i = 0; i < 5; ++i) {
    const StepMetrics want = MakeStep(i);
    const StepMetrics& got = r.steps[static_cast<std::size_t>(i)];
    EXPECT_EQ(got.step, want.step);
    EXPECT_EQ(got.time, want.time);
    EXPECT_EQ(got.robot, want.robot);
    EXPECT_EQ(got.command, want.command);
    ASSERT_EQ(got.agents.size(), want.agents.size());
    for (std::size_t a = 0; a < want.agents.size(); ++a) {
      EXPECT_EQ(got.agents[a], want.agents[a]);
    }
    EXPECT_EQ(got.stage_cost, want.stage_cost);
    EXPECT_EQ(got.stage_qc, want.stage_qc);
    EXPECT_EQ(got.cumulative_cost, want.cumulative_cost);
    EXPECT_EQ(got.cumulative_qc, want.cumulative_qc);
    EXPECT_EQ(got.min_agent_distance, want.min_agent_distance);
    EXPECT_EQ(got.min_obstacle_distance, want.min_obstacle_distance);
    EXPECT_EQ(got.planner_ms, want.planner_ms);
    EXPECT_EQ(got.predicted_min_lcb, want.predicted_min_lcb);
  }
  EXPECT_EQ(r.steps[5].step, 5);
  EXPECT_TRUE(r.steps[5].agents.empty());
  std::remove(path.c_str());
}

TEST(Recording, HeaderOnlyRecordingHasNoSteps) {
  const std::string path = ::testing::TempDir() + "sigmaplan_recording_header_only.bin";
  {
    RecordingWriter writer(path);
    writer.WriteHeader("s", "ecut-aware", 7, 0.05, {}, Eigen::Vector2d(1.0, 2.0));
  }
  const Recording r = ReadRecording(path);
  EXPECT_EQ(r.header.scenario_name, "s");
  EXPECT_EQ(r.header.seed, 7u);
  EXPECT_TRUE(r.header.obstacles.empty());
  EXPECT_TRUE(r.steps.empty());
  std::remove(path.c_str());
}

TEST(Recording, Errors) {
  const std::string path = ::testing::TempDir() + "sigmaplan_recording_errors.bin";
  {
    RecordingWriter writer(path);
    EXPECT_THROW(writer.WriteStep(MakeStep(0)), RecordingError);  // no header yet
    writer.WriteHeader(RecordingInfo{});
    EXPECT_THROW(writer.WriteHeader(RecordingInfo{}), RecordingError);
    writer.WriteStep(MakeStep(0));
    writer.WriteStep(MakeStep(1));
  }
  // Truncate inside the last record.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 10u);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 5));
  }
  EXPECT_THROW(ReadRecording(path), RecordingError);
  { std::ofstream out(path, std::ios::binary | std::ios::trunc); }
  EXPECT_THROW(ReadRecording(path), RecordingError);  // empty: no header
  std::remove(path.c_str());
  EXPECT_THROW(ReadRecording(path), RecordingError);  // missing
  EXPECT_THROW(RecordingWriter(::testing::TempDir() + "no/such/dir/x.bin"), RecordingError);
}

}  // namespace
}  // namespace sigmaplan
