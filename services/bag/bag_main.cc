// sigmaplan-bag: reads rosbag2 bags (ROS 2 Humble's sqlite3 format):
//   info BAG                 what `ros2 bag info` shows
//   print BAG                one line per message, decoded
//   export BAG DIR           one CSV per topic
//   play BAG                 re-publishes into a DDS domain with the recorded timing
#include <algorithm>
#include <any>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/bag/bag.h"
#include "services/bag/codec.h"
#include "services/bag/player.h"
#include "services/bag/tool_flags.h"
#include "services/bag/topics.h"
#include "services/nodes/node.h"
#include "services/tools/cli.h"
#include "services/tools/output.h"

namespace sigmaplan::bag {
namespace {

constexpr char kProgram[] = "sigmaplan-bag";

const char kOverview[] =
    "usage: sigmaplan-bag COMMAND ARGS... [flags]\n"
    "\n"
    "Reads rosbag2 bags in ROS 2 Humble's sqlite3 format (a directory with metadata.yaml and\n"
    ".db3 files, as `ros2 bag record` and sigmaplan-record write them). metadata.yaml is checked\n"
    "against the databases first; a damaged bag gives an error naming the file.\n"
    "\n"
    "commands:\n"
    "  info BAG              files, size, duration, start and end, messages per topic\n"
    "  print BAG             one line per message: receive time, topic, the decoded message\n"
    "  export BAG DIR        one CSV per topic in DIR (the main numeric fields)\n"
    "  play BAG              re-publishes the messages into a DDS domain, with their timing\n"
    "\n"
    "`sigmaplan-bag COMMAND --help` lists a command's flags.\n"
    "\n"
    "exit status: 0 on success, 2 for bad input (flags, a bag that cannot be read, messages\n"
    "that cannot be decoded), 1 for a failure while running.\n";

/// A bag that cannot be read, or messages that cannot be decoded: bad input.
class BadBag : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<std::string> TopicFilter(const tools::ParsedFlags& flags) {
  std::vector<std::string> out;
  if (!flags.Has("topic")) return out;
  const std::string text = flags.Get("topic");
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(',', begin);
    std::string name =
        text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (name.empty()) throw tools::UsageError("--topic: an empty topic in '" + text + "'");
    if (name[0] != '/') name = "/" + name;
    out.push_back(name);
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

void AddTopicFlag(tools::FlagParser* p) {
  p->Add({"topic", "LIST", "only these topics (comma-separated)", "every topic", false});
}

std::unique_ptr<BagReader> OpenBag(const std::string& path, const tools::ParsedFlags& flags) {
  auto reader = std::make_unique<BagReader>(path);
  const std::vector<std::string> filter = TopicFilter(flags);
  if (!filter.empty()) {
    try {
      reader->SetTopicFilter(filter);
    } catch (const BagError& e) {
      throw tools::UsageError(std::string("--topic: ") + e.what());
    }
  }
  return reader;
}

// ---- info ----

std::string FileSize(std::uint64_t bytes) {
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double size = static_cast<double>(bytes);
  int unit = 0;
  while (size >= 1024 && unit < 4) {
    size /= 1024;
    ++unit;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, unit == 0 ? "%.0f %s" : "%.1f %s", size, kUnits[unit]);
  return buffer;
}

std::string TimePoint(std::int64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char date[64];
  std::strftime(date, sizeof date, "%b %e %Y %H:%M:%S", &tm);
  char fraction[16];
  std::snprintf(fraction, sizeof fraction, ".%09lld", static_cast<long long>(ns % 1'000'000'000));
  return std::string(date) + fraction + " UTC (" + FormatTime(ns) + ")";
}

int Info(const std::string& path, const tools::ParsedFlags&) {
  const BagReader reader(path);
  const BagMetadata& m = reader.metadata();
  const std::string indent(19, ' ');
  std::cout << "Files:             ";
  for (std::size_t i = 0; i < m.relative_file_paths.size(); ++i) {
    std::cout << (i == 0 ? "" : indent) << m.relative_file_paths[i] << "\n";
  }
  std::cout << "Bag size:          " << FileSize(reader.bag_size()) << "\n";
  std::cout << "Storage id:        " << m.storage_identifier << "\n";
  std::cout << "Duration:          " << FormatTime(m.duration_ns) << "s\n";
  if (m.message_count > 0) {
    std::cout << "Start:             " << TimePoint(m.starting_time_ns) << "\n";
    std::cout << "End:               " << TimePoint(m.starting_time_ns + m.duration_ns) << "\n";
  } else {
    std::cout << "Start:             -\nEnd:               -\n";
  }
  std::cout << "Messages:          " << m.message_count << "\n";
  std::cout << "Topic information: ";
  if (m.topics.empty()) std::cout << "\n";
  for (std::size_t i = 0; i < m.topics.size(); ++i) {
    const TopicCount& t = m.topics[i];
    std::cout << (i == 0 ? "" : indent) << "Topic: " << t.topic.name << " | Type: " << t.topic.type
              << " | Count: " << t.message_count
              << " | Serialization Format: " << t.topic.serialization_format << "\n";
  }
  return 0;
}

// ---- print ----

int Print(const std::string& path, const tools::ParsedFlags& flags) {
  std::uint64_t limit = 0;
  if (flags.Has("limit")) limit = tools::ParseUint64(flags.Get("limit"), "--limit");
  auto reader = OpenBag(path, flags);
  std::vector<int> types(reader->topics().size(), -1);
  for (std::size_t i = 0; i < types.size(); ++i) {
    msgs::MessageType type{};
    const TopicInfo& t = reader->topics()[i].topic;
    if (t.serialization_format == "cdr" && MessageTypeFromRosName(t.type, &type)) {
      types[i] = static_cast<int>(type);
    }
  }
  std::uint64_t printed = 0, undecodable = 0;
  BagMessage message;
  while ((limit == 0 || printed < limit) && reader->Next(&message)) {
    const TopicInfo& t = reader->topics()[message.topic].topic;
    std::cout << FormatTime(message.time_ns) << " " << t.name << " ";
    if (types[message.topic] < 0) {
      std::cout << "<" << t.type << ", " << message.data.size() << " bytes>\n";
    } else {
      const auto type = static_cast<msgs::MessageType>(types[message.topic]);
      std::any decoded;
      std::string error;
      if (DecodeMessage(type, message.data, &decoded, &error)) {
        std::cout << Describe(type, decoded) << "\n";
      } else {
        ++undecodable;
        std::cout << "<cannot decode: " << error << ">\n";
        std::cerr << kProgram << ": " << reader->directory() << ": message id " << message.row_id
                  << " on " << t.name << " at " << FormatTime(message.time_ns) << ": cannot decode "
                  << t.type << ": " << error << "\n";
      }
    }
    ++printed;
  }
  std::cout << std::flush;
  if (undecodable > 0) {
    throw BadBag(std::to_string(undecodable) + " message" + (undecodable == 1 ? "" : "s") +
                 " could not be decoded");
  }
  return 0;
}

// ---- export ----

std::string CsvFileName(const std::string& topic, std::set<std::string>* taken) {
  std::string base;
  for (const char c : topic.size() > 1 && topic[0] == '/' ? topic.substr(1) : topic) {
    base += std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' ? c : '_';
  }
  if (base.empty()) base = "topic";
  std::string name = base + ".csv";
  for (int n = 2; !taken->insert(name).second; ++n) name = base + "_" + std::to_string(n) + ".csv";
  return name;
}

int Export(const std::string& path, const std::string& dir, const tools::ParsedFlags& flags) {
  auto reader = OpenBag(path, flags);
  tools::EnsureOutputDir(dir, "DIR");
  const std::vector<std::string> filter = TopicFilter(flags);
  struct Out {
    std::string path;
    std::unique_ptr<std::ofstream> file;
    std::unique_ptr<CsvFormat> format;
    bool decoded{false};
    msgs::MessageType type{};
    std::uint64_t rows{0}, messages{0};
  };
  std::vector<Out> outs(reader->topics().size());
  std::set<std::string> taken;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    const TopicInfo& t = reader->topics()[i].topic;
    if (!filter.empty() && std::find(filter.begin(), filter.end(), t.name) == filter.end()) {
      continue;
    }
    Out& o = outs[i];
    o.decoded = t.serialization_format == "cdr" && MessageTypeFromRosName(t.type, &o.type);
    o.format = std::make_unique<CsvFormat>(o.decoded ? o.type : msgs::MessageType::kTwist);
    o.path = (std::filesystem::path(dir) / CsvFileName(t.name, &taken)).string();
    o.file = std::make_unique<std::ofstream>(o.path, std::ios::trunc);
    if (!*o.file) throw std::runtime_error(o.path + ": cannot write");
    *o.file << (o.decoded ? o.format->Header() : std::string("time_ns,bytes")) << "\n";
  }
  std::uint64_t undecodable = 0;
  BagMessage message;
  while (reader->Next(&message)) {
    Out& o = outs[message.topic];
    if (!o.file) continue;
    ++o.messages;
    std::vector<std::string> rows;
    if (!o.decoded) {
      rows = {std::to_string(message.time_ns) + "," + std::to_string(message.data.size())};
    } else if (!o.format->flattened()) {
      rows = o.format->Rows(message.time_ns, nullptr, message.data.size());
    } else {
      std::any decoded;
      std::string error;
      if (!DecodeMessage(o.type, message.data, &decoded, &error)) {
        ++undecodable;
        std::cerr << kProgram << ": " << reader->directory() << ": message id " << message.row_id
                  << " on " << reader->topics()[message.topic].topic.name << " at "
                  << FormatTime(message.time_ns) << ": cannot decode: " << error
                  << " (not exported)\n";
        continue;
      }
      rows = o.format->Rows(message.time_ns, &decoded, message.data.size());
    }
    for (const std::string& row : rows) *o.file << row << "\n";
    o.rows += rows.size();
  }
  for (std::size_t i = 0; i < outs.size(); ++i) {
    Out& o = outs[i];
    if (!o.file) continue;
    o.file->flush();
    if (!*o.file) throw std::runtime_error(o.path + ": cannot write");
    std::cout << "wrote: " << o.path << " (" << o.messages << " messages, " << o.rows << " rows"
              << (o.decoded && o.format->flattened() ? "" : ", time and size only") << ")\n";
  }
  if (undecodable > 0) {
    throw BadBag(std::to_string(undecodable) + " message" + (undecodable == 1 ? "" : "s") +
                 " could not be decoded and " + (undecodable == 1 ? "was" : "were") +
                 " not exported");
  }
  return 0;
}

// ---- play ----

int PlayBag(const std::string& path, const tools::ParsedFlags& flags) {
  PlayOptions options;
  if (flags.Has("rate")) options.rate = ParseNumber(flags.Get("rate"), "--rate", 1000.0);
  if (flags.Has("wait-matched")) {
    options.wait_matched_s = ParseSeconds(flags.Get("wait-matched"), "--wait-matched", true);
  }
  if (flags.Has("delay")) options.delay_s = ParseSeconds(flags.Get("delay"), "--delay", true);
  options.participant = TransportFromFlags(flags, "sigmaplan_play");
  auto reader = OpenBag(path, flags);
  nodes::InstallSignalHandlers();
  const PlayReport report = Play(reader.get(), options, &nodes::g_stop, std::cerr);
  std::uint64_t sent = 0, bad = 0;
  for (const PlayReport::Topic& t : report.topics) {
    std::cout << t.name << " (" << t.type << "): ";
    if (t.played) {
      std::cout << t.sent << " sent";
      if (t.undecodable > 0) std::cout << ", " << t.undecodable << " undecodable";
      if (t.refused > 0) std::cout << ", " << t.refused << " refused by the writer";
      std::cout << "; " << t.note << "\n";
    } else {
      std::cout << t.note << "\n";
    }
    sent += t.sent;
    bad += t.undecodable + t.refused;
  }
  std::cout << "played: " << sent << " messages" << (report.interrupted ? " (interrupted)" : "")
            << std::endl;
  if (bad > 0) throw BadBag(std::to_string(bad) + " messages were not sent");
  return 0;
}

// ---- commands ----

tools::FlagParser MakeParser(const std::string& command) {
  if (command == "info") {
    return tools::FlagParser(std::string(kProgram) + " info BAG",
                             "Prints what `ros2 bag info` prints: the files, the bag's size, "
                             "duration, start and end (UTC), the messages per topic.",
                             {"sigmaplan-bag info out/run1"});
  }
  if (command == "print") {
    tools::FlagParser p(std::string(kProgram) + " print BAG",
                        "Prints one line per message in time order: the receive time [s since "
                        "the epoch], the topic, a short form of the decoded message.",
                        {"sigmaplan-bag print out/run1 --topic /cmd_vel,/odom --limit 20"});
    AddTopicFlag(&p);
    p.Add({"limit", "N", "at most N messages", "all", false});
    return p;
  }
  if (command == "export") {
    tools::FlagParser p(
        std::string(kProgram) + " export BAG DIR",
        "Writes one CSV per topic into DIR (created if needed), named after the topic: time_ns "
        "(receive time) and the main numeric fields; one row per detection, belief, agent or "
        "transform for the per-agent types; time_ns and bytes for the other types.",
        {"sigmaplan-bag export out/run1 out/run1_csv"});
    AddTopicFlag(&p);
    return p;
  }
  if (command == "play") {
    tools::FlagParser p(std::string(kProgram) + " play BAG",
                        "Re-publishes the bag's messages into a DDS domain with typed writers "
                        "of the project's types, at the recorded time offsets divided by "
                        "--rate. The writer QoS is the recorded offered_qos_profiles'. Stops "
                        "at the end or on SIGINT/SIGTERM.",
                        {"sigmaplan-bag play out/run1 --backend cyclonedds --domain 42 --rate 2"});
    AddTopicFlag(&p);
    p.Add({"rate", "R", "playback speed factor, (0, 1000]", "1", false});
    p.Add({"wait-matched", "S",
           "first wait up to S seconds until every writer has a matched reader", "0", false});
    p.Add({"delay", "S", "then wait S seconds before the first message", "0", false});
    AddTransportFlags(&p);
    return p;
  }
  throw tools::UsageError("unknown command '" + command + "' (info, print, export or play)");
}

int Main(int argc, const char* const* argv) {
  if (argc < 2) throw tools::UsageError("missing command (info, print, export or play)");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    std::cout << kOverview;
    return 0;
  }
  const tools::FlagParser parser = MakeParser(command);
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << parser.Usage();
      return 0;
    }
  }
  const std::vector<std::string> names = command == "export"
                                             ? std::vector<std::string>{"BAG", "DIR"}
                                             : std::vector<std::string>{"BAG"};
  std::vector<std::string> positionals;
  for (const std::string& name : names) {
    if (positionals.size() >= args.size() || args[positionals.size()].rfind("--", 0) == 0) {
      throw tools::UsageError(command + ": missing " + name);
    }
    positionals.push_back(args[positionals.size()]);
  }
  args.erase(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(positionals.size()));
  const tools::ParsedFlags flags = parser.Parse(args);
  try {
    if (command == "info") return Info(positionals[0], flags);
    if (command == "print") return Print(positionals[0], flags);
    if (command == "export") return Export(positionals[0], positionals[1], flags);
    return PlayBag(positionals[0], flags);
  } catch (const BagError& e) {
    std::cerr << kProgram << ": error: " << tools::OneLine(e.what()) << "\n";
    return tools::kExitUsage;
  } catch (const BadBag& e) {
    std::cerr << kProgram << ": error: " << tools::OneLine(e.what()) << "\n";
    return tools::kExitUsage;
  }
}

}  // namespace
}  // namespace sigmaplan::bag

int main(int argc, char** argv) {
  return sigmaplan::tools::RunTool(sigmaplan::bag::kProgram,
                                   [&] { return sigmaplan::bag::Main(argc, argv); });
}
