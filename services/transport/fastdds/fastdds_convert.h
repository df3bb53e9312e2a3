// Domain messages (messages.h) <-> the types fastddsgen generates from
// idl/dds. ToWire cannot fail; FromWire returns false with *error set when
// the wire form cannot be a valid domain message (e.g. a 2 x H sequence of
// odd length). Values (NaN, ranges) are checked by the services, not here.
#pragma once

#include <string>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "nav_msgs/msg/PathPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "services/transport/messages.h"
#include "sigmaplan_msgs/msg/AgentBeliefsPubSubTypes.h"
#include "sigmaplan_msgs/msg/AgentDetectionsPubSubTypes.h"
#include "sigmaplan_msgs/msg/AgentForecastPubSubTypes.h"
#include "sigmaplan_msgs/msg/AgentStatesPubSubTypes.h"
#include "sigmaplan_msgs/msg/EstimatorStatusPubSubTypes.h"
#include "sigmaplan_msgs/msg/PlanPubSubTypes.h"
#include "sigmaplan_msgs/msg/PlannerStatusPubSubTypes.h"
#include "sigmaplan_msgs/msg/RolloutCostsPubSubTypes.h"
#include "sigmaplan_msgs/msg/RolloutRequestPubSubTypes.h"
#include "sigmaplan_msgs/msg/WorkerStatusPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace sigmaplan::transport::fastdds {

/// Wire type and its type support for each domain type.
template <class Domain>
struct Wire;
#define SIGMAPLAN_WIRE(domain, pkg, wire)                             \
  template <>                                                         \
  struct Wire<msgs::domain> {                                         \
    using Type = ::pkg::msg::dds_::wire##_;                           \
    using PubSub = ::pkg::msg::dds_::wire##_PubSubType;               \
  };                                                                  \
  void ToWire(const msgs::domain& in, Wire<msgs::domain>::Type* out); \
  bool FromWire(const Wire<msgs::domain>::Type& in, msgs::domain* out, std::string* error);
SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_WIRE)
#undef SIGMAPLAN_WIRE

}  // namespace sigmaplan::transport::fastdds
