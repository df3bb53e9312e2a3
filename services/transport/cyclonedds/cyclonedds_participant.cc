#include "services/transport/cyclonedds/cyclonedds_participant.h"

#include <dds/dds.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "services/transport/backend.h"
#include "services/transport/cyclonedds/cyclonedds_convert.h"
#include "services/transport/delivery_thread.h"

namespace sigmaplan::transport {
namespace {

namespace cdds = cyclonedds;

std::string Reason(dds_return_t rc) { return dds_strretcode(rc); }

/// How long a writer being deleted waits for its samples to be acknowledged.
constexpr dds_duration_t kLastSamplesWait = DDS_MSECS(200);

/// A dds_qos_t that frees itself.
struct QosHandle {
  QosHandle() : qos(dds_create_qos()) {}
  ~QosHandle() { dds_delete_qos(qos); }
  QosHandle(const QosHandle&) = delete;
  QosHandle& operator=(const QosHandle&) = delete;
  dds_qos_t* qos;
};

/// Every policy the services rely on, set explicitly (vendor defaults
/// differ, docs/DDS.md). Writers send XCDR1, the one encoding Fast DDS 2.9
/// reads; readers accept what Cyclone accepts for @final types.
void ApplyQos(const Qos& q, bool writer, dds_qos_t* qos) {
  dds_qset_reliability(qos,
                       q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, q.durability == Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  dds_qset_deadline(qos, DDS_INFINITY);
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  if (writer) {
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    dds_qset_lifespan(qos, DDS_INFINITY);
  } else {
    dds_qset_resource_limits(qos, q.depth, 1, q.depth);  // Qos: one keyless instance
  }
}

/// Domains this process created from a configuration file, shared by its
/// participants on that domain id: deleting a domain deletes every
/// participant in it, so the last participant deletes it.
class DomainRegistry {
 public:
  static DomainRegistry& Get() {
    static DomainRegistry registry;
    return registry;
  }

  void Acquire(int domain_id, const std::string& config_file) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& entry = domains_[domain_id];
    if (entry.users++ > 0) {
      if (entry.config_file != config_file) {
        --entry.users;
        throw std::runtime_error("Cyclone DDS domain " + std::to_string(domain_id) +
                                 " already runs here with configuration '" + entry.config_file +
                                 "', not '" + config_file + "'");
      }
      return;
    }
    entry.config_file = config_file;
    // The file (else CYCLONEDDS_URI, else Cyclone's defaults), then the
    // sample size limit: larger samples are dropped with a warning before
    // any reader sees them.
    std::string config;
    if (!config_file.empty()) {
      config = "file://" + config_file + ",";
    } else if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != 0) {
      config = std::string(uri) + ",";
    }
    config += "<Internal><MaxSampleSize>" + std::to_string(msgs::kMaxAnySampleBytes) +
              "B</MaxSampleSize></Internal>";
    const dds_entity_t domain =
        dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
    if (domain < 0) {
      domains_.erase(domain_id);
      throw std::runtime_error("cannot create Cyclone DDS domain " + std::to_string(domain_id) +
                               " from '" + config + "': " + Reason(domain));
    }
    entry.domain = domain;
  }

  void Release(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it == domains_.end() || --it->second.users > 0) return;
    if (it->second.domain > 0) dds_delete(it->second.domain);
    domains_.erase(it);
  }

 private:
  struct Entry {
    int users{0};
    std::string config_file;
    dds_entity_t domain{0};
  };
  std::mutex mutex_;
  std::map<int, Entry> domains_;
};

/// The GUID of a Cyclone entity (dds_guid_t is already in wire order).
Guid GuidOf(dds_entity_t entity) {
  dds_guid_t guid{};
  if (dds_get_guid(entity, &guid) != DDS_RETCODE_OK) {
    throw std::runtime_error("cannot read the GUID of a Cyclone DDS entity");
  }
  Guid out{};
  static_assert(sizeof(guid.v) == std::tuple_size_v<Guid>);
  std::memcpy(out.data(), guid.v, out.size());
  return out;
}

