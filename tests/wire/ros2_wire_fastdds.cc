// ros2_wire_fastdds: a fake ROS 2 node on the raw Fast DDS 2.9 API (one
// participant with user_data "enclave=/;", topics rt/<name>, types
// <pkg>::msg::dds_::<Type>_ from tests/wire/humble/*.idl by fastddsgen,
// rclcpp::QoS(10) set explicitly). UDPv4 on 127.0.0.1 only, initial peer
// 127.0.0.1 (docs/DDS.md, loopback). Graph mode: a DomainParticipantListener
// for discovery, ros_discovery_info taken by a DataReaderListener. Modes and
// checks: wire_node.h.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "rmw_dds_commonPubSubTypes.h"
#include "ros2_humblePubSubTypes.h"
#include "sigmaplan_detectionsPubSubTypes.h"
#include "tests/wire/wire_node.h"

namespace sigmaplan::wire {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
namespace gm = geometry_msgs::msg::dds_;
namespace rdc = rmw_dds_common::msg::dds_;
namespace rtps = eprosima::fastrtps::rtps;

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("Fast DDS: " + what);
}

template <class WireTime>
void StampToWire(std::int64_t ns, WireTime* t) {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  SplitStamp(ns, &sec, &nanosec);
  t->sec(sec);
  t->nanosec(nanosec);
}

template <class WireHeader>
void HeaderToWire(const Header& in, WireHeader* out) {
  StampToWire(in.stamp_ns, &out->stamp());
  out->frame_id(in.frame_id);
}

template <class WireHeader>
Header HeaderFromWire(const WireHeader& in) {
  return {JoinStamp(in.stamp().sec(), in.stamp().nanosec()), in.frame_id()};
}

void Vec3ToWire(const Vec3& v, gm::Vector3_* out) {
  out->x(v.x);
  out->y(v.y);
  out->z(v.z);
}
Vec3 Vec3FromWire(const gm::Vector3_& v) { return {v.x(), v.y(), v.z()}; }

void PoseToWire(const Vec3& p, const Quat& q, gm::Pose_* out) {
  out->position().x(p.x);
  out->position().y(p.y);
  out->position().z(p.z);
  out->orientation().x(q.x);
  out->orientation().y(q.y);
  out->orientation().z(q.z);
  out->orientation().w(q.w);
}

/// guidPrefix.value[12] then entityId.value[4]: the wire order.
Guid GuidFromFast(const rtps::GUID_t& g) {
  Guid out;
  std::copy(g.guidPrefix.value, g.guidPrefix.value + 12, out.bytes.begin());
  std::copy(g.entityId.value, g.entityId.value + 4, out.bytes.begin() + 12);
  return out;
}

ParticipantEntitiesInfo InfoFromWire(const rdc::ParticipantEntitiesInfo_& w) {
  ParticipantEntitiesInfo m;
  m.gid = w.gid().data();
  for (const rdc::NodeEntitiesInfo_& n : w.node_entities_info_seq()) {
    NodeEntitiesInfo out;
    out.node_namespace = n.node_namespace().to_string();
    out.node_name = n.node_name().to_string();
    for (const rdc::Gid_& g : n.reader_gid_seq()) out.reader_gid_seq.push_back(g.data());
    for (const rdc::Gid_& g : n.writer_gid_seq()) out.writer_gid_seq.push_back(g.data());
    m.node_entities_info_seq.push_back(std::move(out));
  }
  return m;
}

