#include "services/config/pipeline_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sigmaplan {
namespace {

#ifndef SIGMAPLAN_DEPLOY_CONFIG_DIR
#error "SIGMAPLAN_DEPLOY_CONFIG_DIR must point at deploy/config"
#endif

namespace fs = std::filesystem;

const std::string kDeployDir = SIGMAPLAN_DEPLOY_CONFIG_DIR;
const std::string kCase1 = kDeployDir + "/pipeline_case1.pbtxt";
const std::string kLockstep = kDeployDir + "/pipeline_case1_lockstep.pbtxt";
const std::string kScenario = kDeployDir + "/case1_pipeline.pbtxt";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  ASSERT_TRUE(out) << path;
  out << text;
}

/// `text` with the first occurrence of `from` replaced by `to` (which must exist).
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// A fresh temporary directory per test, removed afterwards.
class PipelineConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "pipeline_config_test.XXXXXX").string();
    ASSERT_NE(mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Writes `name` under the temporary directory; returns its path.
  std::string File(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    fs::create_directories(fs::path(path).parent_path());
    Write(path, text);
    return path;
  }

  /// The ConfigError message of loading `text` as <dir>/p.pbtxt (next to a copy
  /// of the shipped scenario, s.pbtxt), or "" if it loads.
  std::string ErrorOf(const std::string& text) {
    File("s.pbtxt", Slurp(kScenario));
    const std::string path = File("p.pbtxt", text);
    try {
      LoadPipelineFile(path);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  /// params_hash of a pipeline file naming the scenario `scenario_text`.
  std::uint64_t HashOf(const std::string& scenario_text, const std::string& name) {
    File(name + ".scenario.pbtxt", scenario_text);
    const std::string path = File(name + ".pbtxt", "scenario: \"" + name + ".scenario.pbtxt\"\n");
    return LoadPipelineFile(path).params_hash;
  }

  std::string dir_;
};

// --- the shipped files ---------------------------------------------------------

TEST(PipelineConfig, ShippedRealTimeFileLoadsAsWritten) {
  const PipelineConfig c = LoadPipelineFile(kCase1);
  EXPECT_EQ(c.source, kCase1);
  EXPECT_EQ(c.scenario.name, "case1_pipeline");
  EXPECT_EQ(c.scenario.episode_steps, 140);
  EXPECT_EQ(c.transport.backend, "fastdds");
  EXPECT_EQ(c.transport.domain_id, 42);
  EXPECT_EQ(c.transport.profiles_file, kDeployDir + "/../dds/fastdds_loopback.xml");
  EXPECT_TRUE(fs::is_regular_file(c.transport.profiles_file)) << c.transport.profiles_file;
  EXPECT_EQ(c.transport.participant_profile, "sigmaplan_loopback");
  EXPECT_EQ(c.estimator.publish_rate_hz, 0.0);
  EXPECT_EQ(c.estimator.frame_id, "map");
  EXPECT_FALSE(c.estimator.detections_best_effort);
  EXPECT_EQ(c.planner.max_input_age_ns, 100'000'000);
  EXPECT_EQ(c.planner.worker_timeout_ns, 500'000'000);
  EXPECT_EQ(c.planner.shard_deadline_ns, 30'000'000);
  EXPECT_TRUE(c.planner.evaluate_locally);
  EXPECT_TRUE(c.planner.goal_from_scenario);
  EXPECT_EQ(c.planner.frame_id, "map");
  EXPECT_EQ(c.worker.threads, 1);
  EXPECT_EQ(c.worker.status_period_ns, 100'000'000);
  EXPECT_FALSE(c.simulator.lockstep);
  EXPECT_EQ(c.simulator.seed, 1u);
  EXPECT_EQ(c.simulator.steps, 0);
  EXPECT_EQ(c.simulator.frame_id, "map");
  EXPECT_NE(c.params_hash, 0u);
}

TEST(PipelineConfig, ShippedLockstepFileLoadsAsWritten) {
  const PipelineConfig c = LoadPipelineFile(kLockstep);
  EXPECT_EQ(c.scenario.name, "case1_pipeline");
  EXPECT_EQ(c.transport.domain_id, 42);
  EXPECT_TRUE(c.simulator.lockstep);
  EXPECT_EQ(c.simulator.lockstep_timeout_ns, 2'000'000'000);  // default
  EXPECT_EQ(c.planner.shard_deadline_ns, 30'000'000);
  EXPECT_NE(c.params_hash, 0u);
}

TEST(PipelineConfig, ShippedFilesShareTheParamsHash) {
  EXPECT_EQ(LoadPipelineFile(kCase1).params_hash, LoadPipelineFile(kLockstep).params_hash);
}

// --- defaults and paths --------------------------------------------------------

TEST_F(PipelineConfigFiles, OnlyTheScenarioKeepsDefaults) {
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig c = LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\n"));
  const PipelineConfig d;
  EXPECT_EQ(c.transport.backend, "fastdds");
  EXPECT_EQ(c.transport.domain_id, 0);
  EXPECT_EQ(c.transport.profiles_file, "");
  EXPECT_EQ(c.planner.max_input_age_ns, d.planner.max_input_age_ns);
  EXPECT_EQ(c.planner.worker_timeout_ns, d.planner.worker_timeout_ns);
  EXPECT_EQ(c.planner.shard_deadline_ns, d.planner.shard_deadline_ns);
  EXPECT_EQ(c.planner.goal_from_scenario, d.planner.goal_from_scenario);
  EXPECT_FALSE(d.planner.goal_from_scenario);  // idle until a goal arrives
  EXPECT_EQ(c.planner.map_from_topic, d.planner.map_from_topic);
  EXPECT_FALSE(d.planner.map_from_topic);  // the scenario's map until one comes on map
  EXPECT_EQ(c.estimator.max_future_stamp_ns, 500'000'000);
  EXPECT_EQ(c.estimator.stamp_resync_after, 20);
  EXPECT_EQ(c.planner.max_future_stamp_ns, 500'000'000);
  EXPECT_EQ(c.planner.stamp_resync_after, 20);
  EXPECT_EQ(c.planner.verify_samples, 32);  // workers are checked by default
  EXPECT_EQ(c.planner.worker_backoff_ns, 10'000'000'000);
  EXPECT_FALSE(c.planner.verify_seed.has_value());
  EXPECT_EQ(c.worker.threads, 1);
  EXPECT_EQ(c.simulator.lockstep_timeout_ns, d.simulator.lockstep_timeout_ns);
  EXPECT_EQ(c.simulator.seed, 1u);
}

// Every process loads the scenario itself: a family, whose instance needs a
// seed they would have to agree on, is refused; they run a written instance.
TEST_F(PipelineConfigFiles, ScenarioFamilyIsRefused) {
  File("family.pbtxt",
       "agents {\n  crowd { count { min: 1 max: 1 } region { x_min: 0 x_max: 1 "
       "y_min: 0 y_max: 1 } }\n}\n");
  const std::string path = File("p.pbtxt", "scenario: \"family.pbtxt\"\n");
  try {
    LoadPipelineFile(path);
    FAIL() << "a pipeline ran a scenario family";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir_ + "/family.pbtxt:2:3: agents.crowd[0]: this scenario is a family"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("sigmaplan-episode --seed S --write-instance FILE"), std::string::npos)
        << what;
  }
}

TEST_F(PipelineConfigFiles, PathsAreRelativeToThePipelineFile) {
  File("sub/scen.pbtxt", "name: \"in_sub\"\n");
  const std::string path = File("p.pbtxt",
                                "scenario: \"sub/scen.pbtxt\"\n"
                                "transport { profiles_file: \"dds/x.xml\" }\n");
  const PipelineConfig c = LoadPipelineFile(path);
  EXPECT_EQ(c.scenario.name, "in_sub");
  EXPECT_EQ(c.transport.profiles_file, dir_ + "/dds/x.xml");

  // Absolute paths stay as written.
  const std::string abs = File("q.pbtxt", "scenario: \"" + dir_ +
                                              "/sub/scen.pbtxt\"\n"
                                              "transport { profiles_file: \"/etc/x.xml\" }\n");
  const PipelineConfig a = LoadPipelineFile(abs);
  EXPECT_EQ(a.scenario.name, "in_sub");
  EXPECT_EQ(a.transport.profiles_file, "/etc/x.xml");
}

TEST_F(PipelineConfigFiles, SecurityKeystore) {
  File("s.pbtxt", Slurp(kScenario));
  EXPECT_EQ(LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\n")).security_keystore, "");
  fs::create_directories(dir_ + "/keys/enclaves");
  const PipelineConfig c = LoadPipelineFile(
      File("q.pbtxt", "scenario: \"s.pbtxt\"\ntransport { security_keystore: \"keys\" }\n"));
  EXPECT_EQ(c.security_keystore, dir_ + "/keys");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport {\n  security_keystore: \"nokeys\"\n}\n"),
            dir_ + "/p.pbtxt:3:3: transport.security_keystore: \"" + dir_ +
                "/nokeys\" is not a keystore (no enclaves/ in it; make one with "
                "deploy/security/make_keystore.sh)");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport { security_keystore: \"\" }\n"),
            dir_ +
                "/p.pbtxt:2:13: transport.security_keystore: is empty (leave it out for no "
                "security)");
}

// A robot file: the shipped example runs without people or goal; the
// simulation's fields are refused with their place; a pipeline names a
// scenario or a robot, and a robot has no scenario goal to start with.
TEST_F(PipelineConfigFiles, RobotFileInsteadOfAScenario) {
  File("r.pbtxt", Slurp(kDeployDir + "/robot_case1.pbtxt"));
  const PipelineConfig c = LoadPipelineFile(File("q.pbtxt", "robot: \"r.pbtxt\"\n"));
  EXPECT_FALSE(c.simulated);
  EXPECT_TRUE(c.scenario.agents.empty());
  EXPECT_EQ(c.scenario.planner.mppi.samples, 500);
  EXPECT_EQ(c.scenario.tracker.kind, TrackerKind::kKalman);
  EXPECT_NE(c.params_hash, 0u);
  EXPECT_TRUE(LoadPipelineFile(File("s.pbtxt", "scenario: \"r.pbtxt\"\n")).simulated);

  File("bad.pbtxt", "dt: 0.05\nagents {\n  start { x: 1 y: 2 }\n}\n");
  EXPECT_NE(ErrorOf("robot: \"bad.pbtxt\"\n")
                .find(dir_ + "/bad.pbtxt:2:1: unknown field \"agents\" in "
                             "sigmaplan.config.RobotConfig (a robot file holds only"),
            std::string::npos)
      << ErrorOf("robot: \"bad.pbtxt\"\n");
  File("bad2.pbtxt", "mppi { samples: -1 }\n");
  EXPECT_EQ(ErrorOf("robot: \"bad2.pbtxt\"\n"),
            dir_ + "/bad2.pbtxt:1:8: mppi.samples: must be > 0, got -1");
  EXPECT_EQ(ErrorOf("scenario: \"r.pbtxt\"\nrobot: \"r.pbtxt\"\n"),
            dir_ +
                "/p.pbtxt:2:1: pipeline.robot: and scenario are both set: a pipeline runs a "
                "simulated world (scenario) or a real robot (robot), not both");
  EXPECT_EQ(ErrorOf("robot: \"r.pbtxt\"\nplanner { goal_from_scenario: true }\n"),
            dir_ +
                "/p.pbtxt:2:11: planner.goal_from_scenario: needs a scenario: a robot file has "
                "no goal (send one on goal_pose or plan)");
  EXPECT_NE(ErrorOf("robot: \"none.pbtxt\"\n").find("pipeline.robot: cannot open"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, RosGraphAndNodePrefix) {
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig d = LoadPipelineFile(File("d.pbtxt", "scenario: \"s.pbtxt\"\n"));
  EXPECT_TRUE(d.ros_graph);
  EXPECT_EQ(d.node_prefix, "sigmaplan_");
  const PipelineConfig c = LoadPipelineFile(
      File("q.pbtxt",
           "scenario: \"s.pbtxt\"\ntransport { ros_graph: false node_prefix: \"robot1_\" }\n"));
  EXPECT_FALSE(c.ros_graph);
  EXPECT_EQ(c.node_prefix, "robot1_");
  EXPECT_EQ(
      LoadPipelineFile(File("e.pbtxt", "scenario: \"s.pbtxt\"\ntransport { node_prefix: \"\" }\n"))
          .node_prefix,
      "");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport {\n  node_prefix: \"my-robot/\"\n}\n"),
            dir_ +
                "/p.pbtxt:3:3: transport.node_prefix: \"my-robot/\" is not the start of a ROS 2 "
                "node name (letters, digits and '_', not starting with a digit)");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport { node_prefix: \"2nd_\" }\n"),
            dir_ +
                "/p.pbtxt:2:13: transport.node_prefix: \"2nd_\" is not the start of a ROS 2 "
                "node name (letters, digits and '_', not starting with a digit)");
}

TEST_F(PipelineConfigFiles, RosNamespace) {
  File("s.pbtxt", Slurp(kScenario));
  EXPECT_EQ(LoadPipelineFile(File("d.pbtxt", "scenario: \"s.pbtxt\"\n")).transport.ros_namespace,
            "/");
  EXPECT_EQ(LoadPipelineFile(File("n.pbtxt",
                                  "scenario: \"s.pbtxt\"\ntransport { ros_namespace: "
                                  "\"/fleet/robot_1\" }\n"))
                .transport.ros_namespace,
            "/fleet/robot_1");
  const std::string why =
      "is not a ROS 2 namespace (\"/\", or \"/robot1\", \"/a/b\": letters, digits and '_', no "
      "token starting with a digit, no trailing '/')";
  for (const char* bad : {"robot1", "/robot1/", "/1robot", "//robot1", "/ro-bot", ""}) {
    EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport {\n  ros_namespace: \"" + std::string(bad) +
                      "\"\n}\n"),
              dir_ + "/p.pbtxt:3:3: transport.ros_namespace: \"" + bad + "\" " + why)
        << bad;
  }
}

TEST_F(PipelineConfigFiles, OdometryFramesAndTransforms) {
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig d = LoadPipelineFile(File("d.pbtxt", "scenario: \"s.pbtxt\"\n"));
  EXPECT_EQ(d.simulator.odom_frame, "odom");
  EXPECT_TRUE(d.simulator.odom_offset.isZero());
  EXPECT_EQ(d.planner.transform_tolerance_ns, 500'000'000);
  const PipelineConfig c = LoadPipelineFile(
      File("q.pbtxt",
           "scenario: \"s.pbtxt\"\nplanner { transform_tolerance_ms: 50 }\n"
           "simulator { odom_frame: \"odom_wheels\" odom_offset { x: 1 y: -2 theta: 0.5 } }\n"));
  EXPECT_EQ(c.simulator.odom_frame, "odom_wheels");
  EXPECT_EQ(c.simulator.odom_offset, Eigen::Vector3d(1, -2, 0.5));
  EXPECT_EQ(c.planner.transform_tolerance_ns, 50'000'000);
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nsimulator { odom_frame: \"base_link\" }\n"),
            dir_ +
                "/p.pbtxt:2:13: simulator.odom_frame: must name a frame other than base_link, "
                "got \"base_link\"");
  EXPECT_EQ(
      ErrorOf("scenario: \"s.pbtxt\"\nsimulator { odom_frame: \"map\" odom_offset { x: 1 } }\n"),
      dir_ + "/p.pbtxt:2:31: simulator.odom_offset: needs an odom_frame other than frame_id");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nsimulator { odom_offset { x: inf } }\n"),
            dir_ + "/p.pbtxt:2:13: simulator.odom_offset: must be finite and within 1e6 m");
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { transform_tolerance_ms: -1 }\n")
                .find("planner.transform_tolerance_ms: must be a duration in [0, 1e9] ms"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, DurationsAreMillisecondsToNanoseconds) {
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig c =
      LoadPipelineFile(File("p.pbtxt",
                            "scenario: \"s.pbtxt\"\n"
                            "planner { max_input_age_ms: 0.5 shard_deadline_ms: 12.25 }\n"
                            "simulator { lockstep_timeout_ms: 3000 }\n"));
  EXPECT_EQ(c.planner.max_input_age_ns, 500'000);
  EXPECT_EQ(c.planner.shard_deadline_ns, 12'250'000);
  EXPECT_EQ(c.simulator.lockstep_timeout_ns, 3'000'000'000);
}

// --- params_hash ---------------------------------------------------------------

TEST_F(PipelineConfigFiles, HashFollowsCostRelevantScenarioValues) {
  const std::string scenario = Slurp(kScenario);
  const std::uint64_t base = HashOf(scenario, "base");
  EXPECT_EQ(base, LoadPipelineFile(kCase1).params_hash);  // the file's place does not count
  EXPECT_NE(HashOf(Replace(scenario, "goal_weight: 2.0", "goal_weight: 2.5"), "goal"), base);
  EXPECT_NE(HashOf(Replace(scenario, "samples: 500", "samples: 400"), "samples"), base);
  EXPECT_NE(HashOf(Replace(scenario, "risk_alpha: 1.96", "risk_alpha: 1.5"), "alpha"), base);
  EXPECT_NE(
      HashOf(Replace(scenario, "variant: \"ecut-aware\"", "variant: \"ecut-mean\""), "variant"),
      base);
  EXPECT_NE(HashOf(Replace(scenario, "radius: 1.0 }", "radius: 1.1 }"), "obstacle"), base);
}

TEST_F(PipelineConfigFiles, HashIgnoresThreadsCommentsAndLayout) {
  const std::string scenario = Slurp(kScenario);
  const std::uint64_t base = HashOf(scenario, "base");
  EXPECT_EQ(HashOf(Replace(scenario, "threads: 1", "threads: 8"), "threads8"), base);
  EXPECT_EQ(HashOf(Replace(scenario, "  threads: 1\n", ""), "nothreads"), base);
  EXPECT_EQ(
      HashOf("# a new first line\n" + Replace(scenario, "# M (paper, CPU)", "# another comment"),
             "comments"),
      base);
  EXPECT_EQ(HashOf(Replace(scenario, "samples: 500             ", "samples:500\n\n"), "layout"),
            base);
}

TEST_F(PipelineConfigFiles, HashIgnoresThePipelineFileItself) {
  File("s.pbtxt", Slurp(kScenario));
  const std::uint64_t a = LoadPipelineFile(File("a.pbtxt", "scenario: \"s.pbtxt\"\n")).params_hash;
  const std::uint64_t b = LoadPipelineFile(File("b.pbtxt",
                                                "scenario: \"s.pbtxt\"\n"
                                                "worker { threads: 8 }\n"
                                                "transport { domain_id: 7 }\n"
                                                "simulator { lockstep: true seed: 9 }\n"))
                              .params_hash;
  EXPECT_EQ(a, b);
}

// --- errors: "file:line:col: path.field: what" ---------------------------------

TEST_F(PipelineConfigFiles, DomainIdOutOfRange) {
  const std::string e = ErrorOf("scenario: \"s.pbtxt\"\ntransport {\n  domain_id: 300\n}\n");
  EXPECT_EQ(e, dir_ + "/p.pbtxt:3:3: transport.domain_id: must be in [0, 232], got 300");
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\ntransport { domain_id: -1 }\n")
                .find("p.pbtxt:2:13: transport.domain_id:"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport { domain_id: 232 }\n"), "");
}

TEST_F(PipelineConfigFiles, StampGuardBounds) {
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nestimator { max_future_stamp_ms: -1 }\n"),
            dir_ +
                "/p.pbtxt:2:13: estimator.max_future_stamp_ms: must be a duration in [0, 1e9] "
                "ms, got -1.000000");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nplanner { stamp_resync_after: 0 }\n"),
            dir_ + "/p.pbtxt:2:11: planner.stamp_resync_after: must be in [1, 1000000], got 0");
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nestimator { max_future_stamp_ms: 0 "
                    "stamp_resync_after: 5 }\nplanner { max_future_stamp_ms: 250 }\n"),
            "");
}

