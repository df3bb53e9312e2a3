// A small vendor-neutral publish/subscribe layer: one participant per
// process, typed writers and readers of the domain messages (messages.h),
// named QoS profiles. Backends (Fast DDS, Cyclone DDS) implement the
// type-erased Participant; processes use only the typed templates below.
// Processes of either backend talk to each other (same type names, XCDR1,
// every QoS policy explicit).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "services/transport/messages.h"

namespace sigmaplan::transport {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

/// Every QoS policy the services set; all are set explicitly on both sides,
/// since vendor defaults differ (docs/DDS.md).
struct Qos {
  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  int depth{10};  ///< KEEP_LAST depth, > 0
};

/// rclcpp::QoS(10): what a ROS 2 node uses unless told otherwise.
inline constexpr Qos kRos2Default{Reliability::kReliable, Durability::kVolatile, 10};
/// rclcpp::SensorDataQoS(): best effort, keep last 5 (matches any writer).
inline constexpr Qos kSensorData{Reliability::kBestEffort, Durability::kVolatile, 5};
/// Planner <-> worker traffic: nothing may be lost within a period.
inline constexpr Qos kRollout{Reliability::kReliable, Durability::kVolatile, 32};

inline constexpr const char* kDefaultBackend = "fastdds";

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
};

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

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual bool Write(const void* domain_message) = 0;
  virtual int matched() const = 0;  ///< matched readers
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual int matched() const = 0;  ///< matched writers
};

/// A typed writer of domain messages of type T.
template <class T>
class Writer {
 public:
  explicit Writer(std::unique_ptr<RawWriter> raw) : raw_(std::move(raw)) {}
  /// False if the backend refused the sample (logged by the backend).
  bool Write(const T& message) { return raw_->Write(&message); }
  int matched() const { return raw_->matched(); }

 private:
  std::unique_ptr<RawWriter> raw_;
};

/// Keeps a subscription alive; callbacks run on the backend's thread.
class Reader {
 public:
  explicit Reader(std::unique_ptr<RawReader> raw) : raw_(std::move(raw)) {}
  int matched() const { return raw_->matched(); }

 private:
  std::unique_ptr<RawReader> raw_;
};

class Participant {
 public:
  virtual ~Participant() = default;

  /// `topic` is the wire name (use RosTopic for ROS 2 topics).
  template <class T>
  std::unique_ptr<Writer<T>> CreateWriter(const std::string& topic, const Qos& qos) {
    return std::make_unique<Writer<T>>(CreateRawWriter(topic, msgs::MessageTypeOf<T>::kValue, qos));
  }

  /// on_message runs on a backend thread for every sample received;
  /// on_error for a sample that could not be converted (it is dropped).
  template <class T>
  std::unique_ptr<Reader> CreateReader(const std::string& topic, const Qos& qos,
                                       std::function<void(const T&)> on_message,
                                       ErrorCallback on_error = {}) {
    auto erased = [cb = std::move(on_message)](const void* m) { cb(*static_cast<const T*>(m)); };
    return std::make_unique<Reader>(CreateRawReader(topic, msgs::MessageTypeOf<T>::kValue, qos,
                                                    std::move(erased), std::move(on_error)));
  }

 protected:
  virtual std::unique_ptr<RawWriter> CreateRawWriter(const std::string& topic,
                                                     msgs::MessageType type, const Qos& qos) = 0;
  virtual std::unique_ptr<RawReader> CreateRawReader(const std::string& topic,
                                                     msgs::MessageType type, const Qos& qos,
                                                     std::function<void(const void*)> on_message,
                                                     ErrorCallback on_error) = 0;
};

/// Creates the participant of the named backend. Throws std::runtime_error
/// with the reason (unknown backend, bad domain id, profile not found, ...).
std::unique_ptr<Participant> CreateParticipant(const ParticipantOptions& options);

}  // namespace sigmaplan::transport
