// Evaluation of any range of an iteration's samples from a self-contained
// input: what the planner runs locally and what a remote worker runs for the
// shards it is handed (docs/ARCHITECTURE.md, "Rollouts shared across processes").
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "planner/params.h"
#include "planner/rollout.h"
#include "planner/rollout_batch.h"
#include "planner/thread_pool.h"

namespace sigmaplan {

/// Size of each of `parts` consecutive chunks of `count` items, rounded up
/// to a multiple of `multiple` (the last chunk takes what is left).
inline int ChunkSize(int count, int parts, int multiple) {
  return ((count + parts - 1) / parts + multiple - 1) / multiple * multiple;
}

/// Regenerates samples [begin, end) of iteration (input.seed,
/// input.iteration) with the counter RNG and evaluates their costs. A
/// sample's cost depends only on the input and its index, never on how the
/// samples are split (between threads, shards or processes): any two workers
/// with the same parameters give bit-identical costs for one build.
class RolloutWorker {
 public:
  /// Throws std::invalid_argument on invalid parameters.
  RolloutWorker(const PlannerParams& params, const AgentModelParams& model,
                std::vector<Circle> obstacles);

  /// Sets the iteration's input and samples [begin, end) of its M samples.
  void SetInput(const RolloutInput& input, int begin, int end);

  /// Costs of samples [begin, end) (within the range of SetInput) into
  /// costs[begin..end), on params.mppi.threads threads.
  void Evaluate(int begin, int end, double* costs, RepairStats* stats);

  const ControlSamples& samples() const { return samples_; }
  const RolloutEvaluator& reference() const { return evaluator_; }
  const PlannerParams& params() const { return params_; }
  /// Whether evaluation uses the batched evaluator (else the reference).
  bool batched() const { return batch_.has_value(); }

 private:
  void EvaluateSerial(int begin, int end, double* costs, RepairStats* stats,
                      BatchRolloutEvaluator::Workspace* workspace) const;

  /// Shards per thread at most (many: the last ones to finish are short),
  /// each of kMinShardSamples samples at least (few: less per-shard work).
  static constexpr int kShardsPerThread = 16;
  static constexpr int kMinShardSamples = 64;

  PlannerParams params_;
  RolloutEvaluator evaluator_;                  ///< reference: traces, fallback
  std::optional<BatchRolloutEvaluator> batch_;  ///< used when it supports the config
  std::unique_ptr<ThreadPool> pool_;            ///< with mppi.threads > 1
  ControlSamples samples_;                      ///< M x H, rows [begin, end) valid
  std::vector<RepairStats> shard_stats_;
  /// One per shard (a shard runs on one thread at a time): no allocation
  /// once each has been used.
  std::vector<BatchRolloutEvaluator::Workspace> workspaces_;
};

}  // namespace sigmaplan
