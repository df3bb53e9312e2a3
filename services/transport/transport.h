// A small vendor-neutral publish/subscribe layer: one participant per
// process, typed writers and readers of the domain messages (messages.h),
// named QoS profiles. Backends (Fast DDS, Cyclone DDS) implement the
// type-erased Participant; processes use only the typed templates below.
// Processes of either backend talk to each other (same type names, XCDR1,
// every QoS policy explicit).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "services/transport/messages.h"

namespace sigmaplan::transport {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

/// Which thread takes a reader's samples, converts them and runs its
/// callback (not a DDS policy: a peer never sees it).
enum class Delivery {
  /// The backend's receive thread, shared with the participant's other
  /// readers: the least latency, for small samples that must not wait.
  kReceiveThread,
  /// A thread of the reader's own, which the receive thread only wakes: a
  /// large or slow sample on this topic (a global plan, a map, a peer's
  /// flood) then delays no other topic's samples (docs/FAULTS.md).
  kOwnThread,
};

/// Every QoS policy the services set; all are set explicitly on both sides,
/// since vendor defaults differ (docs/DDS.md). A reader's resource limits
/// follow from the depth: it keeps at most `depth` samples (of one
/// instance), each at most msgs::MaxSampleBytes of its type.
struct Qos {
  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  int depth{10};                                ///< KEEP_LAST depth, > 0
  Delivery delivery{Delivery::kReceiveThread};  ///< readers only
};

/// `q` for a reader delivered on its own thread, keeping at most `depth` samples.
constexpr Qos OnOwnThread(Qos q, int depth) {
  q.delivery = Delivery::kOwnThread;
  q.depth = depth;
  return q;
}

/// rclcpp::QoS(10): what a ROS 2 node uses unless told otherwise.
inline constexpr Qos kRos2Default{Reliability::kReliable, Durability::kVolatile, 10};
/// rclcpp::SensorDataQoS(): best effort, keep last 5 (matches any writer).
inline constexpr Qos kSensorData{Reliability::kBestEffort, Durability::kVolatile, 5};
/// Planner <-> worker traffic: nothing may be lost within a period.
inline constexpr Qos kRollout{Reliability::kReliable, Durability::kVolatile, 32};

inline constexpr const char* kDefaultBackend = "fastdds";

/// A DDS status event of one of a participant's writers or readers: a peer
/// whose QoS cannot match, or a deadline or liveliness broken. None of
/// these reaches a message callback, so without it a mismatch is silent.
struct QosEvent {
  enum class Kind {
    kOfferedIncompatibleQos,    ///< a remote reader asks for more than our writer offers
    kRequestedIncompatibleQos,  ///< a remote writer offers less than our reader asks for
    kLivelinessLost,            ///< our writer did not assert its liveliness in time
    kLivelinessChanged,         ///< a writer matched with our reader is no longer alive
    kOfferedDeadlineMissed,     ///< our writer missed its deadline
    kRequestedDeadlineMissed,   ///< a matched writer missed our reader's deadline
  };
  Kind kind{Kind::kOfferedIncompatibleQos};
  std::string topic;
  std::string policy;      ///< incompatible QoS: the policy that failed, e.g. "RELIABILITY"
  std::uint64_t total{0};  ///< the status's count so far on this writer or reader
};

/// "offered_incompatible_qos", "requested_incompatible_qos",
/// "liveliness_lost", "liveliness_changed", "offered_deadline_missed",
/// "requested_deadline_missed".
const char* QosEventName(QosEvent::Kind kind);

/// The name of a DDS QoS policy id (the DDS specification's numbering, which
/// both vendors use), e.g. 11: "RELIABILITY"; unknown ids as "policy <id>".
std::string QosPolicyName(std::uint32_t id);

/// Runs on a backend thread, for every event of every writer and reader.
using QosEventCallback = std::function<void(const QosEvent&)>;

struct ParticipantOptions {
  std::string backend{kDefaultBackend};  ///< one of Backends()
  int domain_id{0};                      ///< 0..232
  std::string name{"sigmaplan"};         ///< participant name (shows in tools)
  /// Fast DDS XML profiles file and the participant profile in it; empty:
  /// FASTRTPS_DEFAULT_PROFILES_FILE or the library defaults.
  std::string profiles_file;
  std::string participant_profile;
  /// Cyclone DDS XML configuration file; empty: CYCLONEDDS_URI or the
  /// library defaults.
  std::string cyclonedds_config;
  /// DDS Security: the enclave directory of this participant's identity
  /// (cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
  /// governance.p7s, permissions.p7s, as SROS2 lays them out); empty: no
  /// security. Writers and readers its permissions do not grant are refused.
  std::string security_enclave;
  /// The ROS 2 enclave name announced in USER_DATA ("enclave=<name>;").
  std::string enclave_name{"/"};
  /// The ROS 2 namespace in which Participant::Topic resolves relative topic
  /// names ("/robot1": "cmd_vel" is "/robot1/cmd_vel"), as a ROS 2 node in
  /// that namespace does; "/": none. IsRosNamespace must hold.
  std::string ros_namespace{"/"};
  /// QoS events of every writer and reader; empty: not reported.
  QosEventCallback on_qos_event;
};

/// Whether `ns` is a ROS 2 namespace: "/", or "/" followed by tokens of
/// letters, digits and '_' (not starting with a digit) joined by '/', with
/// no trailing '/'.
bool IsRosNamespace(const std::string& ns);

/// The absolute ROS 2 name of `ros_name` in the namespace `ns`: a relative
/// name ("cmd_vel") is put in it ("/robot1/cmd_vel"), an absolute one
/// ("/clock") is kept.
std::string ResolveRosName(const std::string& ns, const std::string& ros_name);

/// The backends this build has, e.g. {"fastdds", "cyclonedds"}.
const std::vector<std::string>& Backends();

/// Whether `name` is a backend of the project, "fastdds" or "cyclonedds"
/// (whether this build has it is checked when the participant is created).
inline bool IsKnownBackend(const std::string& name) {
  return name == "fastdds" || name == "cyclonedds";
}

/// ROS 2 wire topic name: "rt/" + the ROS topic without a leading '/'.
std::string RosTopic(const std::string& ros_name);

/// What a reader saw that it could not hand on (wire form it cannot convert).
using ErrorCallback = std::function<void(const std::string& what)>;

/// A participant's, writer's or reader's RTPS GUID as on the wire: the
/// 12-byte prefix of its participant, then the 4-byte entity id.
using Guid = std::array<std::uint8_t, 16>;

/// The ROS 2 (Humble) GID of an entity: its GUID and 8 zero bytes.
msgs::Gid GidOf(const Guid& guid);

/// Who sent a received sample.
struct SampleInfo {
  Guid writer{};  ///< the DataWriter's GUID; its first 12 bytes are its participant's prefix
};

/// The DDS topic on which ROS 2 processes announce their nodes.
inline constexpr const char* kRosDiscoveryTopic = "ros_discovery_info";

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual bool Write(const void* domain_message) = 0;
  virtual int matched() const = 0;  ///< matched readers
  virtual Guid guid() const = 0;
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual int matched() const = 0;  ///< matched writers
  virtual Guid guid() const = 0;
};

