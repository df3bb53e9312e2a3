// What a participant may do on a secured domain: tries to create a writer
// of cmd_vel, goal_pose and detections and a reader of odom and beliefs as
// ROLE (its enclave in the keystore of ROS_SECURITY_KEYSTORE, or none when
// security is off for this process), waits, and prints one line per
// endpoint: "ENDPOINT refused" (not granted), or "ENDPOINT matched N"
// (created; N the peers matched). Exit 0; the test script judges the lines.
//   security_probe --config FILE --domain ID --role ROLE [--wait-ms MS]
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

namespace {

struct Probe {
  std::string name;
  std::function<int()> matched;  ///< empty: refused
};

template <class Make>
Probe Try(const std::string& name, Make make) {
  try {
    std::shared_ptr endpoint = make();  // kept alive by the probe
    return {name, [endpoint] { return endpoint->matched(); }};
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return {name, {}};
  }
}

}  // namespace

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(
      argc, argv, "security-probe", "Test tool: which endpoints a role may create and match.",
      {{"role", "ROLE", "the enclave's role (tracker, planner, ...)", "", true},
       {"wait-ms", "MS", "how long to wait for matches", "3000", false}},
      " --role tracker");
  const std::string role = args.flags.Get("role");
  Counters qos_events;  // of the participant (logged)
  auto participant = MakeParticipant(args.config, role, &qos_events);
  using transport::RosTopic;
  const transport::Qos q = transport::kRos2Default;
  std::vector<Probe> probes;
  probes.push_back(Try("writer cmd_vel", [&] {
    return participant->CreateWriter<msgs::Twist>(RosTopic(topics::kCmdVel), q);
  }));
  probes.push_back(Try("writer goal_pose", [&] {
    return participant->CreateWriter<msgs::PoseStamped>(RosTopic(topics::kGoalPose), q);
  }));
  probes.push_back(Try("writer detections", [&] {
    return participant->CreateWriter<msgs::AgentDetections>(RosTopic(topics::kDetections), q);
  }));
  probes.push_back(Try("reader odom", [&] {
    return participant->CreateReader<msgs::Odometry>(RosTopic(topics::kOdom), q,
                                                     [](const msgs::Odometry&) {});
  }));
  probes.push_back(Try("reader beliefs", [&] {
    return participant->CreateReader<msgs::AgentBeliefs>(RosTopic(topics::kBeliefs), q,
                                                         [](const msgs::AgentBeliefs&) {});
  }));
  std::this_thread::sleep_for(
      std::chrono::milliseconds(std::stoi(args.flags.Get("wait-ms", "3000"))));
  for (const Probe& p : probes) {
    if (p.matched) {
      std::cout << p.name << " matched " << p.matched() << "\n";
    } else {
      std::cout << p.name << " refused\n";
    }
  }
  return 0;
}