/// Shared by the writers and readers of one participant.
struct Context {
  dds_entity_t participant{0};
  std::mutex mutex;
  std::map<std::string, std::pair<dds_entity_t, std::string>> topics;  ///< name: (topic, type)
  QosEventCallback on_qos_event;

  /// Hands a status event to on_qos_event; `policy` only for incompatible QoS.
  void Report(QosEvent::Kind kind, const std::string& topic, std::uint32_t total,
              const std::string& policy = {}) const {
    if (on_qos_event) on_qos_event({kind, topic, policy, total});
  }

  /// The topic of `name`, created on first use.
  template <class T>
  dds_entity_t GetTopic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string type_name = msgs::MessageTypeOf<T>::kDdsName;
    auto it = topics.find(name);
    if (it != topics.end()) {
      if (it->second.second != type_name) {
        throw std::runtime_error("topic " + name + " is already used with type " +
                                 it->second.second + ", not " + type_name);
      }
      return it->second.first;
    }
    const dds_entity_t topic =
        dds_create_topic(participant, cdds::Wire<T>::Descriptor(), name.c_str(), nullptr, nullptr);
    if (topic < 0) throw std::runtime_error("cannot create topic " + name + ": " + Reason(topic));
    topics[name] = {topic, type_name};
    return topic;
  }
};

template <class T>
class CycloneWriter final : public RawWriter {
 public:
  CycloneWriter(Context* context, const std::string& topic, const Qos& q)
      : context_(context), topic_(topic) {
    QosHandle qos;
    ApplyQos(q, /*writer=*/true, qos.qos);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_offered_incompatible_qos(
        listener, [](dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->Report(QosEvent::Kind::kOfferedIncompatibleQos,
                                                    s.total_count, QosPolicyName(s.last_policy_id));
        });
    dds_lset_liveliness_lost(
        listener, [](dds_entity_t, const dds_liveliness_lost_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->Report(QosEvent::Kind::kLivelinessLost, s.total_count);
        });
    dds_lset_offered_deadline_missed(
        listener, [](dds_entity_t, const dds_offered_deadline_missed_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->Report(QosEvent::Kind::kOfferedDeadlineMissed,
                                                    s.total_count);
        });
    writer_ =
        dds_create_writer(context->participant, context->GetTopic<T>(topic), qos.qos, listener);
    dds_delete_listener(listener);
    if (writer_ < 0) {
      throw std::runtime_error("cannot create a writer on " + topic + ": " + Reason(writer_));
    }
  }
  ~CycloneWriter() override {
    // A process's last samples (the planner's stop) reach matched reliable
    // readers before the writer goes.
    dds_wait_for_acks(writer_, kLastSamplesWait);
    dds_delete(writer_);
  }

  bool Write(const void* message) override {
    typename cdds::Wire<T>::Type wire{};
    cdds::Arena arena;
    cdds::ToWire(*static_cast<const T*>(message), &wire, &arena);
    return dds_write(writer_, &wire) == DDS_RETCODE_OK;
  }

  int matched() const override {
    dds_publication_matched_status_t status{};
    dds_get_publication_matched_status(writer_, &status);
    return static_cast<int>(status.current_count);
  }

  Guid guid() const override { return GuidOf(writer_); }

 private:
  void Report(QosEvent::Kind kind, std::uint32_t total, const std::string& policy = {}) const {
    context_->Report(kind, topic_, total, policy);
  }

  Context* context_;
  std::string topic_;
  dds_entity_t writer_{0};
};

