// Floods a running pipeline with samples far larger than any real one: a
// global `plan` (nav_msgs/Path) of --poses poses and a detections batch of
// --detections people, every --period-ms for --seconds. With Fast DDS both are
// above their type's msgs::MaxSampleBytes and must be refused before they
// are deserialised; the tool prints what the planner and the estimator
// counted (rejected_malformed:<topic>, global_paths). With --valid the plans are within
// the ceiling and well formed, every pose at the scenario's goal, so the
// planner takes each one whole (the goal it already has): what a large
// sample costs the other topics. Exit 0 once the flood is over.
//   flood --config FILE --domain ID [--backend NAME] [--seconds S]
//         [--poses N] [--detections N] [--period-ms MS] [--valid]
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args =
      ParseNodeArgs(argc, argv, "flood", "Test tool: samples far larger than any real one.",
                    {{"seconds", "S", "how long to flood", "10"},
                     {"poses", "N", "poses of each global plan (0: none)", "300000"},
                     {"detections", "N", "people of each detections batch (0: none)", "100000"},
                     {"period-ms", "MS", "between two rounds", "500"},
                     {"valid", "", "well-formed plans ending at the scenario's goal", ""}});
  const double seconds = std::stod(args.flags.Get("seconds", "10"));
  const long poses = std::stol(args.flags.Get("poses", "300000"));
  const long people = std::stol(args.flags.Get("detections", "100000"));
  const long period_ms = std::stol(args.flags.Get("period-ms", "500"));
  Counters qos_events;  // of the participant (logged)
  auto participant = MakeParticipant(args.config, "flood", &qos_events);
  auto path_writer = participant->CreateWriter<msgs::Path>(transport::RosTopic(topics::kGlobalPlan),
                                                           transport::kRos2Default);
  // Reliable: it matches the estimator's reader, reliable or best effort.
  auto detections_writer = participant->CreateWriter<msgs::AgentDetections>(
      transport::RosTopic(topics::kDetections), transport::kRos2Default);
  std::mutex mutex;
  std::map<std::string, std::uint64_t> counted;  // "planner rejected_malformed:plan" -> n
  auto keep = [&](const std::string& who, const std::vector<msgs::Counter>& counters) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const msgs::Counter& c : counters) {
      if (c.name.rfind("rejected_malformed", 0) == 0 || c.name == "global_paths") {
        counted[who + " " + c.name] = c.count;
      }
    }
  };
  auto planner = participant->CreateReader<msgs::PlannerStatus>(
      transport::RosTopic(topics::kPlannerStatus), transport::kRos2Default,
      [&](const msgs::PlannerStatus& s) { keep("planner", s.counters); });
  auto estimator = participant->CreateReader<msgs::EstimatorStatus>(
      transport::RosTopic(topics::kEstimatorStatus), transport::kRos2Default,
      [&](const msgs::EstimatorStatus& s) { keep("estimator", s.counters); });
  const auto match_by = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (((poses > 0 && path_writer->matched() < 1) ||
          (people > 0 && detections_writer->matched() < 1)) &&
         std::chrono::steady_clock::now() < match_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  msgs::Path path;
  path.header.frame_id = args.config.planner.frame_id;
  path.poses.resize(static_cast<size_t>(poses));
  for (long i = 0; i < poses; ++i) {
    path.poses[i].header.frame_id = path.header.frame_id;
    path.poses[i].pose.x = 0.001 * static_cast<double>(i);
  }
  if (args.flags.Has("valid")) {
    const Eigen::Vector2d goal = args.config.scenario.planner.cost.goal;
    for (msgs::PoseStamped& p : path.poses) {
      p.pose.x = goal.x();
      p.pose.y = goal.y();
    }
  }
  msgs::AgentDetections detections;
  detections.header.frame_id = args.config.planner.frame_id;
  detections.detections.resize(static_cast<size_t>(people));
  for (long i = 0; i < people; ++i) detections.detections[i].id = static_cast<std::uint32_t>(i);

  int sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    path.header.stamp_ns = WallNs();
    detections.header.stamp_ns = path.header.stamp_ns;
    if (poses > 0) path_writer->Write(path);
    if (people > 0) detections_writer->Write(detections);
    ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the last statuses
  std::lock_guard<std::mutex> lock(mutex);
  std::cout << "flood: " << sent << " rounds of a " << poses << "-pose plan and " << people
            << " detections\n";
  for (const auto& [name, n] : counted) std::cout << name << ": " << n << "\n";
  return 0;
}