/// Graph mode: what Fast DDS's threads report, for the test's thread.
/// Discovery from the participant's listener; ros_discovery_info taken the
/// moment it arrives (its reader keeps only the last sample of all writers).
class GraphListener : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const Guid guid = GuidFromFast(info.info.m_guid);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      participants_.erase(guid);
      // Its endpoints go with it, whether or not Fast DDS reports each.
      for (auto it = endpoints_.begin(); it != endpoints_.end();) {
        it = std::equal(guid.bytes.begin(), guid.bytes.begin() + 12, it->first.bytes.begin())
                 ? endpoints_.erase(it)
                 : std::next(it);
      }
    } else {
      participants_.insert(guid);
    }
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    Endpoint(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(),
             true, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    Endpoint(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(),
             false, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }

  void on_data_available(dds::DataReader* reader) override {
    rdc::ParticipantEntitiesInfo_ w;
    dds::SampleInfo si;
    while (reader->take_next_sample(&w, &si) == ReturnCode_t::RETCODE_OK) {
      if (!si.valid_data) continue;
      ParticipantEntitiesInfo m = InfoFromWire(w);
      std::lock_guard<std::mutex> lock(mutex_);
      infos_.push_back(std::move(m));
    }
  }

  bool TakeInfo(ParticipantEntitiesInfo* m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (infos_.empty()) return false;
    *m = std::move(infos_.front());
    infos_.pop_front();
    return true;
  }

  /// Without the entities of the participant `own` (this process).
  Discovery Snapshot(const Guid& own) {
    auto other = [&](const Guid& g) {
      return !std::equal(own.bytes.begin(), own.bytes.begin() + 12, g.bytes.begin());
    };
    Discovery d;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Guid& guid : participants_) {
      if (other(guid)) d.participants.push_back(guid);
    }
    for (const auto& [guid, e] : endpoints_) {
      if (other(guid)) d.endpoints.push_back(e);
    }
    return d;
  }

 private:
  void Endpoint(const rtps::GUID_t& g, std::string topic, std::string type, bool writer,
                bool removed) {
    const Guid guid = GuidFromFast(g);
    std::lock_guard<std::mutex> lock(mutex_);
    if (removed) {
      endpoints_.erase(guid);
    } else {
      endpoints_[guid] = {guid, std::move(topic), std::move(type), writer};
    }
  }

  std::mutex mutex_;
  std::set<Guid> participants_;
  std::map<Guid, DiscoveredEndpoint> endpoints_;
  std::deque<ParticipantEntitiesInfo> infos_;
};

