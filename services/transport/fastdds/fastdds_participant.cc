#include "services/transport/fastdds/fastdds_participant.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "services/transport/backend.h"
#include "services/transport/delivery_thread.h"
#include "services/transport/fastdds/cdr_bounds.h"
#include "services/transport/fastdds/fastdds_convert.h"

namespace sigmaplan::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

/// How long a writer being deleted waits for its samples to be acknowledged.
constexpr std::uint32_t kLastSamplesWaitNs = 200'000'000;

void ApplyQos(const Qos& q, dds::ReliabilityQosPolicy* reliability,
              dds::DurabilityQosPolicy* durability, dds::HistoryQosPolicy* history) {
  reliability->kind = q.reliability == Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS
                                                              : dds::BEST_EFFORT_RELIABILITY_QOS;
  durability->kind = q.durability == Durability::kTransientLocal
                         ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                         : dds::VOLATILE_DURABILITY_QOS;
  history->kind = dds::KEEP_LAST_HISTORY_QOS;
  history->depth = q.depth;
}

/// Fast DDS turns data sharing on by itself for bounded types between
/// processes of one host (shared memory guarded by interprocess mutexes). A
/// peer killed while holding such a mutex made the other side throw
/// boost::interprocess "owner died" and terminate (seen when the planner was
/// SIGKILLed): off, samples go over the configured transport (UDP).
void NoDataSharing(dds::DataSharingQosPolicy* policy) { policy->off(); }

/// A reader keeps at most `depth` samples of its one instance (the topics
/// are keyless), whatever the library's defaults (5000 samples).
void LimitToDepth(int depth, dds::ResourceLimitsQosPolicy* limits) {
  limits->max_samples = depth;
  limits->max_instances = 1;
  limits->max_samples_per_instance = depth;
  limits->allocated_samples = std::min(limits->allocated_samples, depth);
}

/// Samples this thread failed to deserialise, and the last reason: set by
/// GuardedPubSub inside DataReader::take_next_sample, read by the FastReader
/// whose take it was (deserialisation runs in the taking thread).
thread_local std::uint64_t t_malformed = 0;
thread_local std::string t_malformed_what;

/// The generated type support with every deserialisation failure caught.
/// fastddsgen 2.3's deserialize catches only NotEnoughMemoryException, but
/// fastcdr also throws BadParamException (a boolean byte other than 0 or 1,
/// an unknown encapsulation) and std::bad_alloc; thrown through Fast DDS's
/// receive thread, any of them ends the process (std::terminate). Here the
/// sample is refused (the take skips it) and counted.
/// A sample larger than msgs::MaxSampleBytes of its type is refused before
/// anything is allocated for it, and so is one with a sequence longer than
/// the bytes left could hold (fastdds::CheckSequenceLengths): Fast CDR would
/// size such a sequence first, at up to sizeof(element) bytes per byte of
/// the sample.
template <class Base>
class GuardedPubSub final : public Base {
 public:
  explicit GuardedPubSub(msgs::MessageType message_type)
      : type_(message_type), max_bytes_(msgs::MaxSampleBytes(message_type)) {}

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length > max_bytes_) {
      t_malformed_what = "oversized sample (" + std::to_string(payload->length) +
                         " bytes, at most " + std::to_string(max_bytes_) + ")";
      ++t_malformed;
      return false;
    }
    std::string why;
    switch (fastdds::CheckSequenceLengths(type_, payload->data, payload->length, &why)) {
      case fastdds::CdrCheck::kPasses:
        break;
      case fastdds::CdrCheck::kTruncated:
        t_malformed_what = "truncated sample (" + std::to_string(payload->length) + " bytes)";
        ++t_malformed;
        return false;
      case fastdds::CdrCheck::kSequenceTooLong:
        t_malformed_what = "malformed sample: " + why;
        ++t_malformed;
        return false;
    }
    try {
      if (Base::deserialize(payload, data)) return true;
      t_malformed_what = "truncated sample (" + std::to_string(payload->length) + " bytes)";
    } catch (const std::exception& e) {
      t_malformed_what = std::string("malformed sample: ") + e.what();
    } catch (...) {
      t_malformed_what = "malformed sample";
    }
    ++t_malformed;
    return false;
  }

 private:
  msgs::MessageType type_;
  std::uint32_t max_bytes_;
};

