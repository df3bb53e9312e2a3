#include "services/bag/topics.h"

#include <cctype>

#include "services/bag/bag.h"
#include "services/nodes/node.h"
#include "services/tools/cli.h"

namespace sigmaplan::bag {
namespace {

using msgs::MessageType;
namespace topics = nodes::topics;

TopicSpec Spec(const char* ros_name, MessageType type,
               const transport::Qos& qos = transport::kRos2Default) {
  return {transport::ResolveRosName("/", ros_name), type, qos};
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(separator, begin);
    out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

}  // namespace

const std::vector<TopicSpec>& ProjectTopics() {
  static const std::vector<TopicSpec> kTopics = {
      Spec(topics::kCmdVel, MessageType::kTwist),
      Spec(topics::kOdom, MessageType::kOdometry),
      Spec(topics::kGoalPose, MessageType::kPoseStamped),
      Spec(topics::kGlobalPlan, MessageType::kPath),
      Spec(topics::kLocalPlan, MessageType::kPath),
      Spec(topics::kClock, MessageType::kClock),
      Spec(topics::kTf, MessageType::kTfMessage, nodes::kTfQos),
      Spec(topics::kTfStatic, MessageType::kTfMessage, nodes::kTfStaticReaderQos),
      Spec(topics::kMap, MessageType::kOccupancyGrid, nodes::kMapQos),
      Spec(topics::kDetections, MessageType::kAgentDetections),
      Spec(topics::kBeliefs, MessageType::kAgentBeliefs),
      Spec(topics::kEstimatorStatus, MessageType::kEstimatorStatus),
      Spec(topics::kRolloutRequest, MessageType::kRolloutRequest, transport::kRollout),
      Spec(topics::kRolloutCosts, MessageType::kRolloutCosts, transport::kRollout),
      Spec(topics::kWorkerStatus, MessageType::kWorkerStatus),
      Spec(topics::kPlan, MessageType::kPlanMsg),
      Spec(topics::kPlannerStatus, MessageType::kPlannerStatus),
      Spec(topics::kForecast, MessageType::kAgentForecast),
      Spec(topics::kForecastMarkers, MessageType::kMarkerArray),
      Spec(topics::kSampleMarkers, MessageType::kMarkerArray),
      Spec(topics::kGroundTruth, MessageType::kAgentStates),
  };
  return kTopics;
}

const char* RosTypeName(MessageType type) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case MessageType::k##domain:            \
    return msgs::MessageTypeOf<msgs::domain>::kRosName;
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  return "?";
}

bool MessageTypeFromRosName(const std::string& ros_name, MessageType* type) {
#define SIGMAPLAN_CASE(domain, pkg, wire)                        \
  if (ros_name == msgs::MessageTypeOf<msgs::domain>::kRosName) { \
    *type = MessageType::k##domain;                              \
    return true;                                                 \
  }
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  return false;
}

std::string KnownRosTypes() {
  std::string out;
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  out += (out.empty() ? "" : ", ") + std::string(msgs::MessageTypeOf<msgs::domain>::kRosName);
  SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  return out;
}

std::string NormaliseTopicName(const std::string& name, const std::string& flag) {
  const std::string full = !name.empty() && name[0] == '/' ? name : "/" + name;
  const auto bad = [&](const std::string& why) {
    throw tools::UsageError(flag + ": '" + name + "' is not a ROS 2 topic name (" + why + ")");
  };
  if (full.size() < 2) bad("empty");
  if (full.size() > 1024) bad("longer than 1024 characters");
  if (full.back() == '/') bad("ends with '/'");
  for (const std::string& part : Split(full.substr(1), '/')) {
    if (part.empty()) bad("an empty part between two '/'");
    if (std::isdigit(static_cast<unsigned char>(part[0])) != 0) bad("a part starts with a digit");
    for (const char c : part) {
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') {
        bad(std::string("the character '") + c + "'");
      }
    }
  }
  return full;
}

std::vector<TopicSpec> ParseTopicList(const std::string& text, const std::string& flag) {
  std::vector<TopicSpec> out;
  for (const std::string& item : Split(text, ',')) {
    if (item.empty()) throw tools::UsageError(flag + ": an empty topic in '" + text + "'");
    const std::size_t colon = item.find(':');
    const std::string name =
        NormaliseTopicName(colon == std::string::npos ? item : item.substr(0, colon), flag);
    const TopicSpec* known = nullptr;
    for (const TopicSpec& spec : ProjectTopics()) {
      if (spec.name == name) known = &spec;
    }
    TopicSpec spec;
    if (colon == std::string::npos) {
      if (known == nullptr) {
        throw tools::UsageError(flag + ": " + name +
                                " is not one of the project's topics; give its type as " + name +
                                ":pkg/msg/Type (one of: " + KnownRosTypes() + ")");
      }
      spec = *known;
    } else {
      const std::string type_name = item.substr(colon + 1);
      MessageType type{};
      if (!MessageTypeFromRosName(type_name, &type)) {
        throw tools::UsageError(flag + ": " + name + ": unknown type '" + type_name +
                                "' (one of: " + KnownRosTypes() + ")");
      }
      if (known != nullptr && known->type != type) {
        throw tools::UsageError(flag + ": " + name + " is " + RosTypeName(known->type) + ", not " +
                                type_name);
      }
      spec = known != nullptr ? *known : TopicSpec{name, type, transport::kRos2Default};
    }
    for (const TopicSpec& other : out) {
      if (other.name == spec.name) throw tools::UsageError(flag + ": " + name + " listed twice");
    }
    out.push_back(spec);
  }
  return out;
}

std::string OfferedQosProfilesOf(const transport::Qos& qos) {
  QosProfile p;
  p.history = 1;  // keep last
  p.depth = qos.depth;
  p.reliability =
      qos.reliability == transport::Reliability::kReliable ? kRmwReliable : kRmwBestEffort;
  p.durability =
      qos.durability == transport::Durability::kTransientLocal ? kRmwTransientLocal : kRmwVolatile;
  return OfferedQosProfiles({p});
}

}  // namespace sigmaplan::bag
