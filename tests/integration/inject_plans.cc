// Publishes sigmaplan/plan messages of the wrong shape into a running
// pipeline (the topic the planner writes): one with no controls (refused by
// every reader's converter; before, the simulator dereferenced its first
// column) and one shorter than the horizon for the current iteration
// (refused by the workers' forecast; before, it read past the plan). Waits
// until a worker's WorkerStatus counts each. Then floods WorkerStatus with
// made-up worker ids: the planner's table (and its status) stays bounded and
// it counts the refusals. Last, odometry and beliefs 1e7 m out, which the
// planner refuses and counts. Exit 0 when all of it was seen.
//   inject_plans --config FILE --domain ID [--backend NAME]
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "inject-plans", "Test tool: plans of the wrong shape.");
  Counters qos_events;  // of the participant (logged)
  auto participant = MakeParticipant(args.config, "inject_plans", &qos_events);
  auto writer = participant->CreateWriter<msgs::PlanMsg>(transport::RosTopic(topics::kPlan),
                                                         transport::kRos2Default);
  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::string, std::uint64_t> counters;  // summed over workers
  std::map<std::string, std::map<std::string, std::uint64_t>> by_worker;
  std::uint32_t iteration = 0;
  auto status = participant->CreateReader<msgs::WorkerStatus>(
      transport::RosTopic(topics::kWorkerStatus), transport::kRos2Default,
      [&](const msgs::WorkerStatus& s) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const msgs::Counter& c : s.counters) by_worker[c.name][s.worker_id] = c.count;
        counters.clear();
        for (const auto& [name, workers] : by_worker) {
          for (const auto& [id, n] : workers) counters[name] += n;
        }
        cv.notify_all();
      });
  auto requests = participant->CreateReader<msgs::RolloutRequest>(
      transport::RosTopic(topics::kRolloutRequest), transport::kRollout,
      [&](const msgs::RolloutRequest& r) {
        std::lock_guard<std::mutex> lock(mutex);
        iteration = r.iteration;
        cv.notify_all();
      });
  // Until `matched()` holds or `seconds` have passed.
  auto wait_for_match = [](int seconds, const std::function<bool()>& matched) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    while (!matched() && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  wait_for_match(20, [&] {
    return writer->matched() > 0 && status->matched() > 0 && requests->matched() > 0;
  });
  auto plan = [&](int controls) {
    msgs::PlanMsg p;
    p.header = {WallNs(), args.config.planner.frame_id};
    p.iteration = iteration;
    p.dt = 0.05;
    p.controls = Eigen::Matrix2Xd::Zero(2, controls);
    p.states = Eigen::Matrix3Xd::Zero(3, controls + 1);
    return p;
  };
  struct Case {
    std::string counter;
    std::function<msgs::PlanMsg()> make;
  };
  const std::vector<Case> cases{
      {"rejected_malformed", [&] { return plan(0); }},
      {"rejected_plan_shape", [&] { return plan(1); }},
  };
  // A short plan is looked at only while its iteration is the worker's
  // newest request (a new one comes every period, and the planner's own plan
  // follows it): sent as soon as a new request is seen, until counted.
  constexpr int kAttempts = 40;
  std::unique_lock<std::mutex> lock(mutex);
  bool ok = true;
  for (const Case& c : cases) {
    bool counted = false;
    for (int attempt = 0; attempt < kAttempts && !counted; ++attempt) {
      const std::uint64_t before = counters[c.counter];
      const std::uint32_t seen = iteration;
      cv.wait_for(lock, std::chrono::seconds(1), [&] { return iteration != seen; });
      const msgs::PlanMsg m = c.make();
      lock.unlock();
      writer->Write(m);
      lock.lock();
      counted = cv.wait_for(lock, std::chrono::milliseconds(500),
                            [&] { return counters[c.counter] > before; });
    }
    std::cout << c.counter << ": " << counters[c.counter] << (counted ? "" : "  NOT COUNTED")
              << "\n";
    ok = ok && counted;
  }
  std::cout << (ok ? "every malformed plan refused under its reason" : "MISSING counts")
            << std::endl;
  // Entities are created and deleted with the mutex free: matching the new
  // WorkerStatus writer to our own `status` reader takes that reader's lock,
  // which Fast DDS holds while its callback waits for the mutex (a deadlock
  // seen once in CI).
  lock.unlock();

  // Made-up workers: more ids than the planner keeps.
  constexpr int kFakeWorkers = 200;
  constexpr std::size_t kMaxKnownWorkers = 64;  // planner_main.cc kMaxWorkers
  std::optional<msgs::PlannerStatus> planner_status;
  auto planner_reader = participant->CreateReader<msgs::PlannerStatus>(
      transport::RosTopic(topics::kPlannerStatus), transport::kRos2Default,
      [&](const msgs::PlannerStatus& s) {
        std::lock_guard<std::mutex> l(mutex);
        planner_status = s;
        cv.notify_all();
      });
  auto fake = participant->CreateWriter<msgs::WorkerStatus>(
      transport::RosTopic(topics::kWorkerStatus), transport::kRos2Default);
  wait_for_match(10, [&] { return fake->matched() > 0 && planner_reader->matched() > 0; });
  for (int i = 0; i < kFakeWorkers; ++i) {
    msgs::WorkerStatus w;
    w.header = {WallNs(), args.config.planner.frame_id};
    w.worker_id = "fake_" + std::to_string(i);
    w.params_hash = 1;  // not the planner's: never given shards
    fake->Write(w);
    if (i % 20 == 19) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  lock.lock();
  // A counter of the planner's latest status (0 when it has none).
  auto count_of = [&](const std::string& name) {
    if (!planner_status) return std::uint64_t{0};
    for (const msgs::Counter& c : planner_status->counters) {
      if (c.name == name) return c.count;
    }
    return std::uint64_t{0};
  };
  auto refused = [&] { return count_of("rejected_worker_table_full"); };
  const bool counted = cv.wait_for(lock, std::chrono::seconds(5), [&] { return refused() > 0; });
  const std::size_t known = planner_status ? planner_status->workers.size() : 0;
  std::cout << "rejected_worker_table_full: " << refused()
            << ", workers in the planner's status: " << known
            << (counted && known <= kMaxKnownWorkers ? "" : "  NOT BOUNDED") << std::endl;
  ok = ok && counted && known <= kMaxKnownWorkers;
  lock.unlock();

  // Odometry and beliefs 1e7 m out: refused by the planner, which keeps
  // planning on the simulator's odometry and the estimator's beliefs.
  auto odom_writer = participant->CreateWriter<msgs::Odometry>(transport::RosTopic(topics::kOdom),
                                                               transport::kSensorData);
  auto beliefs_writer = participant->CreateWriter<msgs::AgentBeliefs>(
      transport::RosTopic(topics::kBeliefs), transport::kRos2Default);
  wait_for_match(10, [&] { return odom_writer->matched() > 0 && beliefs_writer->matched() > 0; });
  for (int i = 0; i < 5; ++i) {
    msgs::Odometry far;
    far.header = {WallNs(), args.config.planner.frame_id};
    far.pose = {1e7, 0.0, 0.0};
    odom_writer->Write(far);
    msgs::AgentBeliefs beliefs;
    beliefs.header = {WallNs(), args.config.planner.frame_id};
    beliefs.detection_stamp_ns = beliefs.header.stamp_ns;
    beliefs.agents.push_back({7, Eigen::Vector2d(0.0, -1e7), 0.05 * Eigen::Matrix2d::Identity(),
                              Eigen::Vector2d::Zero(), beliefs.header.stamp_ns});
    beliefs_writer->Write(beliefs);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  lock.lock();
  for (const char* name : {"rejected_odometry_out_of_range", "rejected_beliefs_out_of_range"}) {
    const bool seen =
        cv.wait_for(lock, std::chrono::seconds(5), [&] { return count_of(name) > 0; });
    std::cout << name << ": " << count_of(name) << (seen ? "" : "  NOT COUNTED") << std::endl;
    ok = ok && seen;
  }
  lock.unlock();
  return ok ? 0 : 1;
}
