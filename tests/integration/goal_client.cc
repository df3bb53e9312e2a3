// Acts as a ROS 2 user with RViz: checks that the planner idles without a
// goal (WAITING "no goal", zero cmd_vel), sends a goal_pose (the scenario's
// goal), and waits until the planner plans, reaches it (GOAL_REACHED) and
// holds the robot (zero cmd_vel for kHoldS); then sends a second goal and
// waits until it plans again. The status' iteration counter must keep
// counting through every state. Exit 0 on success, 1 with the reason.
//   goal_client --config FILE --domain ID [--backend NAME]
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <iostream>
#include <thread>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kHoldS = 1.0;  ///< after GOAL_REACHED: only zero commands this long

struct Seen {
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<msgs::PlannerStatus> status;
  int nonzero_commands{0};
  int commands{0};
};

bool Fail(const std::string& why) {
  std::cout << "FAIL: " << why << std::endl;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "goal-client",
                                "Test tool: goal_pose in, PlannerStatus and cmd_vel checked.");
  Counters qos_events;  // of the participant (logged)
  auto participant = MakeParticipant(args.config, "goal_client", &qos_events);
  auto goal_writer = participant->CreateWriter<msgs::PoseStamped>(
      transport::RosTopic(topics::kGoalPose), transport::kRos2Default);
  Seen seen;
  auto status_reader = participant->CreateReader<msgs::PlannerStatus>(
      transport::RosTopic(topics::kPlannerStatus), transport::kRos2Default,
      [&](const msgs::PlannerStatus& s) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.status = s;
        seen.cv.notify_all();
      });
  auto cmd_reader = participant->CreateReader<msgs::Twist>(
      transport::RosTopic(topics::kCmdVel), transport::kRos2Default, [&](const msgs::Twist& t) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        ++seen.commands;
        if (t.linear.norm() > 0.0 || t.angular.norm() > 0.0) ++seen.nonzero_commands;
      });
  std::unique_lock<std::mutex> lock(seen.mutex);
  // A state of the planner, within `seconds`.
  auto wait_for = [&](std::uint8_t state, double seconds, const std::string& what) {
    const bool ok = seen.cv.wait_for(lock, std::chrono::duration<double>(seconds),
                                     [&] { return seen.status && seen.status->state == state; });
    if (!ok) {
      Fail("no " + what + " within " + std::to_string(seconds) + " s; last state " +
           (seen.status ? std::to_string(seen.status->state) + " '" + seen.status->reason + "'"
                        : std::string("none")));
    }
    return ok;
  };
  auto send_goal = [&](double x, double y) {
    msgs::PoseStamped goal;
    goal.header = {WallNs(), args.config.planner.frame_id};
    goal.pose = {x, y, 0.0};
    lock.unlock();
    const auto give_up = Clock::now() + std::chrono::seconds(10);
    while (goal_writer->matched() < 1 && Clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    goal_writer->Write(goal);
    lock.lock();
    std::printf("goal_pose (%.2f, %.2f) sent\n", x, y);
  };

  bool ok = wait_for(msgs::PlannerStatus::kWaiting, 30.0, "WAITING status");
  // The first statuses may wait for odometry or beliefs; then only the goal.
  ok = ok && seen.cv.wait_for(lock, std::chrono::seconds(20), [&] {
    return seen.status->state == msgs::PlannerStatus::kWaiting &&
           seen.status->reason.find("no goal") != std::string::npos;
  });
  if (!ok) return Fail("the planner did not wait for a goal"), 1;
  std::printf("waiting: '%s', iteration %u, %d commands, %d non-zero\n",
              seen.status->reason.c_str(), seen.status->iteration, seen.commands,
              seen.nonzero_commands);
  if (seen.nonzero_commands > 0) return Fail("non-zero cmd_vel without a goal"), 1;
  if (seen.status->iteration != 0) return Fail("iterations counted without a goal"), 1;

  const Eigen::Vector2d goal = args.config.scenario.planner.cost.goal;
  send_goal(goal.x(), goal.y());
  if (!wait_for(msgs::PlannerStatus::kPlanning, 5.0, "PLANNING after the goal")) return 1;
  if (!wait_for(msgs::PlannerStatus::kGoalReached, 8.0, "GOAL_REACHED")) return 1;
  const std::uint32_t reached_at = seen.status->iteration;
  std::printf("goal reached: '%s', iteration %u\n", seen.status->reason.c_str(), reached_at);
  if (reached_at == 0) return Fail("GOAL_REACHED status with iteration 0"), 1;

  const int nonzero_before = seen.nonzero_commands, commands_before = seen.commands;
  seen.cv.wait_for(lock, std::chrono::duration<double>(kHoldS), [] { return false; });
  const int held = seen.commands - commands_before;
  std::printf("after reaching it: %d commands in %.1f s, %d non-zero\n", held, kHoldS,
              seen.nonzero_commands - nonzero_before);
  if (seen.nonzero_commands != nonzero_before) return Fail("moving after GOAL_REACHED"), 1;
  if (held < 5) return Fail("the planner stopped repeating its zero command"), 1;
  if (seen.status->state != msgs::PlannerStatus::kGoalReached) {
    return Fail("left GOAL_REACHED without a new goal"), 1;
  }
  if (seen.status->iteration != reached_at) {
    return Fail("iterations counted while the goal was reached"), 1;
  }

  // A goal far out (a poison pill once: every cost non-finite) is refused
  // and changes nothing.
  send_goal(1e200, 1e200);
  auto refused = [&] {
    for (const msgs::Counter& c : seen.status->counters) {
      if (c.name == "rejected_goal_out_of_range") return c.count;
    }
    return std::uint64_t{0};
  };
  if (!seen.cv.wait_for(lock, std::chrono::seconds(3), [&] { return refused() > 0; })) {
    return Fail("a goal at (1e200, 1e200) was not refused"), 1;
  }
  if (seen.status->state != msgs::PlannerStatus::kGoalReached) {
    return Fail("a refused goal changed the state"), 1;
  }
  std::printf("goal (1e200, 1e200) refused: rejected_goal_out_of_range %llu\n",
              static_cast<unsigned long long>(refused()));

  send_goal(goal.x() + 2.0, goal.y() + 1.0);
  if (!wait_for(msgs::PlannerStatus::kPlanning, 5.0, "PLANNING after a new goal")) return 1;
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  lock.lock();
  if (seen.status->iteration <= reached_at) return Fail("the iteration counter did not go on"), 1;
  std::printf(
      "PASS: idle without a goal, GOAL_REACHED at iteration %u, held, planning again "
      "(iteration %u)\n",
      reached_at, seen.status->iteration);
  return 0;
}