/// A typed writer of domain messages of type T.
template <class T>
class Writer {
 public:
  explicit Writer(std::unique_ptr<RawWriter> raw) : raw_(std::move(raw)) {}
  /// False if the backend refused the sample (logged by the backend).
  bool Write(const T& message) { return raw_->Write(&message); }
  int matched() const { return raw_->matched(); }
  Guid guid() const { return raw_->guid(); }

 private:
  std::unique_ptr<RawWriter> raw_;
};

/// Keeps a subscription alive; callbacks run on the backend's thread.
class Reader {
 public:
  explicit Reader(std::unique_ptr<RawReader> raw) : raw_(std::move(raw)) {}
  int matched() const { return raw_->matched(); }
  Guid guid() const { return raw_->guid(); }

 private:
  std::unique_ptr<RawReader> raw_;
};

class Participant {
 public:
  virtual ~Participant() = default;

  virtual Guid guid() const = 0;

  /// ParticipantOptions::ros_namespace.
  const std::string& ros_namespace() const { return ros_namespace_; }

  /// The wire name of the ROS 2 topic `ros_name` resolved in this
  /// participant's namespace: RosTopic(ResolveRosName(ros_namespace(), ros_name)).
  std::string Topic(const std::string& ros_name) const {
    return RosTopic(ResolveRosName(ros_namespace_, ros_name));
  }

