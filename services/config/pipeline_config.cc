#include "services/config/pipeline_config.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "idl/config/pipeline.pb.h"
#include "idl/config/scenario.pb.h"
#include "services/config/map_file.h"
#include "services/config/text_format_errors.h"

namespace sigmaplan {
namespace {

namespace pb = google::protobuf;

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read " + what);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string Dir(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string Resolve(const std::string& base_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  return Dir(base_file) + "/" + path;
}

/// Range checks of one sub-message, reporting "file:line:col: path.field: what".
class Checker {
 public:
  Checker(const std::string& source, const pb::Message& message,
          const pb::TextFormat::ParseInfoTree* tree, std::string path)
      : source_(source), message_(message), tree_(tree), path_(std::move(path)) {}

  [[noreturn]] void Fail(const char* field, const std::string& what) const {
    const pb::FieldDescriptor* f = message_.GetDescriptor()->FindFieldByName(field);
    pb::TextFormat::ParseLocation loc;  // line -1: not in the file
    if (tree_ != nullptr && f != nullptr) loc = tree_->GetLocation(f, -1);
    throw ConfigError(Position(source_, loc.line, loc.line >= 0 ? loc.column : -1) + ": " + path_ +
                      "." + field + ": " + what);
  }

  /// Milliseconds > 0 to nanoseconds.
  std::int64_t PositiveMs(const char* field, double ms) const {
    if (!std::isfinite(ms) || !(ms > 0.0) || ms > 1e9) {
      Fail(field, "must be a duration in (0, 1e9] ms, got " + std::to_string(ms));
    }
    return static_cast<std::int64_t>(std::llround(ms * 1e6));
  }

  /// Milliseconds >= 0 to nanoseconds.
  std::int64_t NonNegativeMs(const char* field, double ms) const {
    if (!std::isfinite(ms) || !(ms >= 0.0) || ms > 1e9) {
      Fail(field, "must be a duration in [0, 1e9] ms, got " + std::to_string(ms));
    }
    return static_cast<std::int64_t>(std::llround(ms * 1e6));
  }

  /// A count in [1, 1e6].
  int Count(const char* field, std::int32_t n) const {
    if (n < 1 || n > 1'000'000) Fail(field, "must be in [1, 1000000], got " + std::to_string(n));
    return n;
  }

