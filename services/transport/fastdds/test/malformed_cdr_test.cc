// Malformed samples on the wire, sent as raw bytes by a Fast DDS writer of a
// byte-copying type registered under each real type name, to readers of the
// transport layer on both backends: no sample may end the process, a reader
// reports every sample it could not deserialise, and a good sample after
// the bad ones still arrives. Intraprocess delivery is off, so the samples
// take the path they take between processes (before the fix, Fast DDS's
// receive thread ended the process). The random campaign's seed is printed.
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "services/transport/fastdds/fastdds_convert.h"
#include "services/transport/fastdds/raw_bytes_type.h"
#include "services/transport/transport.h"

namespace sigmaplan::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;
using Bytes = std::vector<std::uint8_t>;

constexpr auto kTimeout = std::chrono::seconds(10);
constexpr auto kResend = std::chrono::milliseconds(500);
constexpr std::uint32_t kMaxBytes = 1 << 16;
constexpr std::uint32_t kSeed = 20261216;  ///< of the random mutations
constexpr int kMutationsPerType = 40;

using RawType = fastdds::RawBytesType;

/// The valid serialised form of `message` (encapsulation header included).
template <class T>
Bytes Serialise(const T& message) {
  typename fastdds::Wire<T>::Type wire;
  fastdds::ToWire(message, &wire);
  typename fastdds::Wire<T>::PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
  EXPECT_TRUE(type.serialize(&wire, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

/// A raw Fast DDS participant on the tests' loopback profile.
class RawParticipant {
 public:
  RawParticipant() {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    EXPECT_EQ(factory->load_XML_profiles_file(SIGMAPLAN_LOOPBACK_PROFILE),
              ReturnCode_t::RETCODE_OK);
    dds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile("sigmaplan_loopback", qos),
              ReturnCode_t::RETCODE_OK);
    participant_ = factory->create_participant(SIGMAPLAN_TEST_DOMAIN, qos);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  }
  ~RawParticipant() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  /// A reliable writer of raw bytes under `type_name`, on `topic`.
  dds::DataWriter* Writer(const std::string& topic, const std::string& type_name) {
    if (participant_->find_type(type_name).empty()) {
      dds::TypeSupport(new RawType(type_name, kMaxBytes)).register_type(participant_);
    }
    dds::Topic*& t = topics_[topic];
    if (t == nullptr) t = participant_->create_topic(topic, type_name, dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    qos.data_sharing().off();
    return publisher_->create_datawriter(t, qos);
  }

 private:
  dds::DomainParticipant* participant_{nullptr};
  dds::Publisher* publisher_{nullptr};
  std::map<std::string, dds::Topic*> topics_;
};

/// What a transport reader saw.
struct Sink {
  std::mutex mutex;
  std::condition_variable cv;
  int malformed{0};  ///< samples it could not deserialise
  bool good_seen{false};
  std::string last_error;

  void Error(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex);
    if (what.find("malformed sample") != std::string::npos ||
        what.find("truncated sample") != std::string::npos) {
      ++malformed;
    }
    last_error = what;
  }
  bool WaitGood(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return good_seen; });
  }
};

/// A sample of T that every reader accepts.
template <class T>
T Valid() {
  return T{};
}
template <>
msgs::PlanMsg Valid() {
  msgs::PlanMsg plan;
  plan.header.frame_id = "map";
  plan.controls = Eigen::Matrix2Xd::Ones(2, 3);
  plan.states = Eigen::Matrix3Xd::Ones(3, 4);
  return plan;
}

ParticipantOptions Options(const std::string& backend) {
  ParticipantOptions o;
  o.backend = backend;
  o.domain_id = SIGMAPLAN_TEST_DOMAIN;
  o.name = "malformed_cdr_test_" + backend;
  o.profiles_file = SIGMAPLAN_LOOPBACK_PROFILE;
  o.participant_profile = "sigmaplan_loopback";
  o.cyclonedds_config = SIGMAPLAN_CYCLONEDDS_LOOPBACK;
  return o;
}