TEST_F(PipelineConfigFiles, WorkerVerification) {
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nplanner { verify_samples: -1 }\n"),
            dir_ + "/p.pbtxt:2:11: planner.verify_samples: must be in [0, 1000000], got -1");
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { worker_backoff_ms: -1 }\n")
                .find("planner.worker_backoff_ms: must be a duration"),
            std::string::npos);
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig c = LoadPipelineFile(
      File("p.pbtxt", "scenario: \"s.pbtxt\"\nplanner { verify_samples: 0 verify_seed: 7 }\n"));
  EXPECT_EQ(c.planner.verify_samples, 0);
  EXPECT_EQ(c.planner.verify_seed, std::optional<std::uint64_t>(7));
}

TEST_F(PipelineConfigFiles, MaxStampAge) {
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { max_stamp_age_ms: -1 }\n")
                .find("planner.max_stamp_age_ms: must be a duration"),
            std::string::npos);
  File("s.pbtxt", Slurp(kScenario));
  EXPECT_EQ(LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\n")).planner.max_stamp_age_ns,
            300'000'000);
  EXPECT_EQ(
      LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\nplanner { max_stamp_age_ms: 0 }\n"))
          .planner.max_stamp_age_ns,
      0);
}

TEST_F(PipelineConfigFiles, CmdVelRepeatBelowThePeriod) {
  File("s.pbtxt", Slurp(kScenario));
  EXPECT_EQ(LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\n")).planner.cmd_vel_repeat_ns,
            0);
  EXPECT_EQ(LoadPipelineFile(
                File("p.pbtxt", "scenario: \"s.pbtxt\"\nplanner { cmd_vel_repeat_ms: 25 }\n"))
                .planner.cmd_vel_repeat_ns,
            25'000'000);
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { cmd_vel_repeat_ms: 50 }\n")
                .find("planner.cmd_vel_repeat_ms: must be below the period (mppi.dt = 50.000000 "
                      "ms), got 50"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { cmd_vel_repeat_ms: -1 }\n")
                .find("planner.cmd_vel_repeat_ms: must be a duration"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, MapFromTopic) {
  File("s.pbtxt", Slurp(kScenario));
  EXPECT_FALSE(LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\n")).planner.map_from_topic);
  EXPECT_TRUE(
      LoadPipelineFile(File("p.pbtxt", "scenario: \"s.pbtxt\"\nplanner { map_from_topic: true }\n"))
          .planner.map_from_topic);
}

TEST_F(PipelineConfigFiles, NegativeMaxInputAge) {
  const std::string e = ErrorOf("scenario: \"s.pbtxt\"\nplanner { max_input_age_ms: -1 }\n");
  EXPECT_NE(
      e.find(dir_ + "/p.pbtxt:2:11: planner.max_input_age_ms: must be a duration in (0, 1e9] ms"),
      std::string::npos)
      << e;
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { shard_deadline_ms: 0 }\n")
                .find("p.pbtxt:2:11: planner.shard_deadline_ms:"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nplanner { worker_timeout_ms: nan }\n")
                .find("p.pbtxt:2:11: planner.worker_timeout_ms:"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nworker { status_period_ms: -5 }\n")
                .find("p.pbtxt:2:10: worker.status_period_ms:"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nsimulator { lockstep_timeout_ms: 0 }\n")
                .find("p.pbtxt:2:13: simulator.lockstep_timeout_ms:"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, ZeroWorkerThreads) {
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nworker { threads: 0 }\n"),
            dir_ + "/p.pbtxt:2:10: worker.threads: must be in [1, 256], got 0");
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nworker { threads: 257 }\n")
                .find("p.pbtxt:2:10: worker.threads:"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, NegativeSimulatorSteps) {
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\nsimulator {\n    steps: -1\n}\n"),
            dir_ + "/p.pbtxt:3:5: simulator.steps: must be >= 0, got -1");
}

TEST_F(PipelineConfigFiles, NegativePublishRate) {
  EXPECT_NE(ErrorOf("scenario: \"s.pbtxt\"\nestimator { publish_rate_hz: -2 }\n")
                .find("p.pbtxt:2:13: estimator.publish_rate_hz: must be in [0, 1000]"),
            std::string::npos);
}

TEST_F(PipelineConfigFiles, UnknownBackend) {
  EXPECT_EQ(ErrorOf("scenario: \"s.pbtxt\"\ntransport { backend: \"cyclone\" }\n"),
            dir_ +
                "/p.pbtxt:2:13: transport.backend: must be \"fastdds\" or \"cyclonedds\", "
                "got \"cyclone\"");
}

TEST_F(PipelineConfigFiles, CycloneBackendAndConfigRelativeToTheFile) {
  File("s.pbtxt", Slurp(kScenario));
  const PipelineConfig c = LoadPipelineFile(
      File("p.pbtxt",
           "scenario: \"s.pbtxt\"\n"
           "transport { backend: \"cyclonedds\" cyclonedds_config: \"dds/c.xml\" }\n"));
  EXPECT_EQ(c.transport.backend, "cyclonedds");
  EXPECT_EQ(c.transport.cyclonedds_config, dir_ + "/dds/c.xml");
}

TEST_F(PipelineConfigFiles, MissingScenario) {
  // Absent: there is no position to give, but the file and the field.
  EXPECT_EQ(ErrorOf("transport { domain_id: 1 }\n"),
            dir_ + "/p.pbtxt: pipeline.scenario: is required (or robot: a robot file, for a real "
                   "robot)");
  EXPECT_EQ(ErrorOf("\n  scenario: \"\"\n"),
            dir_ + "/p.pbtxt:2:3: pipeline.scenario: is required (or robot: a robot file, for a "
                   "real robot)");
}

TEST_F(PipelineConfigFiles, ScenarioFileThatDoesNotExist) {
  const std::string e = ErrorOf("# first\nscenario: \"nope.pbtxt\"\n");
  EXPECT_NE(
      e.find(dir_ + "/p.pbtxt:2:1: pipeline.scenario: cannot open \"" + dir_ + "/nope.pbtxt\""),
      std::string::npos)
      << e;
  fs::create_directories(dir_ + "/adir");
  const std::string d = ErrorOf("scenario: \"adir\"\n");
  EXPECT_NE(d.find(dir_ + "/p.pbtxt:1:1: pipeline.scenario:"), std::string::npos) << d;
  EXPECT_NE(d.find("is a directory"), std::string::npos) << d;
}

TEST_F(PipelineConfigFiles, ErrorsInTheScenarioNameTheScenarioFile) {
  File("bad.pbtxt", "name: \"x\"\nmppi { samples: -3 }\n");
  const std::string path = File("p.pbtxt", "scenario: \"bad.pbtxt\"\n");
  try {
    LoadPipelineFile(path);
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(dir_ + "/bad.pbtxt:2:8: mppi.samples:"), std::string::npos)
        << e.what();
  }
}

TEST_F(PipelineConfigFiles, UnknownField) {
  const std::string e = ErrorOf("scenario: \"s.pbtxt\"\nplanner {\n  shard_dedline_ms: 5\n}\n");
  EXPECT_NE(e.find(dir_ + "/p.pbtxt:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("shard_dedline_ms"), std::string::npos) << e;
  const std::string top = ErrorOf("scenario: \"s.pbtxt\"\nworkers { threads: 2 }\n");
  EXPECT_NE(top.find(dir_ + "/p.pbtxt:2:"), std::string::npos) << top;
  EXPECT_NE(top.find("workers"), std::string::npos) << top;
}

TEST_F(PipelineConfigFiles, SyntaxErrorHasAPosition) {
  const std::string e = ErrorOf("scenario: \"s.pbtxt\"\nworker { threads 2 }\n");
  EXPECT_NE(e.find(dir_ + "/p.pbtxt:2:"), std::string::npos) << e;
}

TEST(PipelineConfig, PipelineFileThatDoesNotExist) {
  try {
    LoadPipelineFile("/nonexistent/p.pbtxt");
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p.pbtxt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigmaplan
