// sigmaplan-record: records topics of a DDS domain into a rosbag2 bag (ROS 2
// Humble's sqlite3 format) until SIGINT/SIGTERM or --duration, then prints
// what it recorded per topic.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "services/bag/recorder.h"
#include "services/bag/tool_flags.h"
#include "services/bag/topics.h"
#include "services/nodes/node.h"
#include "services/tools/cli.h"

namespace sigmaplan::bag {
namespace {

constexpr char kProgram[] = "sigmaplan-record";

tools::FlagParser MakeParser() {
  std::string names;
  for (const TopicSpec& t : ProjectTopics()) names += (names.empty() ? "" : " ") + t.name;
  tools::FlagParser p(
      kProgram,
      "Records topics of a DDS domain into a rosbag2 bag in ROS 2 Humble's format (a directory\n"
      "with NAME_0.db3 and metadata.yaml; `ros2 bag info` and `sigmaplan-bag` read it). Each\n"
      "sample is stored with its receive time, serialised as the project's writers send it.\n"
      "Stops on SIGINT/SIGTERM or after --duration. The project's topics: " +
          names,
      {"sigmaplan-record --config deploy/config/pipeline_case1.pbtxt --all --duration 10 "
       "--output out/run1",
       "sigmaplan-record --backend cyclonedds --domain 42 --topics /cmd_vel,/odom,"
       "/my/twist:geometry_msgs/msg/Twist"});
  p.Add({"topics", "LIST",
         "comma-separated topics: the project's by name, others as NAME:pkg/msg/Type", "", false});
  p.Add({"all", "", "record every topic of the project (the list above)", "", false});
  p.Add({"output", "DIR", "the bag directory to create (must not exist)",
         "rosbag2_YYYY_MM_DD-HH_MM_SS", false});
  p.Add({"duration", "S", "stop after S seconds", "until SIGINT/SIGTERM", false});
  p.Add({"best-effort", "LIST",
         "read these topics best effort (for writers that are, e.g. a driver's SensorDataQoS "
         "odometry)",
         "every reader reliable", false});
  AddTransportFlags(&p);
  return p;
}

std::string Rate(const TopicReport& r) {
  if (r.recorded < 2 || r.last_ns <= r.first_ns) return "-";
  char buffer[32];
  std::snprintf(
      buffer, sizeof buffer, "%.2f",
      static_cast<double>(r.recorded - 1) * 1e9 / static_cast<double>(r.last_ns - r.first_ns));
  return buffer;
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

int Main(int argc, const char* const* argv) {
  const tools::FlagParser parser = MakeParser();
  const tools::ParsedFlags flags = parser.Parse(argc, argv);
  if (flags.help()) {
    std::cout << parser.Usage();
    return 0;
  }
  if (flags.Has("all") == flags.Has("topics")) {
    throw tools::UsageError("give --topics LIST or --all (one of them)");
  }
  RecorderOptions options;
  options.topics =
      flags.Has("all") ? ProjectTopics() : ParseTopicList(flags.Get("topics"), "--topics");
  if (flags.Has("best-effort")) {
    const std::string list = flags.Get("best-effort");
    for (std::size_t begin = 0; begin <= list.size();) {
      const std::size_t end = std::min(list.find(',', begin), list.size());
      const std::string name = NormaliseTopicName(list.substr(begin, end - begin), "--best-effort");
      bool found = false;
      for (TopicSpec& t : options.topics) {
        if (t.name != name) continue;
        t.qos.reliability = transport::Reliability::kBestEffort;
        found = true;
      }
      if (!found) throw tools::UsageError("--best-effort: " + name + " is not recorded");
      begin = end + 1;
    }
  }
  double duration_s = 0;
  if (flags.Has("duration")) duration_s = ParseSeconds(flags.Get("duration"), "--duration");
  options.participant = TransportFromFlags(flags, "sigmaplan_record");
  options.output = flags.Get("output", DefaultBagName());

  nodes::InstallSignalHandlers();
  std::unique_ptr<Recorder> made;
  try {
    made = std::make_unique<Recorder>(options);
  } catch (const BagError& e) {
    throw tools::UsageError(std::string("--output: ") + e.what());
  }
  Recorder& recorder = *made;
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", duration_s);
  std::cerr << kProgram << ": recording " << options.topics.size() << " topic"
            << (options.topics.size() == 1 ? "" : "s") << " into " << options.output << " ("
            << options.participant.backend << ", domain " << options.participant.domain_id
            << "); stop with Ctrl-C"
            << (duration_s > 0 ? std::string(" or after ") + limit + " s" : "") << std::endl;
  const auto start = std::chrono::steady_clock::now();
  while (!nodes::g_stop.load() && recorder.error().empty()) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (duration_s > 0 && elapsed >= duration_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string failure;
  try {
    recorder.Stop();
  } catch (const BagError& e) {
    failure = e.what();
  }
  std::uint64_t total = 0, refused = 0, dropped = 0;
  const std::vector<TopicReport> report = recorder.Report();
  std::size_t name_width = 6, type_width = 5;
  for (const TopicReport& r : report) {
    name_width = std::max(name_width, r.name.size() + 2);
    type_width = std::max(type_width, r.type.size() + 2);
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3f", elapsed);
  std::cout << "bag:      " << options.output << "\n";
  std::cout << "recorded: " << seconds << " s\n";
  std::cout << Pad("topic", name_width) << Pad("type", type_width)
            << "messages  rate_hz  refused  dropped\n";
  for (const TopicReport& r : report) {
    char line[96];
    std::snprintf(line, sizeof line, "%8llu  %7s  %7llu  %7llu",
                  static_cast<unsigned long long>(r.recorded), Rate(r).c_str(),
                  static_cast<unsigned long long>(r.refused),
                  static_cast<unsigned long long>(r.dropped));
    std::cout << Pad(r.name, name_width) << Pad(r.type, type_width) << line << "\n";
    total += r.recorded;
    refused += r.refused;
    dropped += r.dropped;
  }
  std::cout << "total:    " << total << " messages";
  if (refused > 0) std::cout << ", " << refused << " refused (malformed)";
  if (dropped > 0) std::cout << ", " << dropped << " dropped (the writer was behind)";
  std::cout << std::endl;
  if (!failure.empty()) {
    std::cerr << kProgram << ": error: " << tools::OneLine(failure) << "\n";
    return tools::kExitFailure;
  }
  return 0;
}

}  // namespace
}  // namespace sigmaplan::bag

int main(int argc, char** argv) {
  return sigmaplan::tools::RunTool(sigmaplan::bag::kProgram,
                                   [&] { return sigmaplan::bag::Main(argc, argv); });
}
