#include "services/config/scenario_family.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "services/config/scenario_config.h"

namespace sigmaplan {
namespace {

#ifndef SIGMAPLAN_DEPLOY_CONFIG_DIR
#error "SIGMAPLAN_DEPLOY_CONFIG_DIR must point at deploy/config"
#endif

const std::string kFamiliesDir = std::string(SIGMAPLAN_DEPLOY_CONFIG_DIR) + "/families";

/// Instance `seed` of family `text` in text format (what --write-instance writes, less its header).
std::string InstanceOf(const std::string& text, std::uint64_t seed) {
  config::Scenario family;
  google::protobuf::TextFormat::ParseInfoTree tree;
  google::protobuf::TextFormat::Parser parser;
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &family)) ADD_FAILURE() << "cannot parse " << text;
  std::string out;
  google::protobuf::TextFormat::PrintToString(DrawScenarioInstance(family, &tree, "t.pbtxt", seed),
                                              &out);
  return out;
}

/// The ConfigError message of instance 1 of `text` as "t.pbtxt", or "" if it loads.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioText(text, "t.pbtxt", 1);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr char kCrowd[] = R"pb(
  goal { x: 5 y: 0 }
  robot { start { x: -5 y: 0 } }
  world {
    obstacles {
      center { x: 0 y: 1 }
      radius: 0.5
    }
    walls {
      points { x: -4 y: -2 }
      points { x: 4 y: -2 }
      thickness: 0.2
    }
  }
  agents {
    start { x: 1 y: 0 }
    crowd {
      count { min: 5 max: 15 }
      region { x_min: -4 x_max: 4 y_min: -3 y_max: 3 }
      spacing: 0.6
      speed { min: 1.0 max: 1.5 }
      destination { x_min: -13 x_max: -12 y_min: -2 y_max: 2 }
      radius { min: 0.2 max: 0.35 }
      enter_time { min: 0.5 max: 4 }
    }
  }
)pb";

TEST(ScenarioFamily, SameSeedSameInstanceOtherSeedsDiffer) {
  EXPECT_EQ(InstanceOf(kCrowd, 7), InstanceOf(kCrowd, 7));
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 20; ++seed) seen.insert(InstanceOf(kCrowd, seed));
  EXPECT_EQ(seen.size(), 20u);
}

// The draw is the file's and the seed's alone, the same on every machine:
// instance 1 of a small family, as this build drew it, to the last bit.
TEST(ScenarioFamily, InstanceIsTheSameOnEveryMachine) {
  const Scenario s = ParseScenarioText(R"pb(
                                         agents {
                                           crowd {
                                             count { min: 1 max: 3 }
                                             region { x_min: 0 x_max: 1 y_min: 0 y_max: 1 }
                                             spacing: 0
                                             speed { min: 1 max: 2 }
                                           }
                                         }
                                         world {
                                           random_obstacles {
                                             count { min: 1 max: 1 }
                                             region { x_min: 10 x_max: 11 y_min: 0 y_max: 1 }
                                             radius { min: 0.1 max: 0.2 }
                                             clearance: 0
                                           }
                                         }
                                       )pb",
                                       "t.pbtxt", 1);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].center, Eigen::Vector2d(0x1.4e705a3cef5ccp+3, 0x1.175c928118c7cp-3));
  EXPECT_EQ(s.obstacles[0].radius, 0x1.a236266f2856p-4);
  ASSERT_EQ(s.agents.size(), 1u);
  EXPECT_EQ(s.agents[0].position, Eigen::Vector2d(0x1.e20cd8d6456f4p-2, 0x1.d29d85a57326dp-1));
  EXPECT_EQ(s.agents[0].speed, 0x1.130d84f91bf14p+0);
}