Guid GuidOf(const eprosima::fastrtps::rtps::GUID_t& guid) {
  Guid out{};
  std::memcpy(out.data(), guid.guidPrefix.value, eprosima::fastrtps::rtps::GuidPrefix_t::size);
  std::memcpy(out.data() + eprosima::fastrtps::rtps::GuidPrefix_t::size, guid.entityId.value,
              eprosima::fastrtps::rtps::EntityId_t::size);
  return out;
}

/// Shared by the writers and readers of one participant.
struct Context {
  dds::DomainParticipant* participant{nullptr};
  dds::Publisher* publisher{nullptr};
  dds::Subscriber* subscriber{nullptr};
  std::mutex mutex;
  std::map<std::string, dds::Topic*> topics;  ///< by topic name
  std::map<std::string, std::string> topic_types;
  QosEventCallback on_qos_event;

  /// Hands a status event to on_qos_event; `policy` only for incompatible QoS.
  void Report(QosEvent::Kind kind, const std::string& topic, std::int32_t total,
              const std::string& policy = {}) const {
    if (on_qos_event) {
      on_qos_event({kind, topic, policy, static_cast<std::uint64_t>(std::max(total, 0))});
    }
  }

  /// The topic of `name`, created on first use; its type registered once.
  template <class T>
  dds::Topic* GetTopic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string type_name = msgs::MessageTypeOf<T>::kDdsName;
    auto it = topics.find(name);
    if (it != topics.end()) {
      if (topic_types[name] != type_name) {
        throw std::runtime_error("topic " + name + " is already used with type " +
                                 topic_types[name] + ", not " + type_name);
      }
      return it->second;
    }
    dds::TypeSupport type(
        new GuardedPubSub<typename fastdds::Wire<T>::PubSub>(msgs::MessageTypeOf<T>::kValue));
    if (participant->find_type(type_name).empty()) {
      if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot register type " + type_name);
      }
    }
    dds::Topic* topic = participant->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("cannot create topic " + name);
    topics[name] = topic;
    topic_types[name] = type_name;
    return topic;
  }
};

template <class T>
class FastWriter final : public RawWriter, private dds::DataWriterListener {
 public:
  FastWriter(Context* context, const std::string& topic, const Qos& q)
      : context_(context), topic_(topic) {
    dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
    ApplyQos(q, &qos.reliability(), &qos.durability(), &qos.history());
    NoDataSharing(&qos.data_sharing());
    writer_ = context->publisher->create_datawriter(
        context->GetTopic<T>(topic), qos, this,
        dds::StatusMask::offered_incompatible_qos()
            << dds::StatusMask::liveliness_lost() << dds::StatusMask::offered_deadline_missed());
    if (writer_ == nullptr) throw std::runtime_error("cannot create a writer on " + topic);
  }
  ~FastWriter() override {
    // A process's last samples (the planner's stop) reach matched reliable
    // readers before the writer goes.
    writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, kLastSamplesWaitNs));
    writer_->set_listener(nullptr);
    context_->publisher->delete_datawriter(writer_);
  }

  bool Write(const void* message) override {
    typename fastdds::Wire<T>::Type wire;
    fastdds::ToWire(*static_cast<const T*>(message), &wire);
    return writer_->write(&wire);
  }

  int matched() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  Guid guid() const override { return GuidOf(writer_->guid()); }

 private:
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& status) override {
    context_->Report(QosEvent::Kind::kOfferedIncompatibleQos, topic_, status.total_count,
                     QosPolicyName(status.last_policy_id));
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& status) override {
    context_->Report(QosEvent::Kind::kLivelinessLost, topic_, status.total_count);
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& status) override {
    context_->Report(QosEvent::Kind::kOfferedDeadlineMissed, topic_, status.total_count);
  }

  Context* context_;
  std::string topic_;
  dds::DataWriter* writer_{nullptr};
};

