#include "services/nodes/node.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

namespace sigmaplan::nodes {

std::atomic<bool> g_stop{false};

namespace {
void OnSignal(int) { g_stop.store(true); }
}  // namespace

void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

namespace {
/// The most of an event's detail a log line shows.
constexpr std::size_t kMaxLogDetail = 1024;

/// `text` as one log line shows it: a control byte (a newline would start a
/// forged line, an escape sequence would drive the terminal) as \xHH, and
/// at most kMaxLogDetail bytes of it. Details carry what peers sent (frame
/// ids, worker ids).
std::string Printable(const std::string& text) {
  std::string out;
  const std::size_t n = std::min(text.size(), kMaxLogDetail);
  out.reserve(n + 32);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += text[i];
    }
  }
  if (text.size() > n) out += "... (" + std::to_string(text.size()) + " bytes in all)";
  return out;
}
}  // namespace

void Log(const std::string& role, const std::string& event, const std::string& detail) {
  const std::int64_t ns = WallNs();
  const std::time_t sec = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&sec, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%H:%M:%S", &tm);
  char line[64];
  std::snprintf(line, sizeof line, "%s.%03dZ", when, static_cast<int>((ns / 1'000'000) % 1000));
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << line << ' ' << role << ' ' << event << (detail.empty() ? "" : " ")
            << Printable(detail) << std::endl;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size(), std::max<size_t>(rank, 1)) - 1];
}

std::uint64_t Counters::Add(const std::string& name, std::uint64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_[name] += n;
}

void CountRejection(const std::string& role, Counters* counters, const std::string& counter,
                    const std::string& what) {
  const std::uint64_t count = counters->Add(counter);
  if (!IsPowerOfTen(count)) return;
  Log(role, "rejected",
      counter + ": " + what + (count > 1 ? " (" + std::to_string(count) + " so far)" : ""));
}

namespace {
/// Why a QoS event matters, for its log line.
const char* QosEventHint(transport::QosEvent::Kind kind) {
  using Kind = transport::QosEvent::Kind;
  switch (kind) {
    case Kind::kOfferedIncompatibleQos:
      return "a reader on the domain asks for more than this writer offers; it gets nothing "
             "(docs/ROS2.md, QoS)";
    case Kind::kRequestedIncompatibleQos:
      return "a writer on the domain offers less than this reader asks for; nothing of it is "
             "received (docs/ROS2.md, QoS)";
    case Kind::kLivelinessLost:
      return "this writer did not assert its liveliness in time";
    case Kind::kLivelinessChanged:
      return "a writer matched with this reader is no longer alive";
    case Kind::kOfferedDeadlineMissed:
    case Kind::kRequestedDeadlineMissed:
      return "a deadline was missed";
  }
  return "";
}
}  // namespace

transport::QosEventCallback QosEventCounter(const std::string& role, Counters* counters) {
  return [role, counters](const transport::QosEvent& e) {
    const std::string name = std::string("qos_") + transport::QosEventName(e.kind);
    const std::uint64_t count = counters->Add(name + ":" + e.topic);
    // Each incompatible peer is one event: the first ten are logged, then
    // every power of ten (a peer that keeps rejoining cannot flood the log).
    if (count > 10 && !IsPowerOfTen(count)) return;
    Log(role, name,
        e.topic + (e.policy.empty() ? std::string() : " policy=" + e.policy) +
            " total=" + std::to_string(e.total) + ": " + QosEventHint(e.kind));
  };
}

void WriterWatch::Check(const std::string& role, Counters* counters) {
  const int writers = reader_->matched();
  if (writers > expected_ && writers != reported_) {
    counters->Add("duplicate_writers:" + topic_);
    Log(role, "duplicate_writers",
        std::to_string(writers) + " writers of " + topic_ + " on the domain, expected " +
            std::to_string(expected_) +
            ": a second planner or simulator, another node, or another deployment on this "
            "domain");
    reported_ = writers;
  } else if (writers <= expected_ && reported_ > 0) {
    Log(role, "duplicate_writers", topic_ + " has " + std::to_string(writers) + " writers again");
    reported_ = 0;
  }
}

transport::ErrorCallback MalformedCounter(const std::string& role, Counters* counters,
                                          const std::string& topic) {
  return [role, counters, topic](const std::string& what) {
    counters->Add("rejected_malformed:" + topic);
    CountRejection(role, counters, "rejected_malformed", what);
  };
}

std::uint64_t Counters::Get(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = counts_.find(name);
  return it == counts_.end() ? 0 : it->second;
}

std::vector<msgs::Counter> Counters::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<msgs::Counter> out;
  for (const auto& [name, count] : counts_) out.push_back({name, count});
  return out;
}

