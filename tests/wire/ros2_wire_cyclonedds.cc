// ros2_wire_cyclonedds: a fake ROS 2 node on the raw Cyclone DDS 0.10 C API
// (one participant with user_data "enclave=/;", topics rt/<name>, types
// <pkg>::msg::dds_::<Type>_ from tests/wire/humble/*.idl by `idlc -x final`,
// rclcpp::QoS(10) set explicitly). Loopback configuration given to
// dds_create_domain (docs/DDS.md): lo only, no multicast, peer 127.0.0.1.
// Graph mode: discovery from the built-in topics DCPSParticipant,
// DCPSPublication and DCPSSubscription, ros_discovery_info taken by a
// listener. Modes and checks: wire_node.h.
#include <dds/dds.h>

#include <algorithm>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "rmw_dds_common.h"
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

/// dds_guid_t.v is in the wire order already: prefix, then entity id.
Guid GuidFromCyclone(const dds_guid_t& g) {
  Guid out;
  std::copy(g.v, g.v + 16, out.bytes.begin());
  return out;
}

Gid GidFromWire(const rmw_dds_common_msg_dds__Gid_& g) {
  Gid out;
  std::copy(g.data, g.data + 24, out.begin());
  return out;
}

ParticipantEntitiesInfo InfoFromWire(const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_& w) {
  ParticipantEntitiesInfo m;
  m.gid = GidFromWire(w.gid);
  for (std::uint32_t i = 0; i < w.node_entities_info_seq._length; ++i) {
    const rmw_dds_common_msg_dds__NodeEntitiesInfo_& n = w.node_entities_info_seq._buffer[i];
    NodeEntitiesInfo out;
    out.node_namespace = n.node_namespace;  // string<256>: char[257], NUL-terminated
    out.node_name = n.node_name;
    for (std::uint32_t j = 0; j < n.reader_gid_seq._length; ++j) {
      out.reader_gid_seq.push_back(GidFromWire(n.reader_gid_seq._buffer[j]));
    }
    for (std::uint32_t j = 0; j < n.writer_gid_seq._length; ++j) {
      out.writer_gid_seq.push_back(GidFromWire(n.writer_gid_seq._buffer[j]));
    }
    m.node_entities_info_seq.push_back(std::move(out));
  }
  return m;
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
    } else if (options.mode == Mode::kGraph) {
      // As rmw's (rmw_dds_common): reliable, transient local (a
      // participant's last announcement reaches a later reader), keep last 1. Taken
      // by a listener as it arrives: keep last 1 on an unkeyed topic keeps
      // one sample of all writers together.
      dds_qos_t* q = dds_create_qos();
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_listener_t* listener = dds_create_listener(this);
      dds_lset_data_available(listener, &CycloneEndpoints::OnParticipantInfo);
      info_r_ = dds_create_reader(
          participant_,
          MakeTopic("ros_discovery_info", &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc),
          q, listener);
      dds_delete_listener(listener);
      dds_delete_qos(q);
      Check(info_r_, "dds_create_reader ros_discovery_info");
      participants_r_ = Check(
          dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
          "dds_create_reader DCPSParticipant");
      publications_r_ = Check(
          dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
          "dds_create_reader DCPSPublication");
      subscriptions_r_ = Check(
          dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
          "dds_create_reader DCPSSubscription");
      dds_guid_t own;
      Check(dds_get_guid(participant_, &own), "dds_get_guid");
      own_ = GuidFromCyclone(own);
    } else if (options.mode == Mode::kMap) {
      dds_qos_t* q = dds_create_qos();
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      map_r_ = dds_create_reader(
          participant_, MakeTopic("rt/map", &nav_msgs_msg_dds__OccupancyGrid__desc), q, nullptr);
      dds_delete_qos(q);
      Check(map_r_, "dds_create_reader rt/map");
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
  int MapMatched() override { return ReaderMatched(Need(map_r_, "map reader")); }

  bool TakeMap(OccupancyGrid* m) override {
    return Take<nav_msgs_msg_dds__OccupancyGrid_>(Need(map_r_, "map reader"), [&](const auto& w) {
      m->header = HeaderFromWire(w.header);
      m->map_load_time_ns = JoinStamp(w.info.map_load_time.sec, w.info.map_load_time.nanosec);
      m->resolution = w.info.resolution;
      m->width = w.info.width;
      m->height = w.info.height;
      const geometry_msgs_msg_dds__Pose_& p = w.info.origin;
      m->origin_position = {p.position.x, p.position.y, p.position.z};
      m->origin_orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
      m->data.assign(w.data._buffer, w.data._buffer + w.data._length);
    });
  }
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

  bool TakeParticipantInfo(ParticipantEntitiesInfo* m) override {
    Need(info_r_, "ros_discovery_info reader");
    std::lock_guard<std::mutex> lock(mutex_);
    if (!listener_error_.empty()) throw std::runtime_error(listener_error_);
    if (infos_.empty()) return false;
    *m = std::move(infos_.front());
    infos_.pop_front();
    return true;
  }

  // The built-in topics hold every entity known, this process's own too
  // (left out here); a disposed instance is one gone.
  Discovery Discovered() override {
    Need(info_r_, "ros_discovery_info reader");  // graph mode only
    TakeAll<dds_builtintopic_participant_t>(
        participants_r_, [&](const dds_builtintopic_participant_t& s, const dds_sample_info_t& i) {
          if (i.instance_state != DDS_IST_ALIVE) {
            participants_.erase(i.instance_handle);
          } else if (i.valid_data) {
            participants_[i.instance_handle] = GuidFromCyclone(s.key);
          }
        });
    for (const bool writer : {true, false}) {
      TakeAll<dds_builtintopic_endpoint_t>(
          writer ? publications_r_ : subscriptions_r_,
          [&](const dds_builtintopic_endpoint_t& s, const dds_sample_info_t& i) {
            const std::pair<bool, dds_instance_handle_t> key{writer, i.instance_handle};
            if (i.instance_state != DDS_IST_ALIVE) {
              endpoints_.erase(key);
            } else if (i.valid_data) {
              endpoints_[key] = {GuidFromCyclone(s.key), s.topic_name ? s.topic_name : "",
                                 s.type_name ? s.type_name : "", writer};
            }
          });
    }
    auto other = [&](const Guid& g) {
      return !std::equal(own_.bytes.begin(), own_.bytes.begin() + 12, g.bytes.begin());
    };
    Discovery d;
    for (const auto& [handle, guid] : participants_) {
      if (other(guid)) d.participants.push_back(guid);
    }
    for (const auto& [key, e] : endpoints_) {
      if (other(e.guid)) d.endpoints.push_back(e);
    }
    return d;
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

  /// On Cyclone's thread: every ros_discovery_info sample now, for the
  /// test's thread (no exception may leave a C callback).
  static void OnParticipantInfo(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneEndpoints*>(arg);
    try {
      ParticipantEntitiesInfo m;
      while (Take<rmw_dds_common_msg_dds__ParticipantEntitiesInfo_>(
          reader, [&](const auto& w) { m = InfoFromWire(w); })) {
        std::lock_guard<std::mutex> lock(self->mutex_);
        self->infos_.push_back(std::move(m));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->listener_error_ = std::string("ros_discovery_info listener: ") + e.what();
    }
  }

  /// Every sample waiting (loaned), valid or not, to `use`.
  template <class T, class Use>
  static void TakeAll(dds_entity_t reader, Use use) {
    constexpr int kBatch = 16;
    while (true) {
      void* samples[kBatch] = {};
      dds_sample_info_t info[kBatch];
      const dds_return_t n = dds_take(reader, samples, info, kBatch, kBatch);
      Check(n, "dds_take");
      for (int i = 0; i < n; ++i) use(*static_cast<const T*>(samples[i]), info[i]);
      if (n > 0) dds_return_loan(reader, samples, n);
      if (n < kBatch) return;
    }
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
  dds_entity_t cmd_vel_r_{0}, odom_r_{0}, map_r_{0};
  // Graph mode.
  dds_entity_t info_r_{0}, participants_r_{0}, publications_r_{0}, subscriptions_r_{0};
  Guid own_;
  std::map<dds_instance_handle_t, Guid> participants_;
  std::map<std::pair<bool, dds_instance_handle_t>, DiscoveredEndpoint>
      endpoints_;     ///< (writer?, handle)
  std::mutex mutex_;  ///< for the two below, filled by OnParticipantInfo
  std::deque<ParticipantEntitiesInfo> infos_;
  std::string listener_error_;
};

}  // namespace
}  // namespace sigmaplan::wire

int main(int argc, char** argv) {
  using namespace sigmaplan::wire;
  const Options options = ParseOptions(argc, argv, "ros2_wire_cyclonedds");
  std::cout << "ros2_wire_cyclonedds: Cyclone DDS, domain " << options.domain << ", mode "
            << ModeName(options.mode) << std::endl;
  try {
    CycloneEndpoints endpoints(options);
    return Run(options, &endpoints);
  } catch (const std::exception& e) {
    std::cout << "FAIL: " << e.what() << std::endl;
    return 1;
  }
}