/// One topic: its type registered, a writer or a reader with rclcpp::QoS(10).
class FastDdsEndpoints : public Endpoints {
 public:
  explicit FastDdsEndpoints(const Options& options) {
    dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
    qos.name("ros2_wire_fastdds");
    const std::string user_data = kRosUserData;
    qos.user_data().data_vec(
        std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
    // Loopback only: UDPv4 on 127.0.0.1, discovery by the initial peer
    // 127.0.0.1 without a port (participant ids 0..31 of the domain).
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = 32;
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    // Graph mode: a listener for the discovery callbacks only
    // (StatusMask::none(): no entity's status goes up to it).
    participant_ =
        options.mode == Mode::kGraph
            ? factory->create_participant(options.domain, qos, &graph_, dds::StatusMask::none())
            : factory->create_participant(options.domain, qos);
    Check(participant_ != nullptr,
          "create_participant failed on domain " + std::to_string(options.domain));
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    Check(publisher_ && subscriber_, "create_publisher/subscriber failed");
    if (options.mode == Mode::kSim) {
      cmd_vel_w_ = Writer("rt/cmd_vel", new gm::Twist_PubSubType());
      odom_r_ = Reader("rt/odom", new nav_msgs::msg::dds_::Odometry_PubSubType());
    } else if (options.mode == Mode::kGraph) {
      // As rmw's (rmw_dds_common): reliable, transient local (a
      // participant's last announcement reaches a later reader), keep last 1.
      dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
      q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      info_r_ = subscriber_->create_datareader(
          MakeTopic("ros_discovery_info", new rdc::ParticipantEntitiesInfo_PubSubType()), q,
          &graph_, dds::StatusMask::data_available());
      Check(info_r_ != nullptr, "create_datareader ros_discovery_info");
    } else if (options.mode == Mode::kMap) {
      dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
      q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      map_r_ = subscriber_->create_datareader(
          MakeTopic("rt/map", new nav_msgs::msg::dds_::OccupancyGrid_PubSubType()), q);
      Check(map_r_ != nullptr, "create_datareader rt/map");
    } else {
      odom_w_ = Writer("rt/odom", new nav_msgs::msg::dds_::Odometry_PubSubType());
      goal_w_ = Writer("rt/goal_pose", new gm::PoseStamped_PubSubType());
      detections_w_ = Writer("rt/sigmaplan/detections",
                             new sigmaplan_msgs::msg::dds_::AgentDetections_PubSubType());
      cmd_vel_r_ = Reader("rt/cmd_vel", new gm::Twist_PubSubType());
    }
  }

  ~FastDdsEndpoints() override {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  int CmdVelMatched() override {
    return cmd_vel_w_ ? Matched(cmd_vel_w_) : Matched(Need(cmd_vel_r_, "cmd_vel reader"));
  }
  int OdomMatched() override {
    return odom_r_ ? Matched(odom_r_) : Matched(Need(odom_w_, "odom writer"));
  }
  int GoalMatched() override { return Matched(Need(goal_w_, "goal_pose writer")); }
  int DetectionsMatched() override { return Matched(Need(detections_w_, "detections writer")); }

  void WriteCmdVel(const Twist& m) override {
    gm::Twist_ w;
    Vec3ToWire(m.linear, &w.linear());
    Vec3ToWire(m.angular, &w.angular());
    Check(Need(cmd_vel_w_, "cmd_vel writer")->write(&w), "write cmd_vel");
  }

  void WriteOdom(const Odom& m) override {
    nav_msgs::msg::dds_::Odometry_ w;  // covariances stay zero
    HeaderToWire(m.header, &w.header());
    w.child_frame_id(m.child_frame_id);
    PoseToWire(m.position, m.orientation, &w.pose().pose());
    Vec3ToWire(m.linear, &w.twist().twist().linear());
    Vec3ToWire(m.angular, &w.twist().twist().angular());
    Check(Need(odom_w_, "odom writer")->write(&w), "write odom");
  }

  void WriteGoal(const PoseStamped& m) override {
    gm::PoseStamped_ w;
    HeaderToWire(m.header, &w.header());
    PoseToWire(m.position, m.orientation, &w.pose());
    Check(Need(goal_w_, "goal_pose writer")->write(&w), "write goal_pose");
  }

  void WriteNoDetections(const Header& h) override {
    sigmaplan_msgs::msg::dds_::AgentDetections_ w;
    HeaderToWire(h, &w.header());
    Check(Need(detections_w_, "detections writer")->write(&w), "write detections");
  }

  bool TakeOdom(Odom* m) override {
    nav_msgs::msg::dds_::Odometry_ w;
    if (!Take(Need(odom_r_, "odom reader"), &w)) return false;
    m->header = HeaderFromWire(w.header());
    m->child_frame_id = w.child_frame_id();
    const gm::Pose_& p = w.pose().pose();
    m->position = {p.position().x(), p.position().y(), p.position().z()};
    m->orientation = {p.orientation().x(), p.orientation().y(), p.orientation().z(),
                      p.orientation().w()};
    m->linear = Vec3FromWire(w.twist().twist().linear());
    m->angular = Vec3FromWire(w.twist().twist().angular());
    return true;
  }

  bool TakeCmdVel(Twist* m) override {
    gm::Twist_ w;
    if (!Take(Need(cmd_vel_r_, "cmd_vel reader"), &w)) return false;
    *m = {Vec3FromWire(w.linear()), Vec3FromWire(w.angular())};
    return true;
  }

  int MapMatched() override { return Matched(Need(map_r_, "map reader")); }

  bool TakeMap(OccupancyGrid* m) override {
    nav_msgs::msg::dds_::OccupancyGrid_ w;
    if (!Take(Need(map_r_, "map reader"), &w)) return false;
    m->header = HeaderFromWire(w.header());
    m->map_load_time_ns =
        JoinStamp(w.info().map_load_time().sec(), w.info().map_load_time().nanosec());
    m->resolution = w.info().resolution();
    m->width = w.info().width();
    m->height = w.info().height();
    const gm::Pose_& p = w.info().origin();
    m->origin_position = {p.position().x(), p.position().y(), p.position().z()};
    m->origin_orientation = {p.orientation().x(), p.orientation().y(), p.orientation().z(),
                             p.orientation().w()};
    m->data = w.data();
    return true;
  }

  bool TakeParticipantInfo(ParticipantEntitiesInfo* m) override {
    Need(info_r_, "ros_discovery_info reader");
    return graph_.TakeInfo(m);
  }

  Discovery Discovered() override {
    Need(info_r_, "ros_discovery_info reader");  // graph mode only
    return graph_.Snapshot(GuidFromFast(participant_->guid()));
  }

 private:
  template <class T>
  static T* Need(T* endpoint, const char* what) {
    if (endpoint == nullptr) throw std::logic_error(std::string("no ") + what + " in this mode");
    return endpoint;
  }

  dds::Topic* MakeTopic(const std::string& name, dds::TopicDataType* type) {
    dds::TypeSupport support(type);
    Check(support.register_type(participant_) == ReturnCode_t::RETCODE_OK,
          "register_type " + support.get_type_name());
    dds::Topic* topic =
        participant_->create_topic(name, support.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    Check(topic != nullptr, "create_topic " + name);
    std::cout << "topic " << name << " type " << support.get_type_name() << "\n";
    return topic;
  }

  // rclcpp::QoS(10): reliable, volatile, keep last 10 (the rest default:
  // infinite deadline and lifespan, automatic liveliness).
  template <class Qos>
  static void Ros2Default(Qos* q) {
    q->reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    q->durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q->history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q->history().depth = kRosHistoryDepth;
  }

  dds::DataWriter* Writer(const std::string& name, dds::TopicDataType* type) {
    dds::Topic* topic = MakeTopic(name, type);
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    Ros2Default(&q);
    dds::DataWriter* w = publisher_->create_datawriter(topic, q);
    Check(w != nullptr, "create_datawriter " + name);
    return w;
  }

  dds::DataReader* Reader(const std::string& name, dds::TopicDataType* type) {
    dds::Topic* topic = MakeTopic(name, type);
    dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
    Ros2Default(&q);
    dds::DataReader* r = subscriber_->create_datareader(topic, q);
    Check(r != nullptr, "create_datareader " + name);
    return r;
  }

  static int Matched(dds::DataWriter* w) {
    dds::PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    return s.current_count;
  }
  static int Matched(dds::DataReader* r) {
    dds::SubscriptionMatchedStatus s;
    r->get_subscription_matched_status(s);
    return s.current_count;
  }

  template <class T>
  static bool Take(dds::DataReader* r, T* sample) {
    dds::SampleInfo info;
    while (r->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }

  GraphListener graph_;  // outlives the participant (deleted in the destructor's body)
  dds::DomainParticipant* participant_{nullptr};
  dds::Publisher* publisher_{nullptr};
  dds::Subscriber* subscriber_{nullptr};
  dds::DataWriter* cmd_vel_w_{nullptr};
  dds::DataWriter* odom_w_{nullptr};
  dds::DataWriter* goal_w_{nullptr};
  dds::DataWriter* detections_w_{nullptr};
  dds::DataReader* cmd_vel_r_{nullptr};
  dds::DataReader* odom_r_{nullptr};
  dds::DataReader* map_r_{nullptr};
  dds::DataReader* info_r_{nullptr};
};

}  // namespace
}  // namespace sigmaplan::wire

int main(int argc, char** argv) {
  using namespace sigmaplan::wire;
  const Options options = ParseOptions(argc, argv, "ros2_wire_fastdds");
  std::cout << "ros2_wire_fastdds: Fast DDS, domain " << options.domain << ", mode "
            << ModeName(options.mode) << std::endl;
  try {
    FastDdsEndpoints endpoints(options);
    return Run(options, &endpoints);
  } catch (const std::exception& e) {
    std::cout << "FAIL: " << e.what() << std::endl;
    return 1;
  }
}
