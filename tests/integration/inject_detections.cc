// Publishes malformed AgentDetections to a running estimator (the same topic
// the simulator uses) and waits until its EstimatorStatus counts each one
// under its own reason. Exit 0 when every reason was counted, 1 otherwise.
//   inject_detections --config FILE --domain ID
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <thread>

#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "inject-detections",
                                "Test tool: malformed detections to the estimator.");
  Counters qos_events;  // of the participant (logged)
  auto participant = MakeParticipant(args.config, "inject_detections", &qos_events);
  auto writer = participant->CreateWriter<msgs::AgentDetections>(
      transport::RosTopic(topics::kDetections), transport::kRos2Default);
  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::string, std::uint64_t> counters;
  auto reader = participant->CreateReader<msgs::EstimatorStatus>(
      transport::RosTopic(topics::kEstimatorStatus), transport::kRos2Default,
      [&](const msgs::EstimatorStatus& s) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const msgs::Counter& c : s.counters) counters[c.name] = c.count;
        cv.notify_all();
      });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while ((writer->matched() < 1 || reader->matched() < 1) &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string frame = args.config.estimator.frame_id;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto good = [](std::uint32_t id) {
    return msgs::AgentDetection{id, {40.0, 40.0 + id}, false, Eigen::Matrix2d::Zero()};
  };
  auto batch = [&](std::vector<msgs::AgentDetection> d, std::int64_t stamp, const std::string& f) {
    msgs::AgentDetections m;
    m.header = {stamp, f};
    m.detections = std::move(d);
    return m;
  };
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 0.0, 0.0, -1.0;
  std::vector<msgs::AgentDetection> crowd;
  for (std::uint32_t i = 0; i < 300; ++i) crowd.push_back(good(2000 + i));
  // Each bad detection rides with a good one (ids 1000+, far from the
  // scene): the good one must be kept.
  struct Case {
    std::string counter;
    std::function<msgs::AgentDetections()> make;
  };
  const std::vector<Case> cases{
      {"rejected_non_finite_position",
       [&] {
         return batch({{1000, {nan, 0.0}, false, Eigen::Matrix2d::Zero()}, good(1001)}, WallNs(),
                      frame);
       }},
      {"rejected_non_finite_position",
       [&] {
         return batch({{1002, {inf, 0.0}, false, Eigen::Matrix2d::Zero()}, good(1001)}, WallNs(),
                      frame);
       }},
      {"rejected_covariance_not_positive_definite",
       [&] {
         return batch({{1003, {40.0, 41.0}, true, indefinite}, good(1001)}, WallNs(), frame);
       }},
      {"rejected_non_finite_covariance",
       [&] {
         return batch({{1004, {40.0, 42.0}, true, Eigen::Matrix2d::Constant(nan)}, good(1001)},
                      WallNs(), frame);
       }},
      {"rejected_duplicate_id",
       [&] {
         return batch({good(1005), good(1005)}, WallNs(), frame);
       }},
      {"rejected_stamp_not_increasing",
       [&] { return batch({good(1006)}, WallNs() - 1'000'000'000, frame); }},
      // A poison pill: stamped 10 years ahead (still within the int32
      // seconds of builtin_interfaces/Time). Refused, it must not become the
      // last stamp (the simulator's batches after it still count: the test's
      // rate and goal checks).
      {"rejected_stamp_in_future",
       [&] {
         return batch({good(1008)}, WallNs() + 10LL * 365 * 24 * 3600 * 1'000'000'000, frame);
       }},
      {"rejected_unknown_frame", [&] { return batch({good(1007)}, WallNs(), "odom"); }},
      {"rejected_too_many_agents", [&] { return batch(crowd, WallNs(), frame); }},
  };
  // The simulator's detections go to the same estimator: a batch of ours
  // can lose the race on stamps (and be rejected as not increasing before
  // its bad detection is looked at). Send each case until its own counter
  // moves, up to kAttempts times.
  constexpr int kAttempts = 5;
  std::unique_lock<std::mutex> lock(mutex);
  bool ok = true;
  for (const Case& c : cases) {
    bool counted = false;
    for (int attempt = 0; attempt < kAttempts && !counted; ++attempt) {
      const std::uint64_t before = counters[c.counter];
      lock.unlock();
      writer->Write(c.make());
      lock.lock();
      counted =
          cv.wait_for(lock, std::chrono::seconds(1), [&] { return counters[c.counter] > before; });
    }
    std::cout << c.counter << ": " << counters[c.counter] << (counted ? "" : "  NOT COUNTED")
              << "\n";
    ok = ok && counted;
  }
  std::cout << "tracks_born: " << counters["tracks_born"] << "\n";
  std::cout << (ok ? "every malformed detection rejected under its reason" : "MISSING counts")
            << std::endl;
  return ok ? 0 : 1;
}
