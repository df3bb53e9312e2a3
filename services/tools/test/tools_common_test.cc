// Unit tests of the helpers shared by sigmaplan-episode and sigmaplan-eval.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "services/config/scenario_config.h"
#include "services/tools/cli.h"
#include "services/tools/output.h"
#include "services/tools/report.h"

#ifndef SIGMAPLAN_DEPLOY_CONFIG_DIR
#error "SIGMAPLAN_DEPLOY_CONFIG_DIR must point at deploy/config"
#endif

namespace sigmaplan::tools {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FlagParser TestParser() {
  FlagParser p("prog", "A test program.", {"prog --name x"});
  p.Add({"name", "NAME", "a name", "", true});
  p.Add({"count", "N", "a count", "3", false});
  p.Add({"verbose", "", "a switch", "", false});
  return p;
}

// ---------------------------------------------------------------- flags

TEST(FlagParserTest, SeparateAndInlineValuesAndSwitches) {
  const ParsedFlags f = TestParser().Parse({"--name", "abc", "--count=7", "--verbose"});
  EXPECT_FALSE(f.help());
  EXPECT_EQ(f.Get("name"), "abc");
  EXPECT_EQ(f.Get("count"), "7");
  EXPECT_TRUE(f.Has("verbose"));
  EXPECT_EQ(f.Get("verbose", "x"), "");
}

TEST(FlagParserTest, DefaultsWhenAbsent) {
  const ParsedFlags f = TestParser().Parse({"--name", "abc"});
  EXPECT_FALSE(f.Has("count"));
  EXPECT_EQ(f.Get("count", "3"), "3");
  EXPECT_FALSE(f.Has("verbose"));
}

TEST(FlagParserTest, HelpWinsOverEverythingElse) {
  EXPECT_TRUE(TestParser().Parse({"--bogus", "--help"}).help());
  EXPECT_TRUE(TestParser().Parse({"-h"}).help());
}

TEST(FlagParserTest, ValueMayLookLikeANegativeNumber) {
  EXPECT_EQ(TestParser().Parse({"--name", "x", "--count", "-2"}).Get("count"), "-2");
}

void ExpectUsageError(const std::vector<std::string>& args, const std::string& fragment) {
  try {
    TestParser().Parse(args);
    ADD_FAILURE() << "no error for " << ::testing::PrintToString(args);
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << "message: " << e.what();
  }
}

TEST(FlagParserTest, Errors) {
  ExpectUsageError({"--name", "x", "--nope"}, "unknown flag '--nope'");
  ExpectUsageError({"--name", "x", "-n"}, "unknown flag '-n'");
  ExpectUsageError({"--name"}, "'--name' needs a value");
  ExpectUsageError({"--name", "--verbose"}, "'--name' needs a value");
  ExpectUsageError({"--name="}, "non-empty value");
  ExpectUsageError({"--name", "x", "--name", "y"}, "given twice");
  ExpectUsageError({"--name", "x", "--verbose=1"}, "takes no value");
  ExpectUsageError({"--name", "x", "stray"}, "unexpected argument 'stray'");
  ExpectUsageError({"--count", "1"}, "missing required flag '--name'");
}

TEST(FlagParserTest, UsageListsFlagsDefaultsAndExample) {
  const std::string u = TestParser().Usage();
  EXPECT_NE(u.find("usage: prog --name NAME [--count N] [--verbose]"), std::string::npos) << u;
  EXPECT_NE(u.find("(default: 3)"), std::string::npos) << u;
  EXPECT_NE(u.find("(required)"), std::string::npos) << u;
  EXPECT_NE(u.find("--help"), std::string::npos) << u;
  EXPECT_NE(u.find("prog --name x"), std::string::npos) << u;
}

// ---------------------------------------------------------------- numbers

TEST(ParseNumberTest, StrictIntegers) {
  EXPECT_EQ(ParseInt("42", "--n", 0, 100), 42);
  EXPECT_EQ(ParseInt("-5", "--n", -10, 10), -5);
  for (const char* bad : {"", "4x", "x4", " 4", "4 ", "+4", "4.0", "1e3", "0x10"}) {
    EXPECT_THROW(ParseInt(bad, "--n", 0, 100000), UsageError) << "'" << bad << "'";
  }
  EXPECT_THROW(ParseInt("101", "--n", 0, 100), UsageError);
  EXPECT_THROW(ParseInt("99999999999999999999", "--n", 0, 100), UsageError);
  try {
    ParseInt("abc", "--episodes", 1, 10);
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--episodes"), std::string::npos);
  }
}

TEST(ParseNumberTest, StrictUnsigned64) {
  EXPECT_EQ(ParseUint64("0", "--seed"), 0u);
  EXPECT_EQ(ParseUint64("18446744073709551615", "--seed"),
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_THROW(ParseUint64("18446744073709551616", "--seed"), UsageError);
  EXPECT_THROW(ParseUint64("-1", "--seed"), UsageError);
  EXPECT_THROW(ParseUint64("3x", "--seed"), UsageError);
}

// ---------------------------------------------------------------- variants

TEST(VariantTest, ListInOrderNormalised) {
  const auto v = ParseVariantList("ecut-aware,mc-020,const-velocity", "--variants");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(VariantName(v[0]), "ecut-aware");
  EXPECT_EQ(VariantName(v[1]), "mc-20");
  EXPECT_EQ(VariantName(v[2]), "const-velocity");
}

TEST(VariantTest, BadNamesAreNamed) {
  try {
    ParseVariantList("ecut-aware,ecut-bogus", "--variants");
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("ecut-bogus"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseVariantList("ecut-aware,", "--variants"), UsageError);
  EXPECT_THROW(ParseVariantList("mc-20,mc-20", "--variants"), UsageError);
  EXPECT_THROW(ParseVariant("mc-0", "--variant"), UsageError);
}

// ---------------------------------------------------------------- statistics

TEST(MeanBandTest, KnownVector) {
  // mean 5, population variance 4, std 2.
  const Band b = MeanBand({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(b.n, 8);
  EXPECT_DOUBLE_EQ(b.mean, 5.0);
  EXPECT_DOUBLE_EQ(b.half_width, 1.96 * 2.0);
}

TEST(MeanBandTest, SingleEmptyAndNonFinite) {
  const Band one = MeanBand({3.5});
  EXPECT_DOUBLE_EQ(one.mean, 3.5);
  EXPECT_DOUBLE_EQ(one.half_width, 0.0);
  const Band none = MeanBand({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(FormatBand(none, 2), "n/a");
  const Band skip = MeanBand({1.0, kInf, 3.0, std::nan("")});
  EXPECT_EQ(skip.n, 2);
  EXPECT_DOUBLE_EQ(skip.mean, 2.0);
  EXPECT_DOUBLE_EQ(skip.half_width, 1.96);
}

TEST(ViolationTest, CountStepsBelowThresholds) {
  // Thresholds 0 / 0.25 / 0.5, strict.
  const auto c = CountStepsBelow({-0.1, 0.0, 0.1, 0.25, 0.3, 0.5, 0.7});
  EXPECT_EQ(c[0], 1);
  EXPECT_EQ(c[1], 3);
  EXPECT_EQ(c[2], 5);
}

EpisodeSummary Summary(std::array<int, 3> agent_below, int obstacle_below, double min_agent,
                       double cost, bool goal, double t_goal, double mean_ms, double max_ms) {
  EpisodeSummary s;
  s.agent_steps_below = agent_below;
  s.obstacle_steps_below = {obstacle_below, obstacle_below, obstacle_below};
  s.min_agent_distance = min_agent;
  s.min_obstacle_distance = 1.0;
  s.cumulative_cost = cost;
  s.cumulative_qc = cost / 2;
  s.goal_reached = goal;
  s.time_to_goal = t_goal;
  s.mean_planner_ms = mean_ms;
  s.max_planner_ms = max_ms;
  return s;
}

TEST(AggregateTest, EpisodesAndStepsBelow) {
  const std::vector<EpisodeSummary> e = {
      Summary({0, 0, 2}, 0, 0.4, 10.0, true, 2.0, 10.0, 20.0),
      Summary({0, 1, 3}, 2, 0.2, 20.0, false, 0.0, 12.0, 30.0),
      Summary({0, 0, 0}, 0, 0.9, 30.0, true, 3.0, 14.0, 25.0),
  };
  const VariantStats s = Aggregate("ecut-aware", e);
  EXPECT_EQ(s.variant, "ecut-aware");
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.agent_episodes_below, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(s.agent_steps_below, (std::array<int, 3>{0, 1, 5}));
  EXPECT_EQ(s.obstacle_episodes_below, 1);
  EXPECT_EQ(s.obstacle_steps_below, 2);
  EXPECT_EQ(s.contact_episodes, 0);
  std::vector<EpisodeSummary> touching = e;
  touching[0].contact_steps = 3;
  touching[0].contact_steps_before_goal = 2;
  touching[2].contact_steps = 1;
  const VariantStats t = Aggregate("ecut-aware", touching);
  EXPECT_EQ(t.contact_episodes, 2);
  EXPECT_EQ(t.contact_steps, 4);
  EXPECT_EQ(t.contact_episodes_before_goal, 1);
  EXPECT_EQ(t.contact_steps_before_goal, 2);
  EXPECT_DOUBLE_EQ(s.min_agent_distance.mean, 0.5);
  EXPECT_DOUBLE_EQ(s.cumulative_cost.mean, 20.0);
  EXPECT_DOUBLE_EQ(s.cumulative_cost.half_width, 1.96 * std::sqrt(200.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.cumulative_qc.mean, 10.0);
  EXPECT_EQ(s.goal_reached, 2);
  EXPECT_DOUBLE_EQ(s.mean_time_to_goal, 2.5);
  EXPECT_DOUBLE_EQ(s.mean_planner_ms, 12.0);
  EXPECT_DOUBLE_EQ(s.max_planner_ms, 30.0);
}

TEST(AggregateTest, NoGoalReachedGivesNoTime) {
  const VariantStats s = Aggregate("x", {Summary({0, 0, 0}, 0, 1.0, 1.0, false, 0, 1, 1)});
  EXPECT_EQ(s.goal_reached, 0);
  EXPECT_TRUE(std::isnan(s.mean_time_to_goal));
  EXPECT_EQ(FormatFixed(s.mean_time_to_goal, 2), "n/a");
}

// ---------------------------------------------------------------- formatting

TEST(FormatTest, Durations) {
  EXPECT_EQ(FormatDuration(0.4), "0s");
  EXPECT_EQ(FormatDuration(12.0), "12s");
  EXPECT_EQ(FormatDuration(72.0), "1m12s");
  EXPECT_EQ(FormatDuration(125.0), "2m05s");
  EXPECT_EQ(FormatDuration(3600 + 2 * 60 + 3), "1h02m03s");
  EXPECT_EQ(FormatDuration(-1.0), "?");
}

TEST(FormatTest, ProgressBar) {
  const std::string bar = ProgressBar::Render(37, 300, 72.0, 10);
  EXPECT_EQ(bar.rfind("[#.........] 37/300 episodes, elapsed 1m12s, eta 8m32s", 0), 0u) << bar;
  EXPECT_EQ(ProgressBar::Render(0, 4, 0.0, 4).rfind("[....] 0/4 episodes, elapsed 0s, eta ?", 0),
            0u);
  EXPECT_EQ(ProgressBar::Render(4, 4, 5.0, 4).rfind("[####] 4/4 episodes, elapsed 5s, eta 0s", 0),
            0u);
  std::ostringstream out;
  ProgressBar p(2, out);
  p.Start();
  p.Tick();
  p.Tick();
  p.Finish();
  EXPECT_NE(out.str().find("2/2 episodes"), std::string::npos);
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(FormatTest, EvalSummaryHasOneRowPerVariant) {
  const std::vector<EpisodeSummary> e = {Summary({0, 0, 1}, 0, 0.4, 10.0, true, 2.0, 10, 20)};
  EvalInfo info;
  info.scenario_name = "case";
  info.scenario_path = "case.pbtxt";
  info.episodes = 1;
  info.seed_base = 7;
  info.wall_seconds = 72.0;
  info.command_line = "sigmaplan-eval --x";
  const std::string md =
      FormatEvalSummary(info, {Aggregate("ecut-aware", e), Aggregate("mc-20", e)});
  EXPECT_NE(
      md.find(
          "\n| ecut-aware | 1 | 0 / 0 / 1 | 0 / 0 / 1 | 0 / 0 | 0 / 0 (0 / 0) | 0.400 ± 0.000 |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("\n| mc-20 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1m12s"), std::string::npos) << md;
  EXPECT_NE(md.find("`sigmaplan-eval --x`"), std::string::npos) << md;
  EXPECT_EQ(md.find("- instances:"), std::string::npos) << md;
  info.family = "crowd20";
  EXPECT_NE(FormatEvalSummary(info, {Aggregate("ecut-aware", e)})
                .find("\n- instances: the scenario is the family crowd20; episode e runs its "
                      "instance drawn with the episode's seed, the same instance for every "
                      "variant\n"),
            std::string::npos);
}

TEST(FormatTest, EpisodeSummaryNamesTheInstanceOfAFamilyOnly) {
  EpisodeResult result;
  EpisodeInfo info{"crowd20", "crowd20.pbtxt", "ecut-aware", 3, 0.05, ""};
  const std::string plain = FormatEpisodeSummary(info, result);
  EXPECT_EQ(plain.find("instance"), std::string::npos) << plain;
  info.instance = "family crowd20, seed 3";
  const std::string drawn = FormatEpisodeSummary(info, result);
  EXPECT_NE(drawn.find("scenario:              crowd20 (crowd20.pbtxt)\n"
                       "instance:              family crowd20, seed 3\n"
                       "variant:               ecut-aware\n"),
            std::string::npos)
      << drawn;
}

TEST(FormatTest, CsvRows) {
  EXPECT_EQ(CsvNumber(0.5), "0.5");
  EXPECT_EQ(CsvNumber(kInf), "inf");
  EXPECT_EQ(CsvNumber(std::nan("")), "nan");
  StepMetrics m;
  m.step = 4;
  m.time = 0.25;
  m.robot = Eigen::Vector3d(1, 2, 0);
  m.agents = {Eigen::Vector2d(3, 4), Eigen::Vector2d(5, 6)};
  m.cumulative_cost = 1.5;
  std::ostringstream steps;
  std::ostringstream agents;
  std::ostringstream eval;
  WriteStepsCsv(steps, {m});
  WriteAgentsCsv(agents, {m});
  WriteEvalCsvRows(eval, "ecut-aware", 2, 9, {m});
  EXPECT_EQ(steps.str().substr(0, steps.str().find('\n')), kStepsCsvHeader);
  EXPECT_EQ(agents.str(), std::string(kAgentsCsvHeader) + "\n4,0,3,4\n4,1,5,6\n");
  EXPECT_EQ(eval.str(), "ecut-aware,2,9,4,0.25,1.5,0,0,0,0,1,2,0\n");
  // People present by their scenario indices (the others not entered yet).
  m.agent_ids = {2, 7};
  std::ostringstream present;
  WriteAgentsCsv(present, {m});
  EXPECT_EQ(present.str(), std::string(kAgentsCsvHeader) + "\n4,2,3,4\n4,7,5,6\n");
}

TEST(FormatTest, AnimationFiles) {
  // One step, H = 25: forecasts at k = 0, 10, 20 and 25; the plan and one sample.
  StepForecast f;
  f.truth_ids = {3};
  f.truth = {Eigen::Vector2d(1, 2)};
  f.predicted_ids = {3};
  for (int k = 0; k <= 25; ++k) {
    AgentMoments m;
    m.mean = Eigen::Vector2d(k, 0);
    m.cov << 0.5, 0.25, 0.25, 1;
    f.moments.push_back({m});
  }
  f.plan = Eigen::Matrix2Xd::Zero(2, 2);
  f.plan(0, 1) = 1;
  f.plan_cost = 7;
  f.sample_index = {4};
  f.sample_cost = {8};
  f.sample_weight = {0.5};
  f.samples = {Eigen::Matrix2Xd::Ones(2, 2)};
  std::ostringstream people;
  std::ostringstream forecasts;
  std::ostringstream samples;
  std::ostringstream walls;
  WritePeopleCsv(people, {f});
  WriteForecastsCsv(forecasts, {f});
  WriteSamplesCsv(samples, {f});
  Wall wall;
  wall.points = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)};
  wall.thickness = 0.2;
  WriteWallsCsv(walls, {wall});
  EXPECT_EQ(people.str(), std::string(kPeopleCsvHeader) + "\n0,3,1,2\n");
  EXPECT_EQ(forecasts.str(), std::string(kForecastsCsvHeader) +
                                 "\n0,3,0,0,0,0.5,0.25,1\n0,3,10,10,0,0.5,0.25,1\n"
                                 "0,3,20,20,0,0.5,0.25,1\n0,3,25,25,0,0.5,0.25,1\n");
  EXPECT_EQ(samples.str(), std::string(kSamplesCsvHeader) +
                               "\n0,-1,7,nan,0,0,0\n0,-1,7,nan,1,1,0\n0,4,8,0.5,0,1,1\n"
                               "0,4,8,0.5,1,1,1\n");
  EXPECT_EQ(walls.str(), std::string(kWallsCsvHeader) + "\n0,0,0.2,0,0\n0,0,0.2,1,0\n");
}

TEST(FormatTest, EpisodeCsvsAddWallsAndMapOnlyWhenTheScenarioHasThem) {
  char dir[] = "/tmp/tools_episode_csvs_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  Scenario scenario;
  const EpisodeResult result;
  const std::string d = dir;
  EXPECT_EQ(WriteEpisodeCsvs(d, scenario, result),
            (std::vector<std::string>{d + "/steps.csv", d + "/agents.csv", d + "/world.csv"}));
  Wall wall;
  wall.points = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)};
  wall.thickness = 0.2;
  scenario.walls = {wall};
  scenario.map_file = "/maps/../maps/ward.yaml";
  EXPECT_EQ(WriteEpisodeCsvs(d, scenario, result),
            (std::vector<std::string>{d + "/steps.csv", d + "/agents.csv", d + "/world.csv",
                                      d + "/walls.csv", d + "/map.txt"}));
  EXPECT_EQ(MapFileLine(scenario), "map: /maps/ward.yaml\n");
  std::ostringstream map;
  map << std::ifstream(d + "/map.txt").rdbuf();
  EXPECT_EQ(map.str(), "map: /maps/ward.yaml\n");
  std::ostringstream walls;
  walls << std::ifstream(d + "/walls.csv").rdbuf();
  EXPECT_EQ(walls.str(), std::string(kWallsCsvHeader) + "\n0,0,0.2,0,0\n0,0,0.2,1,0\n");
  for (const char* name : {"steps.csv", "agents.csv", "world.csv", "walls.csv", "map.txt"}) {
    std::remove((d + "/" + name).c_str());
  }
  rmdir(dir);
}

TEST(OneLineTest, JoinsLines) {
  EXPECT_EQ(OneLine("a:1:1: x\nb:2:2: y\n"), "a:1:1: x; b:2:2: y");
  EXPECT_EQ(OneLine("plain"), "plain");
}

// ---------------------------------------------------------------- scenario families

TEST(ScenarioFamilyTest, ExampleFamiliesDrawValidScenarios) {
  for (const char* name : {"crowd20", "crossing", "distracted", "random"}) {
    const ScenarioFile file(std::string(SIGMAPLAN_DEPLOY_CONFIG_DIR) + "/families/" + name +
                            ".pbtxt");
    EXPECT_TRUE(file.is_family()) << name;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      EXPECT_NO_THROW(LoadValidScenario(file, seed)) << name << " seed " << seed;
    }
    EXPECT_EQ(file.InstanceLabel(4), std::string("family ") + name + ", seed 4");
  }
}

TEST(ScenarioFamilyTest, ConfigErrorsOfTheDrawStayConfigErrors) {
  char path[] = "/tmp/tools_family_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  const std::string text =
      "agents {\n  crowd { count { min: 9 max: 9 } region { x_min: 0 x_max: 1 y_min: 0 "
      "y_max: 1 } spacing: 1 }\n}\n";
  ASSERT_EQ(write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  close(fd);
  const ScenarioFile file(path);
  try {
    LoadValidScenario(file, 1);
    ADD_FAILURE() << "an impossible crowd was drawn";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(std::string(path) + ":2:3: agents.crowd[0]: placed "),
              std::string::npos)
        << e.what();
  }
  std::remove(path);
}

TEST(ShellQuoteTest, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(ShellQuote("--episodes=4"), "--episodes=4");
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote(""), "''");
  const char* argv[] = {"prog", "--x", "a b"};
  EXPECT_EQ(JoinCommandLine(3, argv), "prog --x 'a b'");
}

}  // namespace
}  // namespace sigmaplan::tools
