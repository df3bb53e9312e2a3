// Domain messages (messages.h) <-> the C types idlc generates from idl/dds.
// ToWire fills a C sample whose strings and sequence buffers live in an
// Arena (alive until the sample is written; nothing is dds_alloc'ed, so
// nothing is freed through Cyclone). FromWire reads a (loaned) received
// sample and returns false with *error set when the wire form cannot be a
// valid domain message. Values (NaN, ranges) are checked by the services.
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "services/transport/messages.h"
#include "sigmaplan_msgs/msg/AgentBeliefs.h"
#include "sigmaplan_msgs/msg/AgentDetections.h"
#include "sigmaplan_msgs/msg/AgentForecast.h"
#include "sigmaplan_msgs/msg/AgentStates.h"
#include "sigmaplan_msgs/msg/EstimatorStatus.h"
#include "sigmaplan_msgs/msg/Plan.h"
#include "sigmaplan_msgs/msg/PlannerStatus.h"
#include "sigmaplan_msgs/msg/RolloutCosts.h"
#include "sigmaplan_msgs/msg/RolloutRequest.h"
#include "sigmaplan_msgs/msg/WorkerStatus.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace sigmaplan::transport::cyclonedds {

/// Owns the strings and arrays a C sample points into while it is written.
class Arena {
 public:
  /// n value-initialised (zero) elements; nullptr for n = 0.
  template <class T>
  T* Array(std::size_t n) {
    if (n == 0) return nullptr;
    T* p = new T[n]();
    blocks_.emplace_back(p, [](void* q) { delete[] static_cast<T*>(q); });
    return p;
  }
  char* String(const std::string& s) { return strings_.emplace_back(s).data(); }

 private:
  std::vector<std::unique_ptr<void, void (*)(void*)>> blocks_;
  std::deque<std::string> strings_;  // stable addresses
};

/// Wire type and topic descriptor for each domain type.
template <class Domain>
struct Wire;
#define SIGMAPLAN_WIRE(domain, pkg, wire)                                                   \
  template <>                                                                               \
  struct Wire<msgs::domain> {                                                               \
    using Type = pkg##_msg_dds__##wire##_;                                                  \
    static const dds_topic_descriptor_t* Descriptor() { return &pkg##_msg_dds__##wire##__desc; } \
  };                                                                                        \
  void ToWire(const msgs::domain& in, Wire<msgs::domain>::Type* out, Arena* arena);         \
  bool FromWire(const Wire<msgs::domain>::Type& in, msgs::domain* out, std::string* error);
SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_WIRE)
#undef SIGMAPLAN_WIRE

}  // namespace sigmaplan::transport::cyclonedds
