// The backend-neutral parts of the transport that the backends use: the
// names of QoS events and policies, and a Participant's announcement as a
// ROS 2 node. Its own library, which every backend links (transport.cc,
// which links the backends, cannot be it).
#include <algorithm>
#include <cctype>
#include <iterator>
#include <stdexcept>

#include "services/transport/transport.h"

namespace sigmaplan::transport {

const char* QosEventName(QosEvent::Kind kind) {
  switch (kind) {
    case QosEvent::Kind::kOfferedIncompatibleQos:
      return "offered_incompatible_qos";
    case QosEvent::Kind::kRequestedIncompatibleQos:
      return "requested_incompatible_qos";
    case QosEvent::Kind::kLivelinessLost:
      return "liveliness_lost";
    case QosEvent::Kind::kLivelinessChanged:
      return "liveliness_changed";
    case QosEvent::Kind::kOfferedDeadlineMissed:
      return "offered_deadline_missed";
    case QosEvent::Kind::kRequestedDeadlineMissed:
      return "requested_deadline_missed";
  }
  return "qos_event";
}

std::string QosPolicyName(std::uint32_t id) {
  // DDS 1.4, 2.2.3 (QosPolicy ids), then the XTypes ones (23, 24).
  static const char* const kNames[] = {"INVALID",
                                       "USER_DATA",
                                       "DURABILITY",
                                       "PRESENTATION",
                                       "DEADLINE",
                                       "LATENCY_BUDGET",
                                       "OWNERSHIP",
                                       "OWNERSHIP_STRENGTH",
                                       "LIVELINESS",
                                       "TIME_BASED_FILTER",
                                       "PARTITION",
                                       "RELIABILITY",
                                       "DESTINATION_ORDER",
                                       "HISTORY",
                                       "RESOURCE_LIMITS",
                                       "ENTITY_FACTORY",
                                       "WRITER_DATA_LIFECYCLE",
                                       "READER_DATA_LIFECYCLE",
                                       "TOPIC_DATA",
                                       "GROUP_DATA",
                                       "TRANSPORT_PRIORITY",
                                       "LIFESPAN",
                                       "DURABILITY_SERVICE",
                                       "DATA_REPRESENTATION",
                                       "TYPE_CONSISTENCY_ENFORCEMENT"};
  if (id < std::size(kNames)) return kNames[id];
  return "policy " + std::to_string(id);
}

msgs::Gid GidOf(const Guid& guid) {
  msgs::Gid gid{};
  std::copy(guid.begin(), guid.end(), gid.begin());
  return gid;
}

bool IsRosNamespace(const std::string& ns) {
  if (ns == "/") return true;
  if (ns.size() < 2 || ns.front() != '/' || ns.back() == '/') return false;
  bool token_start = true;
  for (std::size_t i = 1; i < ns.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(ns[i]);
    if (c == '/') {
      if (token_start) return false;  // "//"
      token_start = true;
      continue;
    }
    if (!(std::isalnum(c) != 0 || c == '_') || (token_start && std::isdigit(c) != 0)) return false;
    token_start = false;
  }
  return true;
}

std::string ResolveRosName(const std::string& ns, const std::string& ros_name) {
  if (!ros_name.empty() && ros_name[0] == '/') return ros_name;
  return (ns == "/" ? std::string("/") : ns + "/") + ros_name;
}

Participant::Participant(const std::string& ros_namespace) : ros_namespace_(ros_namespace) {
  if (!IsRosNamespace(ros_namespace_)) {
    throw std::runtime_error("'" + ros_namespace_ +
                             "' is not a ROS 2 namespace (\"/\" or \"/name\", \"/a/b\": letters, "
                             "digits, '_', no token starting with a digit)");
  }
}

void Participant::AnnounceRosNode(const std::string& node_name) {
  // Outside the lock: making it must not list it (rmw does not list its own
  // discovery writer among a node's entities).
  auto writer = CreateRawWriter(kRosDiscoveryTopic, msgs::MessageType::kParticipantEntitiesInfo,
                                {Reliability::kReliable, Durability::kTransientLocal, 1});
  std::lock_guard<std::mutex> lock(ros_node_mutex_);
  if (ros_discovery_writer_ != nullptr) throw std::logic_error("AnnounceRosNode called twice");
  ros_discovery_writer_ = std::move(writer);
  ros_node_.node_namespace = ros_namespace_;
  ros_node_.node_name = node_name;
  PublishRosNode();
}

void Participant::AddToRosNode(const Guid& guid, bool writer) {
  std::lock_guard<std::mutex> lock(ros_node_mutex_);
  (writer ? ros_node_.writer_gids : ros_node_.reader_gids).push_back(GidOf(guid));
  PublishRosNode();
}

void Participant::PublishRosNode() {
  if (ros_discovery_writer_ == nullptr) return;
  const msgs::ParticipantEntitiesInfo info{GidOf(guid()), {ros_node_}};
  ros_discovery_writer_->Write(&info);
}

void Participant::CloseRosNode() {
  std::lock_guard<std::mutex> lock(ros_node_mutex_);
  ros_discovery_writer_.reset();
}

}  // namespace sigmaplan::transport