TEST(ScenarioFamily, CountsAndPlacesWithinTheGroup) {
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scenario s = ParseScenarioText(kCrowd, "t.pbtxt", seed);
    ASSERT_GE(s.agents.size(), 6u);  // the file's one and 5..15 drawn
    ASSERT_LE(s.agents.size(), 16u);
    counts.insert(s.agents.size());
    EXPECT_EQ(s.agents[0].position, Eigen::Vector2d(1, 0));
    for (std::size_t i = 1; i < s.agents.size(); ++i) {
      const AgentStart& a = s.agents[i];
      const Eigen::Vector2d& p = a.position;
      EXPECT_TRUE(p.x() >= -4 && p.x() <= 4 && p.y() >= -3 && p.y() <= 3) << p.transpose();
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((p - s.agents[j].position).norm(), 0.6) << i << " and " << j;
      }
      EXPECT_GE((p - Eigen::Vector2d(0, 1)).norm(), 0.5 + 0.6);
      EXPECT_GE(std::abs(p.y() + 2) - 0.1, 0.6 - 1e-12) << "wall, " << p.transpose();
      EXPECT_GE((p - Eigen::Vector2d(-5, 0)).norm(), 0.6);
      EXPECT_GE((p - Eigen::Vector2d(5, 0)).norm(), 0.6);
      ASSERT_TRUE(a.speed.has_value());
      EXPECT_TRUE(*a.speed >= 1.0 && *a.speed <= 1.5);
      ASSERT_TRUE(a.radius.has_value());
      EXPECT_TRUE(*a.radius >= 0.2 && *a.radius <= 0.35);
      EXPECT_TRUE(a.enter_time >= 0.5 && a.enter_time <= 4);
      ASSERT_EQ(a.route.size(), 1u);
      const Eigen::Vector2d& w = a.route[0];
      EXPECT_TRUE(w.x() >= -13 && w.x() <= -12 && w.y() >= -2 && w.y() <= 2);
      EXPECT_FALSE(a.modes.has_value());
    }
  }
  EXPECT_EQ(*counts.begin(), 6u);  // both ends of the count range occur
  EXPECT_EQ(*counts.rbegin(), 16u);
}

TEST(ScenarioFamily, NoDestinationNoRouteAndUnsetFieldsStayUnset) {
  const Scenario s = ParseScenarioText(R"pb(
                                         agents {
                                           crowd {
                                             count { min: 4 max: 4 }
                                             region { x_min: -3 x_max: 3 y_min: -3 y_max: 3 }
                                           }
                                         }
                                       )pb",
                                       "t.pbtxt", 2);
  ASSERT_EQ(s.agents.size(), 4u);
  for (const AgentStart& a : s.agents) {
    EXPECT_TRUE(a.route.empty());  // along truth_model.u_nominal
    EXPECT_FALSE(a.speed.has_value());
    EXPECT_FALSE(a.radius.has_value());
    EXPECT_FALSE(a.modes.has_value());
    EXPECT_EQ(a.enter_time, 0.0);
  }
}

TEST(ScenarioFamily, RandomObstaclesKeepClearOfStartAndGoal) {
  const std::string text = R"pb(
    goal { x: 2 y: 0 }
    robot { start { x: -2 y: 0 } }
    world {
      random_obstacles {
        count { min: 0 max: 3 }
        region { x_min: -3 x_max: 3 y_min: -2 y_max: 2 }
        radius { min: 0.3 max: 0.8 }
        clearance: 1.0
      }
    }
  )pb";
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Scenario s = ParseScenarioText(text, "t.pbtxt", seed);
    counts.insert(s.obstacles.size());
    for (const Circle& c : s.obstacles) {
      EXPECT_TRUE(c.radius >= 0.3 && c.radius <= 0.8);
      EXPECT_TRUE(c.center.x() >= -3 && c.center.x() <= 3 && std::abs(c.center.y()) <= 2);
      EXPECT_GE((c.center - Eigen::Vector2d(-2, 0)).norm(), c.radius + 1.0) << "seed " << seed;
      EXPECT_GE((c.center - Eigen::Vector2d(2, 0)).norm(), c.radius + 1.0) << "seed " << seed;
    }
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{0, 1, 2, 3}));
}

TEST(ScenarioFamily, PeopleKeepClearOfDrawnObstacles) {
  const std::string text = R"pb(
    world {
      random_obstacles {
        count { min: 5 max: 5 }
        region { x_min: -3 x_max: 3 y_min: -3 y_max: 3 }
        radius { min: 0.5 max: 0.5 }
        clearance: 0
      }
    }
    agents {
      crowd {
        count { min: 10 max: 10 }
        region { x_min: -3 x_max: 3 y_min: -3 y_max: 3 }
        spacing: 0.4
      }
    }
  )pb";
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const Scenario s = ParseScenarioText(text, "t.pbtxt", seed);
    ASSERT_EQ(s.obstacles.size(), 5u);
    for (const AgentStart& a : s.agents) {
      for (const Circle& c : s.obstacles) {
        EXPECT_GE((a.position - c.center).norm(), 0.9) << "seed " << seed;
      }
    }
  }
}

