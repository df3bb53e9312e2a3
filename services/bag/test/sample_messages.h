// Known messages on a set of topics, for the bag tests and the recording
// integration test (bag_sample_tool).
#pragma once

#include <any>
#include <cstdint>
#include <string>
#include <vector>

#include "services/bag/bag.h"
#include "services/bag/topics.h"

namespace sigmaplan::bag::samples {

struct SampleMessage {
  std::size_t topic{0};  ///< index into SampleTopics()
  std::int64_t time_ns{0};
  std::vector<std::uint8_t> data;  ///< a serialised message
  std::any message;                ///< what a reader decodes from data
};

/// Ten project topics of different types (/tf_static transient local) and
/// one topic outside the project's list (/test/extra_twist).
const std::vector<TopicSpec>& SampleTopics();
/// SampleTopics as a --topics list for sigmaplan-record.
std::string SampleTopicList();

/// `rounds` messages per topic, round r at start_ns + r * period_ns (the
/// topics of a round 1 ns apart).
std::vector<SampleMessage> SampleMessages(int rounds, std::int64_t start_ns,
                                          std::int64_t period_ns);

/// A bag at `dir` holding SampleMessages.
void WriteSampleBag(const std::string& dir, int rounds, std::int64_t start_ns,
                    std::int64_t period_ns);

}  // namespace sigmaplan::bag::samples
