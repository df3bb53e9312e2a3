// Playing a bag into a DDS domain (sigmaplan-bag play): a typed writer of
// the domain type per topic, each message decoded and sent at its recorded
// time offset (scaled by the rate).
#pragma once

#include <any>
#include <atomic>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "services/bag/bag.h"
#include "services/transport/transport.h"

namespace sigmaplan::bag {

/// A typed writer behind a type-erased interface: Write takes the domain
/// message of its type in a std::any.
class AnyWriter {
 public:
  virtual ~AnyWriter() = default;
  /// False if `message` is not of the writer's type or the backend refused it.
  virtual bool Write(const std::any& message) = 0;
  virtual int matched() const = 0;
};
std::unique_ptr<AnyWriter> MakeAnyWriter(transport::Participant* participant,
                                         msgs::MessageType type, const std::string& wire_topic,
                                         const transport::Qos& qos);

/// The writer QoS for a recorded topic: reliability and durability of its
/// first offered profile, its depth (10 if none); without a readable
/// profile, the project's QoS for the topic, else rclcpp::QoS(10). *note
/// says why when the profile was not used.
transport::Qos PlaybackQos(const TopicInfo& topic, std::string* note);

struct PlayOptions {
  transport::ParticipantOptions participant;
  double rate{1.0};  ///< > 0
  /// Before the first message: wait up to this long until every writer
  /// has a matched reader [s]; 0: no wait.
  double wait_matched_s{0.0};
  double delay_s{0.0};  ///< then wait this long [s]
};

struct PlayReport {
  struct Topic {
    std::string name;
    std::string type;
    std::uint64_t sent{0};
    std::uint64_t undecodable{0};
    std::uint64_t refused{0};  ///< the backend refused the write
    bool played{false};        ///< false: a type or format that is not played
    std::string note;          ///< why not played, or what QoS was used
  };
  std::vector<Topic> topics;
  bool interrupted{false};
  std::uint64_t unmatched_writers{0};  ///< writers still unmatched after the wait
};

/// Plays what `reader` yields (set its topic filter first). `stop` ends it
/// early; progress and problems go to `log`. Throws BagError (a damaged
/// bag) or std::runtime_error (the participant).
PlayReport Play(BagReader* reader, const PlayOptions& options, const std::atomic<bool>* stop,
                std::ostream& log);

}  // namespace sigmaplan::bag