TEST(ScenarioFamily, InattentiveFractionIsBinomial) {
  // 10 000 people, each inattentive with probability 0.3: the count lies
  // within 5 standard deviations of 3000 (a false alarm once in ~2 million).
  const std::uint64_t seed = 11;
  const Scenario s =
      ParseScenarioText(R"pb(
                          agents {
                            crowd {
                              count { min: 10000 max: 10000 }
                              region { x_min: -100 x_max: 100 y_min: -100 y_max: 100 }
                              spacing: 0
                              inattentive_fraction: 0.3
                            }
                          }
                        )pb",
                        "t.pbtxt", seed);
  ASSERT_EQ(s.agents.size(), 10000u);
  int inattentive = 0;
  for (const AgentStart& a : s.agents) {
    if (!a.modes.has_value()) continue;
    ASSERT_EQ(a.modes->size(), 1u);
    EXPECT_EQ((*a.modes)[0].name, "inattentive");
    EXPECT_FALSE((*a.modes)[0].attentive);
    EXPECT_TRUE((*a.modes)[0].activations.empty());
    ++inattentive;
  }
  const double sd = std::sqrt(10000 * 0.3 * 0.7);
  EXPECT_NEAR(inattentive, 3000, 5 * sd) << "seed " << seed;
}

TEST(ScenarioFamily, FractionsZeroAndOne) {
  for (const char* f : {"0", "1"}) {
    const Scenario s = ParseScenarioText(
        std::string("agents { crowd { count { min: 50 max: 50 } region { x_min: -10 x_max: 10 "
                    "y_min: -10 y_max: 10 } spacing: 0 inattentive_fraction: ") +
            f + " } }",
        "t.pbtxt", 3);
    for (const AgentStart& a : s.agents) EXPECT_EQ(a.modes.has_value(), f[0] == '1');
  }
}

TEST(ScenarioFamily, RefusedWithoutASeed) {
  const std::string text =
      "agents {\n  crowd { count { min: 1 max: 1 }\n"
      "    region { x_min: 0 x_max: 1 y_min: 0 y_max: 1 } }\n}\n";
  try {
    ParseScenarioText(text, "t.pbtxt");
    FAIL() << "a family loaded without a seed";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("t.pbtxt:2:3: agents.crowd[0]: this scenario is a family", 0), 0u) << what;
    EXPECT_NE(what.find("--write-instance"), std::string::npos) << what;
  }
  // An ordinary scenario reads the same with a seed or without.
  const Scenario a = ParseScenarioText("agents { start { x: 1 y: 2 } }", "t.pbtxt");
  const Scenario b = ParseScenarioText("agents { start { x: 1 y: 2 } }", "t.pbtxt", 5);
  ASSERT_EQ(a.agents.size(), 1u);
  ASSERT_EQ(b.agents.size(), 1u);
  EXPECT_EQ(a.agents[0].position, b.agents[0].position);
}