template <class T>
class FastReader final : public RawReader, private dds::DataReaderListener {
 public:
  FastReader(Context* context, const std::string& topic, const Qos& q,
             std::function<void(const void*, const SampleInfo&)> on_message, ErrorCallback on_error)
      : context_(context),
        topic_(topic),
        on_message_(std::move(on_message)),
        on_error_(std::move(on_error)) {
    dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
    ApplyQos(q, &qos.reliability(), &qos.durability(), &qos.history());
    NoDataSharing(&qos.data_sharing());
    // A bounded type's history (Twist, Clock) is preallocated at its bound:
    // a longer sample from a peer was dropped before deserialisation, with
    // an error line of Fast DDS's on stdout for each one (a peer could fill
    // the log) and uncounted. Allocated as samples come, it reaches the size
    // ceiling and the deserialiser, which refuse and count it.
    if (typename fastdds::Wire<T>::PubSub().is_bounded()) {
      qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    }
    LimitToDepth(q.depth, &qos.resource_limits());
    if (q.delivery == Delivery::kOwnThread) {
      delivery_ = std::make_unique<DeliveryThread>([this] { Drain(notified_reader_.load()); });
    }
    reader_ = context->subscriber->create_datareader(
        context->GetTopic<T>(topic), qos, this,
        dds::StatusMask::data_available() << dds::StatusMask::requested_incompatible_qos()
                                          << dds::StatusMask::liveliness_changed()
                                          << dds::StatusMask::requested_deadline_missed());
    if (reader_ == nullptr) throw std::runtime_error("cannot create a reader on " + topic);
  }
  // The delivery thread, which takes from the reader, ends before it goes.
  ~FastReader() override {
    reader_->set_listener(nullptr);
    if (delivery_) delivery_->Stop();
    context_->subscriber->delete_datareader(reader_);
  }

  int matched() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  Guid guid() const override { return GuidOf(reader_->guid()); }

 private:
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& status) override {
    context_->Report(QosEvent::Kind::kRequestedIncompatibleQos, topic_, status.total_count,
                     QosPolicyName(status.last_policy_id));
  }
  void on_liveliness_changed(dds::DataReader*,
                             const dds::LivelinessChangedStatus& status) override {
    // Writers coming alive are matches, not faults.
    if (status.not_alive_count_change > 0) {
      context_->Report(QosEvent::Kind::kLivelinessChanged, topic_, status.not_alive_count);
    }
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& status) override {
    context_->Report(QosEvent::Kind::kRequestedDeadlineMissed, topic_, status.total_count);
  }

  void on_data_available(dds::DataReader* reader) override {
    if (delivery_) {
      // reader_ may not be set yet: the first samples (transient local) can
      // come while create_datareader runs.
      notified_reader_.store(reader);
      delivery_->Notify();
    } else {
      Drain(reader);
    }
  }

  void Drain(dds::DataReader* reader) {
    typename fastdds::Wire<T>::Type wire;
    dds::SampleInfo info;
    // A sample that fails to deserialise is dropped by the take, which then
    // reports no data even when good samples follow it: take again, at most
    // kMaxMalformedPerCall times per call (a flood cannot hold the thread).
    int malformed = 0;
    for (;;) {
      const std::uint64_t before = t_malformed;
      const bool taken = reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK;
      if (t_malformed != before) {
        if (on_error_) on_error_(topic_ + ": " + t_malformed_what);
        if (++malformed >= kMaxMalformedPerCall) break;
        if (!taken) continue;
      }
      if (!taken) break;
      if (!info.valid_data) continue;
      T message;
      std::string error;
      if (fastdds::FromWire(wire, &message, &error)) {
        on_message_(&message, SampleInfo{GuidOf(info.sample_identity.writer_guid())});
      } else if (on_error_) {
        on_error_(topic_ + ": " + error);
      }
    }
  }

  static constexpr int kMaxMalformedPerCall = 64;

  Context* context_;
  std::string topic_;
  std::function<void(const void*, const SampleInfo&)> on_message_;
  ErrorCallback on_error_;
  std::unique_ptr<DeliveryThread> delivery_;                ///< Delivery::kOwnThread
  std::atomic<dds::DataReader*> notified_reader_{nullptr};  ///< as the listener was called
  dds::DataReader* reader_{nullptr};
};

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const ParticipantOptions& options) : Participant(options.ros_namespace) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // Reads FASTRTPS_DEFAULT_PROFILES_FILE now: it is otherwise read lazily
    // and silently skipped (docs/DDS.md).
    factory->load_profiles();
    if (!options.profiles_file.empty() &&
        factory->load_XML_profiles_file(options.profiles_file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load Fast DDS profiles from " + options.profiles_file);
    }
    dds::DomainParticipantQos qos;
    if (!options.participant_profile.empty()) {
      if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
          ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error(
            "no Fast DDS participant profile '" + options.participant_profile + "'" +
            (options.profiles_file.empty() ? std::string() : " in " + options.profiles_file));
      }
    } else {
      factory->get_default_participant_qos(qos);
    }
    qos.name(options.name);
    if (!options.security_enclave.empty()) {
      const EnclaveFiles files = ReadEnclave(options.security_enclave);
      auto& properties = qos.properties().properties();
      const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
      const std::string access = "dds.sec.access.builtin.Access-Permissions.";
      for (const auto& [name, value] : std::initializer_list<std::pair<std::string, std::string>>{
               {"dds.sec.auth.plugin", "builtin.PKI-DH"},
               {pki + "identity_ca", files.identity_ca},
               {pki + "identity_certificate", files.certificate},
               {pki + "private_key", files.private_key},
               {"dds.sec.access.plugin", "builtin.Access-Permissions"},
               {access + "permissions_ca", files.permissions_ca},
               {access + "governance", files.governance},
               {access + "permissions", files.permissions},
               {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}}) {
        properties.emplace_back(name, value);
      }
    }
    const std::string enclave = "enclave=" + options.enclave_name + ";";  // as ROS 2 nodes do
    qos.user_data().data_vec(
        std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
    context_.on_qos_event = options.on_qos_event;
    context_.participant = factory->create_participant(options.domain_id, qos);
    if (context_.participant == nullptr) {
      throw std::runtime_error(
          "cannot create a Fast DDS participant on domain " + std::to_string(options.domain_id) +
          (options.security_enclave.empty()
               ? std::string()
               : " with the security enclave " + options.security_enclave +
                     " (a certificate, permissions or governance that does not verify, or a "
                     "domain its permissions do not grant: see the log above)"));
    }
    context_.publisher = context_.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    context_.subscriber = context_.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (context_.publisher == nullptr || context_.subscriber == nullptr) {
      throw std::runtime_error("cannot create a Fast DDS publisher or subscriber");
    }
  }

  ~FastParticipant() override {
    CloseRosNode();
    // Writers and readers are deleted by their owners first.
    context_.participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(context_.participant);
  }

  Guid guid() const override { return GuidOf(context_.participant->guid()); }

 protected:
  std::unique_ptr<RawWriter> CreateRawWriter(const std::string& topic, msgs::MessageType type,
                                             const Qos& qos) override {
    return MakeForType<FastWriter, RawWriter>(type, &context_, topic, qos);
  }

  std::unique_ptr<RawReader> CreateRawReader(
      const std::string& topic, msgs::MessageType type, const Qos& qos,
      std::function<void(const void*, const SampleInfo&)> on_message,
      ErrorCallback on_error) override {
    return MakeForType<FastReader, RawReader>(type, &context_, topic, qos, std::move(on_message),
                                              std::move(on_error));
  }

 private:
  Context context_;
};