template <class T>
class CycloneReader final : public RawReader {
 public:
  CycloneReader(Context* context, const std::string& topic, const Qos& q,
                std::function<void(const void*, const SampleInfo&)> on_message,
                ErrorCallback on_error)
      : context_(context),
        topic_(topic),
        on_message_(std::move(on_message)),
        on_error_(std::move(on_error)) {
    QosHandle qos;
    ApplyQos(q, /*writer=*/false, qos.qos);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &CycloneReader::OnDataAvailable);
    if (q.delivery == Delivery::kOwnThread) {
      delivery_ = std::make_unique<DeliveryThread>([this] { TakeAll(notified_reader_.load()); });
    }
    dds_lset_requested_incompatible_qos(
        listener, [](dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* self) {
          static_cast<CycloneReader*>(self)->Report(QosEvent::Kind::kRequestedIncompatibleQos,
                                                    s.total_count, QosPolicyName(s.last_policy_id));
        });
    dds_lset_liveliness_changed(
        listener, [](dds_entity_t, const dds_liveliness_changed_status_t s, void* self) {
          // Writers coming alive are matches, not faults.
          if (s.not_alive_count_change > 0) {
            static_cast<CycloneReader*>(self)->Report(QosEvent::Kind::kLivelinessChanged,
                                                      s.not_alive_count);
          }
        });
    dds_lset_requested_deadline_missed(
        listener, [](dds_entity_t, const dds_requested_deadline_missed_status_t s, void* self) {
          static_cast<CycloneReader*>(self)->Report(QosEvent::Kind::kRequestedDeadlineMissed,
                                                    s.total_count);
        });
    reader_ =
        dds_create_reader(context->participant, context->GetTopic<T>(topic), qos.qos, listener);
    dds_delete_listener(listener);
    if (reader_ < 0) {
      throw std::runtime_error("cannot create a reader on " + topic + ": " + Reason(reader_));
    }
  }
  // dds_delete waits for a listener call in progress; the delivery thread,
  // which takes from the reader, ends first.
  ~CycloneReader() override {
    if (delivery_) delivery_->Stop();
    dds_delete(reader_);
  }

  int matched() const override {
    dds_subscription_matched_status_t status{};
    dds_get_subscription_matched_status(reader_, &status);
    return static_cast<int>(status.current_count);
  }

  Guid guid() const override { return GuidOf(reader_); }

 private:
  static void OnDataAvailable(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    if (self->delivery_) {
      // reader_ may not be set yet: the first samples (transient local) can
      // come while dds_create_reader runs.
      self->notified_reader_.store(reader);
      self->delivery_->Notify();
    } else {
      self->TakeAll(reader);
    }
  }

  void TakeAll(dds_entity_t reader) {
    constexpr int kBatch = 16;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    for (;;) {
      samples[0] = nullptr;  // loaned samples
      const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        T message;
        std::string error;
        if (cdds::FromWire(*static_cast<const typename cdds::Wire<T>::Type*>(samples[i]), &message,
                           &error)) {
          on_message_(&message, SampleInfo{WriterGuid(reader, infos[i].publication_handle)});
        } else if (on_error_) {
          on_error_(topic_ + ": " + error);
        }
      }
      dds_return_loan(reader, samples, n);
    }
  }

  void Report(QosEvent::Kind kind, std::uint32_t total, const std::string& policy = {}) const {
    context_->Report(kind, topic_, total, policy);
  }

  /// The GUID of the matched writer of `handle` (Cyclone's samples carry
  /// only its instance handle), looked up once per writer (handles are not
  /// reused). The cache is bounded: a writer past it is looked up every time.
  Guid WriterGuid(dds_entity_t reader, dds_instance_handle_t handle) {
    auto it = writer_guids_.find(handle);
    if (it != writer_guids_.end()) return it->second;
    Guid guid{};  // zero: not (or no longer) a matched writer
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, handle);
    if (e == nullptr) return guid;
    static_assert(sizeof(e->key.v) == std::tuple_size_v<Guid>);
    std::memcpy(guid.data(), e->key.v, guid.size());
    dds_builtintopic_free_endpoint(e);
    if (writer_guids_.size() < kMaxCachedWriters) writer_guids_[handle] = guid;
    return guid;
  }
  static constexpr std::size_t kMaxCachedWriters = 1024;

  Context* context_;
  std::string topic_;
  std::map<dds_instance_handle_t, Guid> writer_guids_;  ///< the taking thread only
  std::function<void(const void*, const SampleInfo&)> on_message_;
  ErrorCallback on_error_;
  std::unique_ptr<DeliveryThread> delivery_;      ///< Delivery::kOwnThread
  std::atomic<dds_entity_t> notified_reader_{0};  ///< the entity the listener was called for
  dds_entity_t reader_{0};
};

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options)
      : Participant(options.ros_namespace), domain_id_(options.domain_id) {
    DomainRegistry::Get().Acquire(domain_id_, options.cyclonedds_config);
    QosHandle qos;
    dds_qset_entity_name(qos.qos, options.name.c_str());
    if (!options.security_enclave.empty()) {
      // Debian's libddsc finds its security plugins by these names.
      const EnclaveFiles files = ReadEnclave(options.security_enclave);
      for (const auto& [name, value] : std::initializer_list<std::pair<const char*, std::string>>{
               {"dds.sec.auth.library.path", "dds_security_auth"},
               {"dds.sec.auth.library.init", "init_authentication"},
               {"dds.sec.auth.library.finalize", "finalize_authentication"},
               {"dds.sec.auth.identity_ca", files.identity_ca},
               {"dds.sec.auth.identity_certificate", files.certificate},
               {"dds.sec.auth.private_key", files.private_key},
               {"dds.sec.access.library.path", "dds_security_ac"},
               {"dds.sec.access.library.init", "init_access_control"},
               {"dds.sec.access.library.finalize", "finalize_access_control"},
               {"dds.sec.access.permissions_ca", files.permissions_ca},
               {"dds.sec.access.governance", files.governance},
               {"dds.sec.access.permissions", files.permissions},
               {"dds.sec.crypto.library.path", "dds_security_crypto"},
               {"dds.sec.crypto.library.init", "init_crypto"},
               {"dds.sec.crypto.library.finalize", "finalize_crypto"}}) {
        dds_qset_prop(qos.qos, name, value.c_str());
      }
    }
    const std::string enclave = "enclave=" + options.enclave_name + ";";  // as ROS 2 nodes do
    dds_qset_userdata(qos.qos, enclave.data(), enclave.size());
    context_.on_qos_event = options.on_qos_event;
    context_.participant =
        dds_create_participant(static_cast<dds_domainid_t>(domain_id_), qos.qos, nullptr);
    if (context_.participant < 0) {
      DomainRegistry::Get().Release(domain_id_);
      throw std::runtime_error("cannot create a Cyclone DDS participant on domain " +
                               std::to_string(domain_id_) + ": " + Reason(context_.participant));
    }
  }

  ~CycloneParticipant() override {
    CloseRosNode();
    // Writers and readers are deleted by their owners first.
    dds_delete(context_.participant);
    DomainRegistry::Get().Release(domain_id_);
  }

  Guid guid() const override { return GuidOf(context_.participant); }

 protected:
  std::unique_ptr<RawWriter> CreateRawWriter(const std::string& topic, msgs::MessageType type,
                                             const Qos& qos) override {
    return MakeForType<CycloneWriter, RawWriter>(type, &context_, topic, qos);
  }

  std::unique_ptr<RawReader> CreateRawReader(
      const std::string& topic, msgs::MessageType type, const Qos& qos,
      std::function<void(const void*, const SampleInfo&)> on_message,
      ErrorCallback on_error) override {
    return MakeForType<CycloneReader, RawReader>(type, &context_, topic, qos, std::move(on_message),
                                                 std::move(on_error));
  }

 private:
  int domain_id_;
  Context context_;
};

}  // namespace

std::unique_ptr<Participant> CreateCycloneDdsParticipant(const ParticipantOptions& options) {
  return std::make_unique<CycloneParticipant>(options);
}

}  // namespace sigmaplan::transport
