#include "planner/rollout_worker.h"

#include <algorithm>

namespace sigmaplan {

RolloutWorker::RolloutWorker(const PlannerParams& params, const AgentModelParams& model,
                             std::vector<Circle> obstacles)
    : params_(params), evaluator_(params, model, std::move(obstacles)) {
  if (!params_.mppi.reference_evaluator &&
      BatchRolloutEvaluator::Supports(params_, evaluator_.model(), nullptr)) {
    batch_.emplace(params_, evaluator_.model(), evaluator_.obstacles());
  }
  const int threads = RolloutThreads(params_.mppi);
  if (threads > 1) pool_ = std::make_unique<ThreadPool>(threads);
  workspaces_.resize(pool_ ? static_cast<size_t>(pool_->threads() * kShardsPerThread) : 1);
  samples_.ux.resize(params_.mppi.samples, params_.mppi.horizon);
  samples_.uy.resize(params_.mppi.samples, params_.mppi.horizon);
}

void RolloutWorker::SetInput(const RolloutInput& input, int begin, int end) {
  if (pool_) {
    // One chunk per thread, in whole lanes of the sampler.
    const int threads = pool_->threads();
    const int per = ChunkSize(end - begin, threads, kSampleLanes);
    pool_->ParallelFor(threads, [&](int i) {
      const int b = std::min(begin + i * per, end);
      SampleControls(params_, input.nominal, input.seed, input.iteration, b,
                     std::min(b + per, end), &samples_);
    });
  } else {
    SampleControls(params_, input.nominal, input.seed, input.iteration, begin, end, &samples_);
  }
  const int tracker = params_.mppi.samples - 1;
  if (input.path.cols() > 0 && begin <= tracker && tracker < end) {
    PathTrackingControls(params_, input.robot, input.path, tracker, &samples_);
  }
  if (batch_) {
    batch_->SetInput(input);
    evaluator_.SetGoal(input.goal, input.path);  // reference(), for traces
  } else {
    evaluator_.SetInput(input);
  }
}

void RolloutWorker::EvaluateSerial(int begin, int end, double* costs, RepairStats* stats,
                                   BatchRolloutEvaluator::Workspace* workspace) const {
  if (batch_) {
    batch_->Evaluate(samples_, begin, end, costs, stats, workspace);
  } else {
    evaluator_.Evaluate(samples_, begin, end, costs, stats);
  }
}

void RolloutWorker::Evaluate(int begin, int end, double* costs, RepairStats* stats) {
  if (!pool_) {
    EvaluateSerial(begin, end, costs, stats, &workspaces_[0]);
    return;
  }
  // Shards of whole blocks, several per thread.
  const int count = end - begin;
  const int shards = std::clamp(count / kMinShardSamples, pool_->threads(),
                                pool_->threads() * kShardsPerThread);
  const int per = ChunkSize(count, shards, BatchRolloutEvaluator::kLanes);
  shard_stats_.assign(shards, RepairStats{});
  pool_->ParallelFor(shards, [&](int i) {
    const int b = std::min(begin + i * per, end);
    EvaluateSerial(b, std::min(b + per, end), costs, &shard_stats_[i], &workspaces_[i]);
  });
  for (const RepairStats& s : shard_stats_) {
    stats->jittered += s.jittered;
    stats->non_finite += s.non_finite;
  }
}

}  // namespace sigmaplan
