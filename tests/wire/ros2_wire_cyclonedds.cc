// ros2_wire_cyclonedds: a fake ROS 2 node on the raw Cyclone DDS 0.10 C API
// (one participant with user_data "enclave=/;", topics rt/<name>, types
// <pkg>::msg::dds_::<Type>_ from tests/wire/humble/*.idl by `idlc -x final`,
// rclcpp::QoS(10) set explicitly). Loopback configuration given to
// dds_create_domain (docs/DDS.md): lo only, no multicast, peer 127.0.0.1.
// Modes and checks: wire_node.h.
#include <dds/dds.h>

#include <iostream>
#include <stdexcept>
#include <string>

#include "ros2_humble.h"
#include "sigmaplan_detections.h"
#include "tests/wire/wire_node.h"

namespace sigmaplan::wire {
namespace {

constexpr const char* kLoopbackConfig =
    "<CycloneDDS><Domain Id=\"any\">"
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

dds_entity_t Check(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("Cyclone DDS: " + what + ": " + dds_strretcode(e));
  return e;
}

void StampToWire(std::int64_t ns, builtin_interfaces_msg_dds__Time_* t) {
  SplitStamp(ns, &t->sec, &t->nanosec);
}

/// `frame` must outlive the write.
void HeaderToWire(const Header& in, std_msgs_msg_dds__Header_* out) {
  StampToWire(in.stamp_ns, &out->stamp);
  out->frame_id = const_cast<char*>(in.frame_id.c_str());
}

Header HeaderFromWire(const std_msgs_msg_dds__Header_& in) {
  return {JoinStamp(in.stamp.sec, in.stamp.nanosec), in.frame_id ? in.frame_id : ""};
}

// Every field by name, never by position (aggregate initialisation): the
// IDL's field order is what the test checks.
void Vec3ToWire(const Vec3& v, geometry_msgs_msg_dds__Vector3_* out) {
  out->x = v.x;
  out->y = v.y;
  out->z = v.z;
}
Vec3 Vec3FromWire(const geometry_msgs_msg_dds__Vector3_& v) {
  Vec3 out;
  out.x = v.x;
  out.y = v.y;
  out.z = v.z;
  return out;
}

void PoseToWire(const Vec3& p, const Quat& q, geometry_msgs_msg_dds__Pose_* out) {
  out->position.x = p.x;
  out->position.y = p.y;
  out->position.z = p.z;
  out->orientation.x = q.x;
  out->orientation.y = q.y;
  out->orientation.z = q.z;
  out->orientation.w = q.w;
}

void TwistToWire(const Vec3& linear, const Vec3& angular, geometry_msgs_msg_dds__Twist_* out) {
  Vec3ToWire(linear, &out->linear);
  Vec3ToWire(angular, &out->angular);
}

class CycloneEndpoints : public Endpoints {
 public:
  explicit CycloneEndpoints(const Options& options) {
    domain_ = Check(dds_create_domain(static_cast<dds_domainid_t>(options.domain), kLoopbackConfig),
                    "dds_create_domain " + std::to_string(options.domain));
    dds_qos_t* pq = dds_create_qos();
    const std::string user_data = kRosUserData;
    dds_qset_userdata(pq, user_data.data(), user_data.size());
    dds_qset_entity_name(pq, "ros2_wire_cyclonedds");
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(options.domain), pq, nullptr);
    dds_delete_qos(pq);
    Check(participant_, "dds_create_participant");
    // rclcpp::QoS(10): reliable (max blocking 100 ms), volatile, keep last
    // 10; the rest default (infinite deadline and lifespan, automatic
    // liveliness).
    qos_ = dds_create_qos();
    dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, kRosHistoryDepth);
    if (options.mode == Mode::kSim) {
      cmd_vel_w_ = Writer("rt/cmd_vel", &geometry_msgs_msg_dds__Twist__desc);
      odom_r_ = Reader("rt/odom", &nav_msgs_msg_dds__Odometry__desc);
    } else {
      odom_w_ = Writer("rt/odom", &nav_msgs_msg_dds__Odometry__desc);
      goal_w_ = Writer("rt/goal_pose", &geometry_msgs_msg_dds__PoseStamped__desc);
      detections_w_ =
          Writer("rt/sigmaplan/detections", &sigmaplan_msgs_msg_dds__AgentDetections__desc);
      cmd_vel_r_ = Reader("rt/cmd_vel", &geometry_msgs_msg_dds__Twist__desc);
    }
  }

  ~CycloneEndpoints() override {
    if (qos_) dds_delete_qos(qos_);
    if (participant_ > 0) dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }

  int CmdVelMatched() override {
    return cmd_vel_w_ ? WriterMatched(cmd_vel_w_)
                      : ReaderMatched(Need(cmd_vel_r_, "cmd_vel reader"));
  }
  int OdomMatched() override {
    return odom_r_ ? ReaderMatched(odom_r_) : WriterMatched(Need(odom_w_, "odom writer"));
  }
  int GoalMatched() override { return WriterMatched(Need(goal_w_, "goal_pose writer")); }
  int DetectionsMatched() override {
    return WriterMatched(Need(detections_w_, "detections writer"));
  }

  void WriteCmdVel(const Twist& m) override {
    geometry_msgs_msg_dds__Twist_ w{};
    TwistToWire(m.linear, m.angular, &w);
    Check(dds_write(Need(cmd_vel_w_, "cmd_vel writer"), &w), "write cmd_vel");
  }

