// Acts as a global planner (Nav2's planner server) beside a path-following
// planner: checks the planner's own grid path on `plan` (from the robot's
// start to the scenario's goal, around the disc of scenario_path.pbtxt),
// then, once the robot moves, publishes a path of its own on `plan` with a
// detour through kCorner to a new goal, and requires that the robot passes
// near the corner (a straight line to the new goal stays 1.6 m from it) and
// that the planner reports GOAL_REACHED. Exit 0 on success, 1 with the reason.
//   path_client --config FILE --domain ID [--backend NAME]
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

namespace {

const Eigen::Vector2d kCorner(4.0, 3.0);
const Eigen::Vector2d kNewGoal(8.0, 3.0);
constexpr double kCornerTolerance = 0.6;  ///< [m] the robot passes the corner this near

struct Seen {
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<msgs::Path> planner_path;  ///< the first path on `plan` not ours
  std::optional<msgs::PlannerStatus> status;
  std::optional<Eigen::Vector2d> robot;
  double nearest_corner{1e9};  ///< [m] since the path was sent
  bool sent{false};
};

bool Fail(const std::string& why) {
  std::cout << "FAIL: " << why << std::endl;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "path-client",
                                "Test tool: a global planner's path on plan; the robot follows it.");
  Counters qos_events;
  auto participant = MakeParticipant(args.config, "path_client", &qos_events);
  transport::Guid own = participant->guid();
  auto path_writer = participant->CreateWriter<msgs::Path>(transport::RosTopic(topics::kGlobalPlan),
                                                           transport::kRos2Default);
  Seen seen;
  auto path_reader = participant->CreateReaderWithInfo<msgs::Path>(
      transport::RosTopic(topics::kGlobalPlan), transport::kRos2Default,
      [&](const msgs::Path& p, const transport::SampleInfo& info) {
        if (std::equal(own.begin(), own.begin() + 12, info.writer.begin())) return;  // ours
        std::lock_guard<std::mutex> lock(seen.mutex);
        if (!seen.planner_path) seen.planner_path = p;
        seen.cv.notify_all();
      });
  auto status_reader = participant->CreateReader<msgs::PlannerStatus>(
      transport::RosTopic(topics::kPlannerStatus), transport::kRos2Default,
      [&](const msgs::PlannerStatus& s) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.status = s;
        seen.cv.notify_all();
      });
  auto odom_reader = participant->CreateReader<msgs::Odometry>(
      transport::RosTopic(topics::kOdom), transport::kSensorData, [&](const msgs::Odometry& o) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.robot = Eigen::Vector2d(o.pose.x, o.pose.y);
        if (seen.sent) {
          seen.nearest_corner = std::min(seen.nearest_corner, (*seen.robot - kCorner).norm());
        }
        seen.cv.notify_all();
      });
  std::unique_lock<std::mutex> lock(seen.mutex);

  // 1. The planner's own grid path.
  if (!seen.cv.wait_for(lock, std::chrono::seconds(30),
                        [&] { return seen.planner_path.has_value(); })) {
    return Fail("no path from the planner on plan within 30 s"), 1;
  }
  const msgs::Path& own_path = *seen.planner_path;
  std::printf("planner's grid path: %zu poses in frame '%s':", own_path.poses.size(),
              own_path.header.frame_id.c_str());
  for (const msgs::PoseStamped& p : own_path.poses) std::printf(" (%.2f, %.2f)", p.pose.x, p.pose.y);
  std::printf("\n");
  const Scenario& s = args.config.scenario;
  const Circle disc = s.obstacles.at(0);
  const double radius = s.planner.cost.robot_radius;
  if (own_path.poses.size() < 3) return Fail("the grid path does not go around the disc"), 1;
  const Eigen::Vector2d first(own_path.poses.front().pose.x, own_path.poses.front().pose.y);
  const Eigen::Vector2d last(own_path.poses.back().pose.x, own_path.poses.back().pose.y);
  if ((first - s.robot_start.head<2>()).norm() > 0.5) return Fail("the path starts elsewhere"), 1;
  if (last != s.planner.cost.goal) return Fail("the path does not end at the goal"), 1;
  double clearance = 1e9;
  for (std::size_t i = 0; i + 1 < own_path.poses.size(); ++i) {
    const Eigen::Vector2d a(own_path.poses[i].pose.x, own_path.poses[i].pose.y);
    const Eigen::Vector2d b(own_path.poses[i + 1].pose.x, own_path.poses[i + 1].pose.y);
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (k / 100.0);
      clearance = std::min(clearance, (q - disc.center).norm() - disc.radius);
    }
  }
  std::printf("its clearance from the disc: %.3f m (robot radius %.2f m)\n", clearance, radius);
  if (clearance < radius) return Fail("the grid path comes within the robot's radius"), 1;

  // 2. Once the robot is on its way, a global planner's path with a detour.
  if (!seen.cv.wait_for(lock, std::chrono::seconds(20), [&] {
        return seen.robot && (*seen.robot - s.robot_start.head<2>()).norm() > 0.3;
      })) {
    return Fail("the robot did not move within 20 s"), 1;
  }
  msgs::Path detour;
  detour.header = {WallNs(), args.config.planner.frame_id};
  for (const Eigen::Vector2d& p : {*seen.robot, kCorner, kNewGoal}) {
    detour.poses.push_back({detour.header, {p.x(), p.y(), 0.0}});
  }
  seen.sent = true;
  lock.unlock();
  path_writer->Write(detour);
  lock.lock();
  std::printf("sent a path (%.2f, %.2f) -> (%.1f, %.1f) -> (%.1f, %.1f)\n", seen.robot->x(),
              seen.robot->y(), kCorner.x(), kCorner.y(), kNewGoal.x(), kNewGoal.y());

  // 3. Followed to its end.
  if (!seen.cv.wait_for(lock, std::chrono::seconds(30), [&] {
        return seen.status && seen.status->state == msgs::PlannerStatus::kGoalReached &&
               seen.robot && (*seen.robot - kNewGoal).norm() < 0.5;
      })) {
    return Fail("the new goal was not reached within 30 s; last status '" +
                (seen.status ? seen.status->reason : std::string("none")) + "'"),
           1;
  }
  std::printf("reached: '%s'; nearest the corner %.3f m\n", seen.status->reason.c_str(),
              seen.nearest_corner);
  if (seen.nearest_corner > kCornerTolerance) {
    return Fail("the robot did not follow the path past its corner"), 1;
  }
  std::printf("PASS: grid path around the disc, a global planner's path followed to its end\n");
  return 0;
}
