#include "services/bag/test/sample_messages.h"

#include <stdexcept>

#include "services/bag/codec.h"

namespace sigmaplan::bag::samples {
namespace {

using msgs::MessageType;

msgs::Header Head(std::int64_t stamp, const char* frame) { return {stamp, frame}; }

std::any Make(MessageType type, int r, std::int64_t stamp) {
  const double a = 0.25 * r + 0.125;
  switch (type) {
    case MessageType::kTwist: {
      msgs::Twist m;
      m.linear = {0.5 + a, -0.25 * r, 0.0};
      m.angular = {0.0, 0.0, 0.1 * r - 0.3};
      return m;
    }
    case MessageType::kOdometry: {
      msgs::Odometry m;
      m.header = Head(stamp, "odom");
      m.child_frame_id = "base_link";
      m.pose = {1.0 + a, -2.0 + 0.5 * a, 0.3 * r - 1.0};
      m.twist.linear = {0.4 + 0.01 * r, 0.0, 0.0};
      m.twist.angular = {0.0, 0.0, -0.2 + 0.02 * r};
      return m;
    }
    case MessageType::kPoseStamped: {
      msgs::PoseStamped m;
      m.header = Head(stamp, "map");
      m.pose = {10.0 - a, 3.5 + a, 0.7};
      return m;
    }
    case MessageType::kAgentDetections: {
      msgs::AgentDetections m;
      m.header = Head(stamp, "map");
      for (int k = 0; k < r % 4; ++k) {
        msgs::AgentDetection d;
        d.id = static_cast<std::uint32_t>(100 + k);
        d.position = {1.5 * k + a, -0.5 * k};
        d.has_covariance = k % 2 == 1;
        if (d.has_covariance) d.covariance << 0.04, 0.001, 0.001, 0.09;
        m.detections.push_back(d);
      }
      return m;
    }
    case MessageType::kAgentBeliefs: {
      msgs::AgentBeliefs m;
      m.header = Head(stamp, "map");
      m.detection_stamp_ns = stamp - 5'000'000;
      for (int k = 0; k < 1 + r % 3; ++k) {
        msgs::AgentBeliefMsg b;
        b.id = static_cast<std::uint32_t>(7 + k);
        b.position = {2.0 * k - a, 1.0 + a};
        b.velocity = {0.3, -0.1 * k};
        b.covariance << 0.1 + 0.01 * k, 0.02, 0.02, 0.2;
        b.last_seen_ns = stamp - 1'000'000 * k;
        m.agents.push_back(b);
      }
      return m;
    }
    case MessageType::kPlannerStatus: {
      msgs::PlannerStatus m;
      m.header = Head(stamp, "map");
      m.iteration = static_cast<std::uint32_t>(r);
      m.state = static_cast<std::uint8_t>(r % 4);
      m.reason = r % 4 == 2 ? "beliefs stale, 120 ms \"old\"" : "";
      m.detection_stamp_ns = stamp - 7'000'000;
      m.iteration_ns = 12'345'678 + r;
      m.samples = 2000;
      m.samples_local = 1000;
      m.samples_remote = 1000;
      m.missed_periods = static_cast<std::uint64_t>(r / 5);
      m.workers.push_back({"w1", r % 2 == 0, 10u + r, 9u + r, 1});
      m.counters.push_back({"rejected_beliefs", static_cast<std::uint64_t>(r)});
      return m;
    }
    case MessageType::kTfMessage: {
      msgs::TfMessage m;
      msgs::TransformStamped t;
      t.header = Head(stamp, "map");
      t.child_frame_id = "odom";
      t.transform = {3.0, -2.0, 0.5};
      m.transforms.push_back(t);
      return m;
    }
    case MessageType::kPath: {
      msgs::Path m;
      m.header = Head(stamp, "map");
      for (int k = 0; k < 3; ++k) {
        msgs::PoseStamped p;
        p.header = Head(stamp + k, "map");
        p.pose = {0.1 * k + a, 0.2 * k, 0.05 * k};
        m.poses.push_back(p);
      }
      return m;
    }
    case MessageType::kPlanMsg: {
      msgs::PlanMsg m;
      m.header = Head(stamp, "map");
      m.iteration = static_cast<std::uint32_t>(r);
      m.detection_stamp_ns = stamp - 3;
      m.dt = 0.05;
      m.robot_state = {a, -a, 0.25};
      m.controls.resize(2, 4);
      m.states.resize(3, 5);
      for (int c = 0; c < 4; ++c) m.controls.col(c) << 0.5 + 0.01 * c, -0.1 * c;
      for (int c = 0; c < 5; ++c) m.states.col(c) << 0.1 * c, 0.2 * c, 0.01 * c;
      m.min_cost = 12.5 + r;
      m.effective_samples = 321.5;
      return m;
    }
    case MessageType::kAgentStates: {
      msgs::AgentStates m;
      m.header = Head(stamp, "map");
      for (int k = 0; k < 2; ++k) {
        m.agents.push_back({static_cast<std::uint32_t>(k), {a + k, 2.0 - k}, {0.5, -0.5 * k}});
      }
      return m;
    }
    default:
      throw std::logic_error("no sample for this type");
  }
}

}  // namespace

const std::vector<TopicSpec>& SampleTopics() {
  static const std::vector<TopicSpec> kTopics = [] {
    std::vector<TopicSpec> out;
    for (const char* name : {"/cmd_vel", "/odom", "/goal_pose", "/sigmaplan/detections",
                             "/sigmaplan/beliefs", "/sigmaplan/planner_status", "/tf_static",
                             "/local_plan", "/sigmaplan/plan", "/sigmaplan/ground_truth"}) {
      for (const TopicSpec& spec : ProjectTopics()) {
        if (spec.name == name) out.push_back(spec);
      }
    }
    out.push_back({"/test/extra_twist", MessageType::kTwist, transport::kRos2Default});
    return out;
  }();
  return kTopics;
}

std::string SampleTopicList() {
  std::string out;
  for (const TopicSpec& t : SampleTopics()) {
    bool known = false;
    for (const TopicSpec& p : ProjectTopics()) known = known || p.name == t.name;
    out +=
        (out.empty() ? "" : ",") + t.name + (known ? "" : std::string(":") + RosTypeName(t.type));
  }
  return out;
}

std::vector<SampleMessage> SampleMessages(int rounds, std::int64_t start_ns,
                                          std::int64_t period_ns) {
  std::vector<SampleMessage> out;
  const auto& topics = SampleTopics();
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t t = 0; t < topics.size(); ++t) {
      SampleMessage m;
      m.topic = t;
      m.time_ns = start_ns + r * period_ns + static_cast<std::int64_t>(t);
      m.message = Make(topics[t].type, r, m.time_ns - 1'000'000);
      m.data = EncodeMessage(topics[t].type, m.message);
      std::string error;
      if (!DecodeMessage(topics[t].type, m.data, &m.message, &error)) {
        throw std::logic_error(std::string("a sample of ") + RosTypeName(topics[t].type) +
                               " does not decode: " + error);
      }
      out.push_back(std::move(m));
    }
  }
  return out;
}

void WriteSampleBag(const std::string& dir, int rounds, std::int64_t start_ns,
                    std::int64_t period_ns) {
  BagWriter writer(dir);
  std::vector<int> ids;
  for (const TopicSpec& t : SampleTopics()) {
    ids.push_back(
        writer.AddTopic({t.name, RosTypeName(t.type), "cdr", OfferedQosProfilesOf(t.qos)}));
  }
  for (const SampleMessage& m : SampleMessages(rounds, start_ns, period_ns)) {
    writer.Write({ids[m.topic], m.time_ns, m.data.data(), m.data.size()});
  }
  writer.Close();
}

}  // namespace sigmaplan::bag::samples