 private:
  const std::string& source_;
  const pb::Message& message_;
  const pb::TextFormat::ParseInfoTree* tree_;
  std::string path_;
};

/// FNV-1a, 64 bit.
std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// Hash of everything in the scenario that changes a rollout cost: the
/// deterministic serialisation of the parsed file without the thread count
/// (comments and formatting do not count).
std::uint64_t ScenarioHash(const std::string& path) {
  config::Scenario s;
  pb::TextFormat::Parser parser;
  parser.AllowPartialMessage(true);
  if (!parser.ParseFromString(ReadFile(path, "the scenario"), &s)) {
    throw ConfigError(path + ": cannot parse the scenario");
  }
  s.mutable_mppi()->clear_threads();
  std::string bytes;
  pb::io::StringOutputStream stream(&bytes);
  {
    pb::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    s.SerializeToCodedStream(&coded);
  }
  if (s.world().has_map()) {  // the map's cells, not its file name
    std::filesystem::path map = s.world().map();
    if (map.is_relative()) map = std::filesystem::path(path).parent_path() / map;
    const OccupancyGrid grid = LoadMapFile(map.string());
    bytes.append(reinterpret_cast<const char*>(grid.cells.data()), grid.cells.size());
    for (const double v : {grid.resolution, grid.origin.x(), grid.origin.y()}) {
      bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    bytes += std::to_string(grid.width) + "x" + std::to_string(grid.height);
  }
  return Fnv1a(bytes);
}

}  // namespace

PipelineConfig LoadPipelineFile(const std::string& path) {
  const std::string text = ReadFile(path, "the pipeline configuration");
  config::Pipeline p;
  pb::TextFormat::Parser parser;
  TextFormatErrors errors(&text, path);
  parser.RecordErrorsTo(&errors);
  pb::TextFormat::ParseInfoTree tree;
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &p)) throw ConfigError(errors.Joined());

  auto nested = [&](const char* field) {
    return tree.GetTreeForNested(p.GetDescriptor()->FindFieldByName(field), -1);
  };
  const Checker top(path, p, &tree, "pipeline");
  PipelineConfig c;
  c.source = path;
  // A simulation (scenario) or a real robot (robot file), not both.
  if (p.has_scenario() && p.has_robot()) {
    top.Fail("robot",
             "and scenario are both set: a pipeline runs a simulated world (scenario) "
             "or a real robot (robot), not both");
  }
  c.simulated = !p.has_robot();
  const char* field = c.simulated ? "scenario" : "robot";
  const std::string& file = c.simulated ? p.scenario() : p.robot();
  if (file.empty()) {
    top.Fail(field,
             c.simulated ? "is required (or robot: a robot file, for a real robot)" : "is empty");
  }
  const std::string scenario_path = Resolve(path, file);
  {
    // Point at the pipeline file's "scenario:" line, not just the missing path.
    std::error_code ec;
    if (std::filesystem::is_directory(scenario_path, ec)) {
      top.Fail(field, "\"" + scenario_path + "\" is a directory");
    }
    errno = 0;
    std::ifstream probe(scenario_path, std::ios::binary);
    if (!probe) {
      const int err = errno;
      top.Fail(field, "cannot open \"" + scenario_path + "\"" +
                          (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
    }
  }
  c.scenario = c.simulated ? LoadScenarioFile(scenario_path) : LoadRobotFile(scenario_path);
  c.params_hash = ScenarioHash(scenario_path);

  const Checker transport(path, p.transport(), nested("transport"), "transport");
  c.transport.backend =
      p.transport().has_backend() ? p.transport().backend() : transport::kDefaultBackend;
  if (!transport::IsKnownBackend(c.transport.backend)) {
    transport.Fail("backend",
                   "must be \"fastdds\" or \"cyclonedds\", got \"" + c.transport.backend + "\"");
  }
  c.transport.domain_id = p.transport().domain_id();
  if (c.transport.domain_id < 0 || c.transport.domain_id > 232) {
    transport.Fail("domain_id",
                   "must be in [0, 232], got " + std::to_string(c.transport.domain_id));
  }
  if (p.transport().has_profiles_file()) {
    c.transport.profiles_file = Resolve(path, p.transport().profiles_file());
  }
  c.transport.participant_profile = p.transport().participant_profile();
  if (p.transport().has_cyclonedds_config()) {
    c.transport.cyclonedds_config = Resolve(path, p.transport().cyclonedds_config());
  }
  if (p.transport().has_security_keystore()) {
    if (p.transport().security_keystore().empty()) {
      transport.Fail("security_keystore", "is empty (leave it out for no security)");
    }
    c.security_keystore =
        std::filesystem::absolute(Resolve(path, p.transport().security_keystore())).string();
    std::error_code ec;
    if (!std::filesystem::is_directory(c.security_keystore + "/enclaves", ec)) {
      transport.Fail("security_keystore", "\"" + c.security_keystore +
                                              "\" is not a keystore (no enclaves/ in it; make "
                                              "one with deploy/security/make_keystore.sh)");
    }
  }

  if (p.transport().has_ros_graph()) c.ros_graph = p.transport().ros_graph();
  if (p.transport().has_node_prefix()) {
    c.node_prefix = p.transport().node_prefix();
    const auto bad = std::find_if_not(c.node_prefix.begin(), c.node_prefix.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_';
    });
    if (bad != c.node_prefix.end() ||
        (!c.node_prefix.empty() && std::isdigit(static_cast<unsigned char>(c.node_prefix[0])))) {
      transport.Fail("node_prefix", "\"" + c.node_prefix +
                                        "\" is not the start of a ROS 2 node name (letters, "
                                        "digits and '_', not starting with a digit)");
    }
    if (c.node_prefix.size() > 200) transport.Fail("node_prefix", "is longer than 200 characters");
  }
  if (p.transport().has_ros_namespace()) {
    c.transport.ros_namespace = p.transport().ros_namespace();
    if (!transport::IsRosNamespace(c.transport.ros_namespace)) {
      transport.Fail("ros_namespace", "\"" + c.transport.ros_namespace +
                                          "\" is not a ROS 2 namespace (\"/\", or \"/robot1\", "
                                          "\"/a/b\": letters, digits and '_', no token starting "
                                          "with a digit, no trailing '/')");
    }
    if (c.transport.ros_namespace.size() > 200) {
      transport.Fail("ros_namespace", "is longer than 200 characters");
    }
  }

  const Checker estimator(path, p.estimator(), nested("estimator"), "estimator");
  c.estimator.publish_rate_hz = p.estimator().publish_rate_hz();
  if (!std::isfinite(c.estimator.publish_rate_hz) || c.estimator.publish_rate_hz < 0.0 ||
      c.estimator.publish_rate_hz > 1000.0) {
    estimator.Fail("publish_rate_hz",
                   "must be in [0, 1000], got " + std::to_string(c.estimator.publish_rate_hz));
  }
  if (p.estimator().has_frame_id()) c.estimator.frame_id = p.estimator().frame_id();
  c.estimator.detections_best_effort = p.estimator().detections_best_effort();
  if (p.estimator().has_max_future_stamp_ms()) {
    c.estimator.max_future_stamp_ns =
        estimator.NonNegativeMs("max_future_stamp_ms", p.estimator().max_future_stamp_ms());
  }
  if (p.estimator().has_stamp_resync_after()) {
    c.estimator.stamp_resync_after =
        estimator.Count("stamp_resync_after", p.estimator().stamp_resync_after());
  }

  const Checker planner(path, p.planner(), nested("planner"), "planner");
  const config::Planner& pl = p.planner();
  if (pl.has_max_input_age_ms()) {
    c.planner.max_input_age_ns = planner.PositiveMs("max_input_age_ms", pl.max_input_age_ms());
  }
  if (pl.has_worker_timeout_ms()) {
    c.planner.worker_timeout_ns = planner.PositiveMs("worker_timeout_ms", pl.worker_timeout_ms());
  }
  if (pl.has_shard_deadline_ms()) {
    c.planner.shard_deadline_ns = planner.PositiveMs("shard_deadline_ms", pl.shard_deadline_ms());
  }
  if (pl.has_evaluate_locally()) c.planner.evaluate_locally = pl.evaluate_locally();
  if (pl.has_goal_from_scenario()) c.planner.goal_from_scenario = pl.goal_from_scenario();
  if (c.planner.goal_from_scenario && !c.simulated) {
    planner.Fail("goal_from_scenario",
                 "needs a scenario: a robot file has no goal (send one on "
                 "goal_pose or plan)");
  }
  if (pl.has_max_future_stamp_ms()) {
    c.planner.max_future_stamp_ns =
        planner.NonNegativeMs("max_future_stamp_ms", pl.max_future_stamp_ms());
  }
  if (pl.has_stamp_resync_after()) {
    c.planner.stamp_resync_after = planner.Count("stamp_resync_after", pl.stamp_resync_after());
  }
  if (pl.has_frame_id()) c.planner.frame_id = pl.frame_id();
  if (pl.has_map_from_topic()) c.planner.map_from_topic = pl.map_from_topic();
  if (pl.has_transform_tolerance_ms()) {
    c.planner.transform_tolerance_ns =
        planner.NonNegativeMs("transform_tolerance_ms", pl.transform_tolerance_ms());
  }
  if (pl.has_verify_samples()) {
    c.planner.verify_samples = pl.verify_samples();
    if (c.planner.verify_samples < 0 || c.planner.verify_samples > kMaxSamples) {
      planner.Fail("verify_samples", "must be in [0, " + std::to_string(kMaxSamples) + "], got " +
                                         std::to_string(c.planner.verify_samples));
    }
  }
  if (pl.has_worker_backoff_ms()) {
    c.planner.worker_backoff_ns =
        planner.NonNegativeMs("worker_backoff_ms", pl.worker_backoff_ms());
  }
  if (pl.has_verify_seed()) c.planner.verify_seed = pl.verify_seed();
  if (pl.has_max_stamp_age_ms()) {
    c.planner.max_stamp_age_ns = planner.NonNegativeMs("max_stamp_age_ms", pl.max_stamp_age_ms());
  }
  if (pl.has_cmd_vel_repeat_ms()) {
    c.planner.cmd_vel_repeat_ns =
        planner.NonNegativeMs("cmd_vel_repeat_ms", pl.cmd_vel_repeat_ms());
    if (c.planner.cmd_vel_repeat_ns >= c.scenario.planner.mppi.dt * 1e9) {
      planner.Fail("cmd_vel_repeat_ms", "must be below the period (mppi.dt = " +
                                            std::to_string(c.scenario.planner.mppi.dt * 1e3) +
                                            " ms), got " + std::to_string(pl.cmd_vel_repeat_ms()));
    }
  }

  const Checker worker(path, p.worker(), nested("worker"), "worker");
  if (p.worker().has_threads()) {
    c.worker.threads = p.worker().threads();
    if (c.worker.threads < 1 || c.worker.threads > 256) {
      worker.Fail("threads", "must be in [1, 256], got " + std::to_string(c.worker.threads));
    }
  }
  if (p.worker().has_status_period_ms()) {
    c.worker.status_period_ns =
        worker.PositiveMs("status_period_ms", p.worker().status_period_ms());
  }

  const Checker sim(path, p.simulator(), nested("simulator"), "simulator");
  const config::Simulator& s = p.simulator();
  c.simulator.lockstep = s.lockstep();
  if (s.has_lockstep_timeout_ms()) {
    c.simulator.lockstep_timeout_ns =
        sim.PositiveMs("lockstep_timeout_ms", s.lockstep_timeout_ms());
  }
  if (s.has_seed()) c.simulator.seed = s.seed();
  c.simulator.steps = s.steps();
  if (c.simulator.steps < 0) {
    sim.Fail("steps", "must be >= 0, got " + std::to_string(c.simulator.steps));
  }
  if (s.has_frame_id()) c.simulator.frame_id = s.frame_id();
  if (s.has_odom_frame()) c.simulator.odom_frame = s.odom_frame();
  for (const auto& [name, frame] :
       {std::pair<const char*, const std::string&>{"frame_id", c.simulator.frame_id},
        {"odom_frame", c.simulator.odom_frame}}) {
    if (frame.empty() || frame == "base_link") {
      sim.Fail(name, "must name a frame other than base_link, got \"" + frame + "\"");
    }
  }
  if (s.has_odom_offset()) {
    const auto& o = s.odom_offset();
    c.simulator.odom_offset = {o.x(), o.y(), o.theta()};
    if (!c.simulator.odom_offset.allFinite() ||
        c.simulator.odom_offset.head<2>().cwiseAbs().maxCoeff() > 1e6) {
      sim.Fail("odom_offset", "must be finite and within 1e6 m");
    }
    if (c.simulator.odom_frame == c.simulator.frame_id && !c.simulator.odom_offset.isZero()) {
      sim.Fail("odom_offset", "needs an odom_frame other than frame_id");
    }
  }
  return c;
}

}  // namespace sigmaplan