class MalformedCdr : public testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    std::printf("malformed_cdr_test seed %u\n", kSeed);
    // Samples between participants of one process go over the network, as
    // between processes: deserialised on Fast DDS's receive thread.
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  }

  /// Sends every sample of `bad` from one writer, then `good` from another
  /// (the attacker's stream and a legitimate peer's), to a reader of T on
  /// the backend under test; checks that the good one arrives (a received
  /// message that serialises to its bytes) and, on Fast DDS, that
  /// `expect_malformed` samples were reported as not deserialisable (< 0:
  /// at least one).
  template <class T>
  void Attack(const std::string& name, const std::vector<Bytes>& bad, const Bytes& good,
              int expect_malformed) {
    SCOPED_TRACE(name + " on " + GetParam());
    Sink sink;
    const std::string topic = "malformed_" + name + "_" + GetParam();
    auto reader = participant_->CreateReader<T>(
        topic, Qos{Reliability::kReliable, Durability::kVolatile, 1000},
        [&](const T& m) {
          std::lock_guard<std::mutex> lock(sink.mutex);
          if (Serialise(m) == good) sink.good_seen = true;
          sink.cv.notify_all();
        },
        [&](const std::string& what) { sink.Error(what); });
    // The attacker's writer, and a legitimate peer's: a stream of its own.
    dds::DataWriter* attacker = raw_.Writer(topic, msgs::MessageTypeOf<T>::kDdsName);
    dds::DataWriter* peer = raw_.Writer(topic, msgs::MessageTypeOf<T>::kDdsName);
    ASSERT_NE(attacker, nullptr);
    ASSERT_NE(peer, nullptr);
    const auto give_up = std::chrono::steady_clock::now() + kTimeout;
    auto matched = [&](dds::DataWriter* w) {
      dds::PublicationMatchedStatus status;
      w->get_publication_matched_status(status);
      return status.current_count >= 1;
    };
    while (!(matched(attacker) && matched(peer) && reader->matched() >= 2) &&
           std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(matched(attacker) && matched(peer)) << "no match on " << topic;
    for (Bytes b : bad) ASSERT_TRUE(attacker->write(&b));
    // The good sample again every kResend until it is there: across vendors
    // a reader may miss the first samples after the match.
    bool arrived = false;
    while (!arrived && std::chrono::steady_clock::now() < give_up + kTimeout) {
      Bytes g = good;
      ASSERT_TRUE(peer->write(&g));
      arrived = sink.WaitGood(kResend);
    }
    EXPECT_TRUE(arrived) << "the good sample after " << bad.size() << " bad ones did not arrive";
    std::lock_guard<std::mutex> lock(sink.mutex);
    if (GetParam() == "fastdds") {
      if (expect_malformed >= 0) {
        EXPECT_EQ(sink.malformed, expect_malformed) << "last error: " << sink.last_error;
      } else {
        EXPECT_GE(sink.malformed, 1);
      }
    }
    // Cyclone DDS drops a sample it cannot deserialise before any reader
    // sees it and reports nothing: there is nothing to count. (Seen here: an
    // unknown encapsulation also stalls the rest of that writer's reliable
    // stream to a Cyclone reader; other writers' samples still arrive.)
  }

  /// Header cases every type gets: an unknown encapsulation, a payload cut
  /// short, only the encapsulation.
  static std::vector<Bytes> HeaderCases(const Bytes& valid) {
    Bytes bad_encapsulation = valid;
    bad_encapsulation[0] = 0x7f;
    bad_encapsulation[1] = 0x7f;
    Bytes cut(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2));
    Bytes header_only(valid.begin(), valid.begin() + 4);
    return {bad_encapsulation, cut, header_only};
  }

  std::unique_ptr<Participant> participant_ = CreateParticipant(Options(GetParam()));
  RawParticipant raw_;
};

TEST_P(MalformedCdr, EveryTypeSurvivesBadHeadersAndTruncation){
#define SIGMAPLAN_ATTACK(domain, pkg, wire)                      \
  {                                                              \
    const Bytes valid = Serialise(Valid<msgs::domain>());        \
    Attack<msgs::domain>(#domain, HeaderCases(valid), valid, 3); \
  }
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_ATTACK)
#undef SIGMAPLAN_ATTACK
}

TEST_P(MalformedCdr, BooleanByteOtherThanZeroOrOne) {
  // The byte of has_covariance: where two samples differing only in it differ.
  msgs::AgentDetections m;
  m.header.frame_id = "map";
  m.detections.push_back({7, {1.0, 2.0}, false, Eigen::Matrix2d::Identity()});
  const Bytes without = Serialise(m);
  m.detections[0].has_covariance = true;
  const Bytes with = Serialise(m);
  ASSERT_EQ(with.size(), without.size());
  size_t at = 0;
  while (at < with.size() && with[at] == without[at]) ++at;
  ASSERT_LT(at, with.size());
  Bytes two = with;
  two[at] = 2;
  Bytes ff = with;
  ff[at] = 0xff;
  Attack<msgs::AgentDetections>("bool", {two, ff}, with, 2);
}

TEST_P(MalformedCdr, HugeSequenceLengths) {
  // Every 4-byte aligned word of a plan set to 0xffffffff in turn: the
  // lengths of its strings and sequences claim 4 GiB that are not there.
  const Bytes valid = Serialise(Valid<msgs::PlanMsg>());
  std::vector<Bytes> bad;
  for (size_t i = 4; i + 4 <= valid.size(); i += 4) {
    Bytes b = valid;
    std::memset(b.data() + i, 0xff, 4);
    bad.push_back(b);
  }
  Attack<msgs::PlanMsg>("huge", bad, valid, -1);
}

TEST_P(MalformedCdr, RandomMutationsOfEveryField) {
  std::mt19937 rng(kSeed);
  msgs::PlannerStatus status;
  status.header.frame_id = "map";
  status.reason = "planning";
  status.workers.push_back({"w1", true, 3, 2, 1});
  status.counters.push_back({"rejected_malformed", 4});
  const Bytes valid = Serialise(status);
  std::vector<Bytes> bad;
  for (int i = 0; i < kMutationsPerType; ++i) {
    Bytes b = valid;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) {
      b[4 + rng() % (b.size() - 4)] = static_cast<std::uint8_t>(rng());
    }
    bad.push_back(b);
  }
  Attack<msgs::PlannerStatus>("random", bad, valid, -1);
}

INSTANTIATE_TEST_SUITE_P(Backends, MalformedCdr, testing::ValuesIn(Backends()),
                         [](const testing::TestParamInfo<std::string>& param) {
                           return param.param;
                         });

}  // namespace
}  // namespace sigmaplan::transport
