// sigmaplan-estimator: people-state estimation. AgentDetections from any
// tracker (ids, positions, optional covariance, stamps) into per-track
// filters (predictor/agent_tracker.h) with track birth and loss; AgentBeliefs
// out after every batch, or at a fixed rate predicted to now.
#include <condition_variable>
#include <optional>

#include "predictor/agent_tracker.h"
#include "services/nodes/node.h"
#include "services/nodes/stamp_guard.h"

namespace sigmaplan::nodes {
namespace {

constexpr const char* kRole = "estimator";

class EstimatorNode {
 public:
  explicit EstimatorNode(const PipelineConfig& config)
      : config_(config),
        tracker_(config.scenario.tracker),
        stamps_(config.estimator.max_future_stamp_ns, config.estimator.stamp_resync_after),
        participant_(MakeParticipant(config, kRole, &counters_)) {
    beliefs_ = participant_->CreateWriter<msgs::AgentBeliefs>(participant_->Topic(topics::kBeliefs),
                                                              transport::kRos2Default);
    status_ = participant_->CreateWriter<msgs::EstimatorStatus>(
        participant_->Topic(topics::kEstimatorStatus), transport::kRos2Default);
    reader_ = participant_->CreateReader<msgs::AgentDetections>(
        participant_->Topic(topics::kDetections),
        config.estimator.detections_best_effort ? transport::kSensorData : transport::kRos2Default,
        [this](const msgs::AgentDetections& m) { OnDetections(m); },
        MalformedCounter(kRole, &counters_, topics::kDetections));
  }

  // Readers first: their callbacks use the members declared after them.
  ~EstimatorNode() { reader_.reset(); }

  void Run() {
    Log(kRole, "started",
        std::string("tracker=") + TrackerKindName(tracker_.params().kind) +
            " domain=" + std::to_string(config_.transport.domain_id));
    const double rate = config_.estimator.publish_rate_hz;
    const auto period =
        std::chrono::nanoseconds(rate > 0.0 ? static_cast<std::int64_t>(1e9 / rate) : 100'000'000);
    auto next = std::chrono::steady_clock::now() + period;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!g_stop.load()) {
      cv_.wait_until(lock, next, [] { return g_stop.load(); });
      if (std::chrono::steady_clock::now() < next) continue;
      next += period;
      // At a fixed rate: beliefs predicted to now, on the detections' clock.
      if (rate > 0.0 && tracker_.has_stamp()) {
        const std::int64_t stamp = tracker_.last_stamp_ns() + (WallNs() - last_rx_wall_ns_);
        Publish(stamp);
      }
      PublishStatus();
    }
    Log(kRole, "stopped", "signal");
  }

 private:
  void Reject(const std::string& counter, const std::string& what) {
    CountRejection(kRole, &counters_, counter, what);
  }

  void OnDetections(const msgs::AgentDetections& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m.header.frame_id != config_.estimator.frame_id) {
      Reject("rejected_unknown_frame", "detections in frame '" + m.header.frame_id +
                                           "', expected '" + config_.estimator.frame_id + "'");
      return;
    }
    const StampGuard::Verdict verdict = stamps_.Check(m.header.stamp_ns, WallNs());
    if (verdict == StampGuard::Verdict::kInFuture ||
        verdict == StampGuard::Verdict::kNotIncreasing) {
      Reject(verdict == StampGuard::Verdict::kInFuture ? "rejected_stamp_in_future"
                                                       : "rejected_stamp_not_increasing",
             "batch " + stamps_.Why(verdict, m.header.stamp_ns));
      return;
    }
    if (verdict == StampGuard::Verdict::kAcceptAfterResync) {
      // The source's clock went back and stayed: its tracks are on the old clock.
      counters_.Add("stamp_resyncs");
      Log(kRole, "stamp_resync",
          "detections followed from stamp " + std::to_string(m.header.stamp_ns) +
              " ns; tracks dropped");
      tracker_ = AgentTracker(config_.scenario.tracker);
    }
    std::vector<Detection> detections;
    detections.reserve(m.detections.size());
    for (const msgs::AgentDetection& d : m.detections) {
      detections.push_back({d.id, d.position, d.has_covariance, d.covariance});
    }
    const TrackerUpdate update = tracker_.Update(m.header.stamp_ns, detections);
    if (update.batch_rejected) {
      Reject(std::string("rejected_") + RejectReasonName(update.batch_reason),
             update.batch_message);
      return;
    }
    for (const Rejection& r : update.rejected) {
      Reject(std::string("rejected_") + RejectReasonName(r.reason), r.message);
    }
    for (std::uint32_t id : update.born) {
      counters_.Add("tracks_born");
      Log(kRole, "track_born", "id=" + std::to_string(id));
    }
    for (std::uint32_t id : update.lost) {
      counters_.Add("tracks_lost");
      Log(kRole, "track_lost", "id=" + std::to_string(id));
    }
    accepted_ += static_cast<std::uint64_t>(update.accepted);
    last_detection_stamp_ns_ = m.header.stamp_ns;
    last_rx_wall_ns_ = WallNs();
    if (config_.estimator.publish_rate_hz <= 0.0) Publish(m.header.stamp_ns);
  }

  void Publish(std::int64_t stamp) {
    msgs::AgentBeliefs out;
    out.header = {stamp, config_.estimator.frame_id};
    out.detection_stamp_ns = last_detection_stamp_ns_;
    for (const TrackedBelief& b : tracker_.Beliefs(stamp)) {
      out.agents.push_back({b.id, b.mean, b.cov, b.velocity, b.last_seen_ns});
    }
    beliefs_->Write(out);
  }

  void PublishStatus() {
    msgs::EstimatorStatus s;
    s.header = {WallNs(), config_.estimator.frame_id};
    s.tracks = static_cast<std::uint32_t>(tracker_.track_count());
    s.detections_accepted = accepted_;
    s.counters = counters_.Snapshot();
    status_->Write(s);
  }

  PipelineConfig config_;
  AgentTracker tracker_;
  StampGuard stamps_;  ///< the detections' stamps against this host's clock
  Counters counters_;  // before the participant: its QoS events count here until it goes
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Writer<msgs::AgentBeliefs>> beliefs_;
  std::unique_ptr<transport::Writer<msgs::EstimatorStatus>> status_;
  std::unique_ptr<transport::Reader> reader_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t accepted_{0};
  std::int64_t last_detection_stamp_ns_{0};
  std::int64_t last_rx_wall_ns_{0};
};

}  // namespace
}  // namespace sigmaplan::nodes

int main(int argc, char** argv) {
  using namespace sigmaplan::nodes;
  NodeArgs args = ParseNodeArgs(
      argc, argv, "estimator",
      "People-state estimation: sigmaplan/detections from any tracker into per-track filters "
      "(birth, loss, counted rejections); sigmaplan/beliefs and sigmaplan/estimator_status out.");
  return RunRole("estimator", [&] {
    EstimatorNode(args.config).Run();
    return 0;
  });
}