template <class T>
bool Decode(const std::uint8_t* data, std::size_t size, std::any* message, std::string* error) {
  const std::uint32_t max_bytes = msgs::MaxSampleBytes(msgs::MessageTypeOf<T>::kValue);
  // As the type support refuses it, but before the copy (whose length is 32 bits).
  if (size > max_bytes) {
    *error = "oversized sample (" + std::to_string(size) + " bytes, at most " +
             std::to_string(max_bytes) + ")";
    return false;
  }
  GuardedPubSub<typename fastdds::Wire<T>::PubSub> pubsub(msgs::MessageTypeOf<T>::kValue);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename fastdds::Wire<T>::Type wire;
  if (!pubsub.deserialize(&payload, &wire)) {
    *error = t_malformed_what;
    return false;
  }
  T out;
  if (!fastdds::FromWire(wire, &out, error)) return false;
  if (message != nullptr) *message = std::move(out);
  return true;
}

template <class T>
std::vector<std::uint8_t> Encode(const T& message) {
  typename fastdds::Wire<T>::PubSub pubsub;
  typename fastdds::Wire<T>::Type wire;
  fastdds::ToWire(message, &wire);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pubsub.getSerializedSizeProvider(&wire)());
  if (!pubsub.serialize(&wire, &payload)) {
    throw std::runtime_error(std::string("cannot serialise a ") + msgs::MessageTypeOf<T>::kRosName);
  }
  return {payload.data, payload.data + payload.length};
}

}  // namespace

std::unique_ptr<Participant> CreateFastDdsParticipant(const ParticipantOptions& options) {
  return std::make_unique<FastParticipant>(options);
}

bool DecodeFastDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                         std::string* error) {
  return DecodeFastDdsSample(type, data, size, nullptr, error);
}

bool DecodeFastDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                         std::any* message, std::string* error) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return Decode<msgs::domain>(data, size, message, error);
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  *error = "unknown message type";
  return false;
}

std::vector<std::uint8_t> EncodeFastDdsSample(msgs::MessageType type, const void* message) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return Encode(*static_cast<const msgs::domain*>(message));
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

std::vector<std::uint8_t> EncodeDefaultFastDdsSample(msgs::MessageType type) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return Encode(msgs::domain{});
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

}  // namespace sigmaplan::transport
