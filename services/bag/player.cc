#include "services/bag/player.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "services/bag/codec.h"
#include "services/bag/topics.h"

namespace sigmaplan::bag {
namespace {

using SteadyClock = std::chrono::steady_clock;

template <class T>
class TypedWriter final : public AnyWriter {
 public:
  TypedWriter(transport::Participant* participant, const std::string& topic,
              const transport::Qos& qos)
      : writer_(participant->CreateWriter<T>(topic, qos)) {}
  bool Write(const std::any& message) override {
    const T* m = std::any_cast<T>(&message);
    return m != nullptr && writer_->Write(*m);
  }
  int matched() const override { return writer_->matched(); }

 private:
  std::unique_ptr<transport::Writer<T>> writer_;
};

/// Sleeps until `until`, in short steps so that `stop` is seen; false if stopped.
bool SleepUntil(SteadyClock::time_point until, const std::atomic<bool>* stop) {
  while (SteadyClock::now() < until) {
    if (stop != nullptr && stop->load()) return false;
    std::this_thread::sleep_until(
        std::min(until, SteadyClock::now() + std::chrono::milliseconds(50)));
  }
  return stop == nullptr || !stop->load();
}

}  // namespace

std::unique_ptr<AnyWriter> MakeAnyWriter(transport::Participant* participant,
                                         msgs::MessageType type, const std::string& wire_topic,
                                         const transport::Qos& qos) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return std::make_unique<TypedWriter<msgs::domain>>(participant, wire_topic, qos);
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

transport::Qos PlaybackQos(const TopicInfo& topic, std::string* note) {
  transport::Qos fallback = transport::kRos2Default;
  for (const TopicSpec& spec : ProjectTopics()) {
    if (spec.name == topic.name) fallback = spec.qos;
  }
  std::vector<QosProfile> profiles;
  try {
    profiles = ParseOfferedQosProfiles(topic.offered_qos_profiles);
  } catch (const BagError& e) {
    *note = std::string("offered_qos_profiles not read (") + e.what() + ")";
    return fallback;
  }
  if (profiles.empty()) {
    *note = "no offered_qos_profiles";
    return fallback;
  }
  const QosProfile& p = profiles.front();
  transport::Qos qos = fallback;
  if (p.reliability == kRmwReliable || p.reliability == kRmwBestEffort) {
    qos.reliability = p.reliability == kRmwReliable ? transport::Reliability::kReliable
                                                    : transport::Reliability::kBestEffort;
  }
  if (p.durability == kRmwTransientLocal || p.durability == kRmwVolatile) {
    qos.durability = p.durability == kRmwTransientLocal ? transport::Durability::kTransientLocal
                                                        : transport::Durability::kVolatile;
  }
  // Recorded publishers' profiles carry depth 0 (the graph does not tell
  // it): then rosbag2's default depth.
  qos.depth = p.depth > 0 && p.depth <= 100'000 ? p.depth : 10;
  return qos;
}

PlayReport Play(BagReader* reader, const PlayOptions& options, const std::atomic<bool>* stop,
                std::ostream& log) {
  PlayReport report;
  const auto& topics = reader->topics();
  std::unique_ptr<transport::Participant> participant =
      transport::CreateParticipant(options.participant);
  participant->AnnounceRosNode("sigmaplan_player");
  std::vector<std::unique_ptr<AnyWriter>> writers(topics.size());
  std::vector<msgs::MessageType> types(topics.size(), msgs::MessageType::kTwist);
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const TopicInfo& t = topics[i].topic;
    PlayReport::Topic entry;
    entry.name = t.name;
    entry.type = t.type;
    if (!MessageTypeFromRosName(t.type, &types[i])) {
      entry.note = "not played: " + t.type + " is none of the project's types";
    } else if (t.serialization_format != "cdr") {
      entry.note = "not played: serialization format " + t.serialization_format;
    } else {
      std::string note;
      const transport::Qos qos = PlaybackQos(t, &note);
      writers[i] = MakeAnyWriter(participant.get(), types[i], transport::RosTopic(t.name), qos);
      entry.played = true;
      entry.note =
          std::string(qos.reliability == transport::Reliability::kReliable ? "reliable"
                                                                           : "best effort") +
          (qos.durability == transport::Durability::kTransientLocal ? ", transient local"
                                                                    : ", volatile") +
          ", keep last " + std::to_string(qos.depth) + (note.empty() ? "" : " (" + note + ")");
    }
    report.topics.push_back(entry);
  }
  if (options.wait_matched_s > 0) {
    const auto give_up =
        SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                 std::chrono::duration<double>(options.wait_matched_s));
    while (SteadyClock::now() < give_up && (stop == nullptr || !stop->load())) {
      bool all = true;
      for (const auto& w : writers) all = all && (w == nullptr || w->matched() > 0);
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (std::size_t i = 0; i < writers.size(); ++i) {
      if (writers[i] != nullptr && writers[i]->matched() == 0) {
        ++report.unmatched_writers;
        log << "play: " << topics[i].topic.name << ": no reader matched within "
            << options.wait_matched_s << " s\n";
      }
    }
  }
  const auto delay = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options.delay_s));
  if (!SleepUntil(SteadyClock::now() + delay, stop)) {
    report.interrupted = true;
    return report;
  }

  const SteadyClock::time_point start = SteadyClock::now();
  bool first = true;
  std::int64_t first_ns = 0;
  BagMessage message;
  while (reader->Next(&message)) {
    if (first) {
      first_ns = message.time_ns;
      first = false;
    }
    PlayReport::Topic& entry = report.topics[message.topic];
    AnyWriter* writer = writers[message.topic].get();
    if (writer == nullptr) continue;
    std::any decoded;
    std::string error;
    if (!DecodeMessage(types[message.topic], message.data, &decoded, &error)) {
      if (++entry.undecodable <= 10) {
        log << "play: " << entry.name << ": message id " << message.row_id << " at "
            << FormatTime(message.time_ns) << " not sent: " << error << "\n";
      }
      continue;
    }
    const double offset_s = static_cast<double>(message.time_ns - first_ns) * 1e-9 / options.rate;
    const auto due = start + std::chrono::duration_cast<SteadyClock::duration>(
                                 std::chrono::duration<double>(offset_s));
    if (!SleepUntil(due, stop)) {
      report.interrupted = true;
      break;
    }
    if (writer->Write(decoded)) {
      ++entry.sent;
    } else {
      ++entry.refused;
    }
  }
  return report;
}

}  // namespace sigmaplan::bag
