// The project's topics with their types and the reader QoS that matches the
// services' writers (for sigmaplan-record), the ROS names of the domain
// types, and --topics lists ("/cmd_vel,/odom", "NAME:pkg/msg/Type").
#pragma once

#include <string>
#include <vector>

#include "services/transport/messages.h"
#include "services/transport/transport.h"

namespace sigmaplan::bag {

/// One topic to record or play: its ROS name ("/cmd_vel"), domain type and
/// the QoS of the reader (recording) or writer (playing).
struct TopicSpec {
  std::string name;
  msgs::MessageType type{msgs::MessageType::kTwist};
  transport::Qos qos;
};

/// Every topic the services write or read (docs/ROS2.md, "Topics, types and
/// QoS"), with a reliable reader QoS: every writer of the project is
/// reliable, /tf and /tf_static get tf2_ros's listener QoS (/tf_static
/// transient local, so the latched transforms arrive), the planner–worker
/// topics the rollout depth. ros_discovery_info is not a ROS topic and is
/// not listed.
const std::vector<TopicSpec>& ProjectTopics();

/// The ROS name of a domain type, e.g. "geometry_msgs/msg/Twist".
const char* RosTypeName(msgs::MessageType type);
/// The domain type of a ROS type name; false if it is none of the project's.
bool MessageTypeFromRosName(const std::string& ros_name, msgs::MessageType* type);
/// Every ROS type name of the project, comma-separated (for messages).
std::string KnownRosTypes();

/// "/name" for "name" or "/name"; throws tools::UsageError (naming `flag`)
/// unless it is a valid ROS 2 topic name (letters, digits, '_' and '/', no
/// empty or digit-led part).
std::string NormaliseTopicName(const std::string& name, const std::string& flag);

/// A --topics list: project topic names, or NAME:pkg/msg/Type for any
/// other topic of one of the project's types (read with rclcpp::QoS(10)).
/// Throws tools::UsageError naming `flag` and the item.
std::vector<TopicSpec> ParseTopicList(const std::string& text, const std::string& flag);

/// bag::QosProfile's fields for a transport QoS (keep last, rmw's numbers).
std::string OfferedQosProfilesOf(const transport::Qos& qos);

}  // namespace sigmaplan::bag