NodeArgs ParseNodeArgs(int argc, char** argv, const std::string& role,
                       const std::string& description, const std::vector<tools::FlagSpec>& extra,
                       const std::string& example_args) {
  const std::string program = "sigmaplan-" + role;
  tools::FlagParser parser(
      program, description,
      {program + " --config deploy/config/pipeline_case1.pbtxt" + example_args});
  parser.Add({"config", "FILE",
              "pipeline configuration (text-format protobuf, idl/config/pipeline.proto)", "",
              true});
  parser.Add({"domain", "ID", "DDS domain id, overrides transport.domain_id", "", false});
  parser.Add({"backend", "NAME",
              "DDS implementation: fastdds or cyclonedds; overrides " + std::string(kBackendEnv) +
                  " and transport.backend",
              "", false});
  for (const tools::FlagSpec& flag : extra) parser.Add(flag);
  try {
    const tools::ParsedFlags flags = parser.Parse(argc, argv);
    if (flags.help()) {
      std::cout << parser.Usage();
      std::exit(0);
    }
    NodeArgs args;
    args.config = LoadPipelineFile(flags.Get("config"));
    if (role == "sim" && !args.config.simulated) {
      throw std::runtime_error(
          args.config.source +
          " names a robot file, not a scenario: there is no world to simulate");
    }
    if (flags.Has("domain")) {
      args.config.transport.domain_id =
          static_cast<int>(tools::ParseInt(flags.Get("domain"), "--domain", 0, 232));
    }
    const char* env_backend = std::getenv(kBackendEnv);
    std::string backend = args.config.transport.backend;
    std::string backend_source = "transport.backend";
    if (flags.Has("backend")) {
      backend = flags.Get("backend");
      backend_source = "--backend";
    } else if (env_backend != nullptr && *env_backend != '\0') {
      backend = env_backend;
      backend_source = kBackendEnv;
    }
    if (!transport::IsKnownBackend(backend)) {
      throw std::runtime_error(backend_source + ": unknown DDS backend '" + backend +
                               "' (fastdds or cyclonedds)");
    }
    args.config.transport.backend = backend;
    args.flags = flags;
    return args;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << " (see --help)" << std::endl;
    std::exit(tools::kExitUsage);
  }
}

int RunRole(const std::string& role, const std::function<int()>& body) {
  InstallSignalHandlers();
  try {
    return body();
  } catch (const std::exception& e) {
    Log(role, "fatal", e.what());
    return 1;
  }
}

std::string SecurityKeystore(const PipelineConfig& config) {
  const char* enable = std::getenv("ROS_SECURITY_ENABLE");
  const char* keystore = std::getenv("ROS_SECURITY_KEYSTORE");
  if (enable != nullptr && std::string(enable) == "true" && keystore != nullptr && *keystore != 0) {
    return std::filesystem::absolute(keystore).string();
  }
  return config.security_keystore;
}

namespace {

/// What a role is called in enclave and node names: "simulator" for "sim",
/// "worker_<id>" for "predictor_<id>", else the role.
std::string RoleName(const std::string& role) {
  if (role == "sim") return "simulator";
  const std::string predictor = "predictor_";
  if (role.rfind(predictor, 0) == 0) return "worker_" + role.substr(predictor.size());
  return role;
}

}  // namespace

std::string EnclaveName(const std::string& role) { return "/sigmaplan/" + RoleName(role); }

std::string RosNodeName(const std::string& prefix, const std::string& role) {
  std::string name = prefix + RoleName(role);
  for (char& c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0) c = '_';
  }
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0])) != 0) name = "_" + name;
  return name.substr(0, msgs::kMaxNodeNameLength);
}

std::unique_ptr<transport::Participant> MakeParticipant(const PipelineConfig& config,
                                                        const std::string& role,
                                                        Counters* counters) {
  transport::ParticipantOptions options = config.transport;
  options.name = "sigmaplan_" + role;
  options.on_qos_event = QosEventCounter(role, counters);
  const std::string keystore = SecurityKeystore(config);
  if (!keystore.empty()) {
    options.enclave_name = EnclaveName(role);
    options.security_enclave = keystore + "/enclaves" + options.enclave_name;
  }
  auto participant = transport::CreateParticipant(options);
  std::string node = " ros_node=off";
  if (config.ros_graph) {
    const std::string name = RosNodeName(config.node_prefix, role);
    participant->AnnounceRosNode(name);
    node = " ros_node=" + transport::ResolveRosName(participant->ros_namespace(), name);
  }
  Log(role, "participant",
      "backend=" + options.backend + " domain=" + std::to_string(options.domain_id) + node +
          (keystore.empty() ? std::string(" security=off")
                            : " security=on enclave=" + options.security_enclave));
  return participant;
}

Eigen::Vector3d ExtrapolatedPose(const msgs::Odometry& odom, double seconds) {
  const double c = std::cos(odom.pose.yaw), s = std::sin(odom.pose.yaw);
  const Eigen::Vector3d& v = odom.twist.linear;
  return {odom.pose.x + seconds * (c * v.x() - s * v.y()),
          odom.pose.y + seconds * (s * v.x() + c * v.y()),
          odom.pose.yaw + seconds * odom.twist.angular.z()};
}

}  // namespace sigmaplan::nodes