TEST(ScenarioFamilyErrors, EveryCheckHasItsPlace) {
  const std::string region = "region { x_min: 0 x_max: 1 y_min: 0 y_max: 1 }";
  const std::string count = "count { min: 1 max: 2 }";
  auto crowd = [&](const std::string& body) { return "agents {\n  crowd { " + body + " }\n}\n"; };
  auto obstacles = [&](const std::string& body) {
    return "world {\n  random_obstacles { " + body + " }\n}\n";
  };
  const std::string radius = "radius { min: 0.1 max: 0.2 }";
  struct Case {
    std::string text;
    std::string error;
  };
  const std::vector<Case> cases = {
      {crowd(region), "t.pbtxt:2:3: agents.crowd[0].count: must be set"},
      {crowd("count { max: 2 } " + region), "t.pbtxt:2:11: agents.crowd[0].count.min: must be set"},
      {crowd("count { min: 3 max: 2 } " + region),
       "t.pbtxt:2:26: agents.crowd[0].count.max: must be >= min (3), got 2"},
      {crowd("count { min: -1 max: 2 } " + region),
       "t.pbtxt:2:19: agents.crowd[0].count.min: must be >= 0, got -1"},
      {crowd("count { min: 1 max: 10001 } " + region),
       "t.pbtxt:2:26: agents.crowd[0].count.max: must be <= 10000 (people of an instance), got "
       "10001"},
      {"agents {\n  start { x: 9 y: 9 }\n  crowd { count { min: 1 max: 10000 } " + region +
           " }\n}\n",
       "t.pbtxt:3:11: agents.crowd[0].count: the file's people and the groups' count.max add up "
       "to 10001, more than 10000"},
      {crowd(count), "t.pbtxt:2:3: agents.crowd[0].region: must be set"},
      {crowd(count + " region { x_min: 0 x_max: 1 y_min: 0 }"),
       "t.pbtxt:2:35: agents.crowd[0].region.y_max: must be set"},
      {crowd(count + " region { x_min: 1 x_max: 0 y_min: 0 y_max: 1 }"),
       "t.pbtxt:2:53: agents.crowd[0].region.x_max: must be > x_min (x_min < x_max), got x_min "
       "1, x_max 0: the region is empty"},
      {crowd(count + " region { x_min: 0 x_max: 1 y_min: 1 y_max: 1 }"),
       "t.pbtxt:2:71: agents.crowd[0].region.y_max: must be > y_min (y_min < y_max), got y_min "
       "1, y_max 1: the region is empty"},
      {crowd(count + " region { x_min: nan x_max: 1 y_min: 0 y_max: 1 }"),
       "t.pbtxt:2:44: agents.crowd[0].region.x_min: must be finite, got nan"},
      {crowd(count + " region { x_min: -1e300 x_max: 1 y_min: 0 y_max: 1 }"),
       "t.pbtxt:2:44: agents.crowd[0].region.x_min: must be within 1e6 m of the origin, got "
       "-1e+300"},
      {crowd(count + " " + region + " spacing: -0.1"),
       "t.pbtxt:2:82: agents.crowd[0].spacing: must be >= 0, got -0.1"},
      {crowd(count + " " + region + " speed { min: -1 max: 1 }"),
       "t.pbtxt:2:90: agents.crowd[0].speed.min: must be >= 0, got -1"},
      {crowd(count + " " + region + " speed { min: 2 max: 1 }"),
       "t.pbtxt:2:97: agents.crowd[0].speed.max: must be >= min (2), got 1"},
      {crowd(count + " " + region + " speed { min: 1 }"),
       "t.pbtxt:2:82: agents.crowd[0].speed.max: must be set"},
      {crowd(count + " " + region + " speed { min: 1 max: inf }"),
       "t.pbtxt:2:97: agents.crowd[0].speed.max: must be finite, got inf"},
      {crowd(count + " " + region + " destination { x_min: 0 x_max: -1 y_min: 0 y_max: 0 }"),
       "t.pbtxt:2:105: agents.crowd[0].destination.x_max: must be > x_min or equal to it (x_min "
       "<= x_max), got x_min 0, x_max -1"},
      {crowd(count + " " + region + " radius { min: 0 max: 1 }"),
       "t.pbtxt:2:91: agents.crowd[0].radius.min: must be > 0, got 0"},
      {crowd(count + " " + region + " inattentive_fraction: 1.5"),
       "t.pbtxt:2:82: agents.crowd[0].inattentive_fraction: must be in [0, 1], got 1.5"},
      {crowd(count + " " + region + " inattentive_fraction: -0.1"),
       "t.pbtxt:2:82: agents.crowd[0].inattentive_fraction: must be in [0, 1], got -0.1"},
      {crowd(count + " " + region + " enter_time { min: -1 max: 1 }"),
       "t.pbtxt:2:95: agents.crowd[0].enter_time.min: must be >= 0, got -1"},
      {obstacles(region + " " + radius),
       "t.pbtxt:2:3: world.random_obstacles[0].count: must be set"},
      {obstacles(count + " " + radius),
       "t.pbtxt:2:3: world.random_obstacles[0].region: must be set"},
      {obstacles(count + " " + region),
       "t.pbtxt:2:3: world.random_obstacles[0].radius: must be set"},
      {obstacles(count + " " + region + " radius { min: -0.1 max: 0.2 }"),
       "t.pbtxt:2:102: world.random_obstacles[0].radius.min: must be > 0, got -0.1"},
      {obstacles(count + " " + region + " " + radius + " clearance: -1"),
       "t.pbtxt:2:122: world.random_obstacles[0].clearance: must be >= 0, got -1"},
      {obstacles("count { min: 0 max: 10001 } " + region + " " + radius),
       "t.pbtxt:2:37: world.random_obstacles[0].count.max: must be <= 10000 (obstacles of an "
       "instance), got 10001"},
      // Nowhere to put them: the error names the group and the seed.
      {crowd("count { min: 10 max: 10 } " + region + " spacing: 1"),
       "t.pbtxt:2:3: agents.crowd[0]: placed 1 of 10 people (seed 1): 10000 draws of the next "
       "fell within spacing (1 m) of a person, an obstacle, a wall, the robot's start or the "
       "goal; lower count or spacing, or enlarge the region"},
      {"goal { x: 0.5 y: 0.5 }\n" + obstacles(count + " " + region + " " + radius),
       "t.pbtxt:3:3: world.random_obstacles[0]: placed 0 of 1 obstacles (seed 1): 10000 draws of "
       "the next came within its radius + clearance (1 m) of the robot's start or the goal; "
       "enlarge the region or lower the radius or clearance"},
      // The file's own entries keep their places in a family.
      {"agents {\n  person { start { x: 0 y: 0 } speed: -1 }\n  crowd { " + count + " " + region +
           " }\n}\n",
       "t.pbtxt:2:32: agents.person[0].speed: must be >= 0, got -1"},
      // Unknown fields inside the groups are the parser's.
      {crowd(count + " " + region + " sped { min: 1 max: 2 }"),
       "t.pbtxt:2:82: unknown field \"sped\" in sigmaplan.config.Crowd"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(ErrorOf(c.text), c.error) << c.text;
  }
}

TEST(ScenarioFamily, InstanceFileReplaysTheInstance) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("scenario_family_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* name : {"crowd20", "crossing", "distracted", "random"}) {
    SCOPED_TRACE(name);
    const ScenarioFile family(kFamiliesDir + "/" + name + ".pbtxt");
    ASSERT_TRUE(family.is_family());
    EXPECT_EQ(family.family_name(), name);
    for (std::uint64_t seed : {1u, 2u, 99u}) {
      const std::string text = family.InstanceText(seed);
      EXPECT_EQ(text, family.InstanceText(seed));
      const std::string path = (dir / (std::to_string(seed) + ".pbtxt")).string();
      std::ofstream(path) << text;
      const ScenarioFile instance(path);
      EXPECT_FALSE(instance.is_family());
      const Scenario a = family.Load(seed);
      const Scenario b = LoadScenarioFile(path);
      ASSERT_EQ(a.agents.size(), b.agents.size());
      for (std::size_t i = 0; i < a.agents.size(); ++i) {
        EXPECT_EQ(a.agents[i].position, b.agents[i].position);
        EXPECT_EQ(a.agents[i].route, b.agents[i].route);
        EXPECT_EQ(a.agents[i].speed, b.agents[i].speed);
        EXPECT_EQ(a.agents[i].radius, b.agents[i].radius);
        EXPECT_EQ(a.agents[i].enter_time, b.agents[i].enter_time);
        EXPECT_EQ(a.agents[i].modes.has_value(), b.agents[i].modes.has_value());
      }
      ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
      for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
        EXPECT_EQ(a.obstacles[i].center, b.obstacles[i].center);
        EXPECT_EQ(a.obstacles[i].radius, b.obstacles[i].radius);
      }
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.episode_steps, b.episode_steps);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(ScenarioFamily, ExampleFamiliesDrawTheirCounts) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_EQ(ScenarioFile(kFamiliesDir + "/crowd20.pbtxt").Load(seed).agents.size(), 20u);
    EXPECT_EQ(ScenarioFile(kFamiliesDir + "/crossing.pbtxt").Load(seed).agents.size(), 15u);
    EXPECT_EQ(ScenarioFile(kFamiliesDir + "/distracted.pbtxt").Load(seed).agents.size(), 20u);
    const Scenario r = ScenarioFile(kFamiliesDir + "/random.pbtxt").Load(seed);
    EXPECT_GE(r.agents.size(), 5u);
    EXPECT_LE(r.agents.size(), 19u);
    EXPECT_LE(r.obstacles.size(), 3u);
  }
}

TEST(ScenarioFamily, OrdinaryFileIsItsOwnInstance) {
  const ScenarioFile file(std::string(SIGMAPLAN_DEPLOY_CONFIG_DIR) + "/case1_paper.pbtxt");
  EXPECT_FALSE(file.is_family());
  EXPECT_EQ(file.Load(1).agents.size(), file.Load(2).agents.size());
  EXPECT_THROW(file.InstanceText(1), std::logic_error);
}

}  // namespace
}  // namespace sigmaplan