  /// Announces this participant as the ROS 2 node `node_name` in its
  /// namespace (ros_namespace()), as ROS 2 Humble's rmw implementations do: a
  /// rmw_dds_common/ParticipantEntitiesInfo on kRosDiscoveryTopic (reliable,
  /// transient local, keep last 1) listing every reader and writer made
  /// through this participant, republished whenever one is made. Then
  /// `ros2 node list` and `ros2 node info` show the node. Call once.
  void AnnounceRosNode(const std::string& node_name);

  /// `topic` is the wire name (use RosTopic for ROS 2 topics).
  template <class T>
  std::unique_ptr<Writer<T>> CreateWriter(const std::string& topic, const Qos& qos) {
    auto raw = CreateRawWriter(topic, msgs::MessageTypeOf<T>::kValue, qos);
    AddToRosNode(raw->guid(), /*writer=*/true);
    return std::make_unique<Writer<T>>(std::move(raw));
  }

  /// on_message runs on a backend thread for every sample received;
  /// on_error for a sample that could not be converted (it is dropped).
  template <class T>
  std::unique_ptr<Reader> CreateReader(const std::string& topic, const Qos& qos,
                                       std::function<void(const T&)> on_message,
                                       ErrorCallback on_error = {}) {
    return CreateReaderWithInfo<T>(
        topic, qos, [cb = std::move(on_message)](const T& m, const SampleInfo&) { cb(m); },
        std::move(on_error));
  }

  /// As CreateReader, with who sent each sample.
  template <class T>
  std::unique_ptr<Reader> CreateReaderWithInfo(
      const std::string& topic, const Qos& qos,
      std::function<void(const T&, const SampleInfo&)> on_message, ErrorCallback on_error = {}) {
    auto erased = [cb = std::move(on_message)](const void* m, const SampleInfo& info) {
      cb(*static_cast<const T*>(m), info);
    };
    auto raw = CreateRawReader(topic, msgs::MessageTypeOf<T>::kValue, qos, std::move(erased),
                               std::move(on_error));
    AddToRosNode(raw->guid(), /*writer=*/false);
    return std::make_unique<Reader>(std::move(raw));
  }

 protected:
  /// Throws std::runtime_error unless IsRosNamespace(ros_namespace).
  explicit Participant(const std::string& ros_namespace);

  /// A backend's destructor calls this first: the announcement's writer
  /// goes before the backend's entities.
  void CloseRosNode();

  virtual std::unique_ptr<RawWriter> CreateRawWriter(const std::string& topic,
                                                     msgs::MessageType type, const Qos& qos) = 0;
  virtual std::unique_ptr<RawReader> CreateRawReader(
      const std::string& topic, msgs::MessageType type, const Qos& qos,
      std::function<void(const void*, const SampleInfo&)> on_message, ErrorCallback on_error) = 0;

 private:
  /// Lists a new entity in the node and republishes the announcement.
  void AddToRosNode(const Guid& guid, bool writer);
  void PublishRosNode();  ///< with ros_node_mutex_ held

  const std::string ros_namespace_;
  std::mutex ros_node_mutex_;
  msgs::NodeEntitiesInfo ros_node_;  ///< entities are listed before the node is announced
  std::unique_ptr<RawWriter> ros_discovery_writer_;  ///< set by AnnounceRosNode
};

/// Creates the participant of the named backend. Throws std::runtime_error
/// with the reason (unknown backend, bad domain id, profile not found, ...).
std::unique_ptr<Participant> CreateParticipant(const ParticipantOptions& options);

}  // namespace sigmaplan::transport