  void WriteOdom(const Odom& m) override {
    nav_msgs_msg_dds__Odometry_ w{};  // covariances stay zero
    HeaderToWire(m.header, &w.header);
    w.child_frame_id = const_cast<char*>(m.child_frame_id.c_str());
    PoseToWire(m.position, m.orientation, &w.pose.pose);
    TwistToWire(m.linear, m.angular, &w.twist.twist);
    Check(dds_write(Need(odom_w_, "odom writer"), &w), "write odom");
  }

  void WriteGoal(const PoseStamped& m) override {
    geometry_msgs_msg_dds__PoseStamped_ w{};
    HeaderToWire(m.header, &w.header);
    PoseToWire(m.position, m.orientation, &w.pose);
    Check(dds_write(Need(goal_w_, "goal_pose writer"), &w), "write goal_pose");
  }

  void WriteNoDetections(const Header& h) override {
    sigmaplan_msgs_msg_dds__AgentDetections_ w{};  // an empty sequence
    HeaderToWire(h, &w.header);
    Check(dds_write(Need(detections_w_, "detections writer"), &w), "write detections");
  }

  bool TakeOdom(Odom* m) override {
    return Take<nav_msgs_msg_dds__Odometry_>(Need(odom_r_, "odom reader"), [&](const auto& w) {
      m->header = HeaderFromWire(w.header);
      m->child_frame_id = w.child_frame_id ? w.child_frame_id : "";
      const geometry_msgs_msg_dds__Pose_& p = w.pose.pose;
      m->position.x = p.position.x;
      m->position.y = p.position.y;
      m->position.z = p.position.z;
      m->orientation.x = p.orientation.x;
      m->orientation.y = p.orientation.y;
      m->orientation.z = p.orientation.z;
      m->orientation.w = p.orientation.w;
      m->linear = Vec3FromWire(w.twist.twist.linear);
      m->angular = Vec3FromWire(w.twist.twist.angular);
    });
  }

  bool TakeCmdVel(Twist* m) override {
    return Take<geometry_msgs_msg_dds__Twist_>(Need(cmd_vel_r_, "cmd_vel reader"),
                                               [&](const auto& w) {
                                                 m->linear = Vec3FromWire(w.linear);
                                                 m->angular = Vec3FromWire(w.angular);
                                               });
  }

 private:
  static dds_entity_t Need(dds_entity_t endpoint, const char* what) {
    if (endpoint <= 0) throw std::logic_error(std::string("no ") + what + " in this mode");
    return endpoint;
  }

  dds_entity_t MakeTopic(const std::string& name, const dds_topic_descriptor_t* type) {
    std::cout << "topic " << name << " type " << type->m_typename << "\n";
    return Check(dds_create_topic(participant_, type, name.c_str(), nullptr, nullptr),
                 "dds_create_topic " + name);
  }

  dds_entity_t Writer(const std::string& name, const dds_topic_descriptor_t* type) {
    return Check(dds_create_writer(participant_, MakeTopic(name, type), qos_, nullptr),
                 "dds_create_writer " + name);
  }

  dds_entity_t Reader(const std::string& name, const dds_topic_descriptor_t* type) {
    return Check(dds_create_reader(participant_, MakeTopic(name, type), qos_, nullptr),
                 "dds_create_reader " + name);
  }

  static int WriterMatched(dds_entity_t w) {
    dds_publication_matched_status_t s{};
    Check(dds_get_publication_matched_status(w, &s), "publication matched status");
    return static_cast<int>(s.current_count);
  }
  static int ReaderMatched(dds_entity_t r) {
    dds_subscription_matched_status_t s{};
    Check(dds_get_subscription_matched_status(r, &s), "subscription matched status");
    return static_cast<int>(s.current_count);
  }

  /// The next valid sample (loaned) to `use`; false when none is waiting.
  template <class T, class Use>
  static bool Take(dds_entity_t reader, Use use) {
    while (true) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info[1];
      const dds_return_t n = dds_take(reader, samples, info, 1, 1);
      Check(n, "dds_take");
      if (n == 0) return false;
      const bool valid = info[0].valid_data;
      if (valid) use(*static_cast<const T*>(samples[0]));
      dds_return_loan(reader, samples, n);
      if (valid) return true;
    }
  }

  dds_entity_t domain_{0};
  dds_entity_t participant_{0};
  dds_qos_t* qos_{nullptr};
  dds_entity_t cmd_vel_w_{0}, odom_w_{0}, goal_w_{0}, detections_w_{0};
  dds_entity_t cmd_vel_r_{0}, odom_r_{0};
};

}  // namespace
}  // namespace sigmaplan::wire

int main(int argc, char** argv) {
  using namespace sigmaplan::wire;
  const Options options = ParseOptions(argc, argv, "ros2_wire_cyclonedds");
  std::cout << "ros2_wire_cyclonedds: Cyclone DDS, domain " << options.domain << ", mode "
            << (options.mode == Mode::kSim ? "sim" : "planner") << std::endl;
  try {
    CycloneEndpoints endpoints(options);
    return Run(options, &endpoints);
  } catch (const std::exception& e) {
    std::cout << "FAIL: " << e.what() << std::endl;
    return 1;
  }
}
