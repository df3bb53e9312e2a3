// Batched rollout evaluation: lanes of kLanes samples advance together, all
// state as structure of arrays over samples, so that the compiler vectorises
// the sigma-point, particle and cost loops. Tested against RolloutEvaluator
// (the reference) in planner/test/rollout_batch_test.cc.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "planner/rollout.h"

namespace sigmaplan {

class BatchRolloutEvaluator {
 public:
  static constexpr int kLanes = 8;

  /// Whether the batched path covers this configuration (it does not model
  /// the reference code's agent-agent repulsion); *why says what is missing.
  static bool Supports(const PlannerParams& params, const AgentModelParams& model,
                       std::string* why);

  /// Throws std::invalid_argument on invalid or unsupported parameters.
  BatchRolloutEvaluator(const PlannerParams& params, const AgentModelParams& model,
                        std::vector<Circle> obstacles);

  void SetInput(const RolloutInput& input);

  struct Block;
  /// Scratch memory of one evaluation at a time (one per thread or shard):
  /// sized by its first use, reused without allocating by later ones.
  class Workspace {
   public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

   private:
    friend class BatchRolloutEvaluator;
    std::unique_ptr<Block> block_;
  };

  /// Costs of samples [begin, end) into costs[begin..end). Thread-safe
  /// (const) with a workspace per concurrent call; none: a temporary one.
  void Evaluate(const ControlSamples& samples, int begin, int end, double* costs,
                RepairStats* stats, Workspace* workspace = nullptr) const;

 private:
  void EvaluateBlock(const ControlSamples& samples, int m0, int count, Block* block, double* costs,
                     RepairStats* stats) const;
  void AgentVelocity(const double* px, const double* py, const double* rx, const double* ry,
                     bool robot_allowed, double* __restrict vx, double* __restrict vy,
                     double* __restrict var) const;
  /// One ECUT step of agent a's sigma points in b (kLanes lanes), with the
  /// lanes' robot at (rx, ry); counts covariance repairs of lanes < count.
  void EcutAgentStep(Block* b, int a, const double* rx, const double* ry, Switching switching,
                     int count, long* jittered) const;
  /// shared_sigma_ and co. for the current input.
  void ComputeSharedTrajectory();

  PlannerParams params_;
  AgentModelParams model_;
  std::vector<Circle> obstacles_;
  UtWeights weights_;
  RolloutInput input_;
  std::vector<Sigma2> initial_sigma_;           ///< per agent
  std::vector<std::vector<Sigma2>> cv_sigma_;   ///< [step][agent], const-velocity
  std::vector<Eigen::Matrix2d> belief_factor_;  ///< Cholesky factors, Monte Carlo
  // ECUT agents whose points no lane's robot has come near follow the
  // trajectory they have with the robot far away: computed once per input,
  // bit for bit what each lane would compute (no point attentive).
  std::vector<std::vector<Sigma2>> shared_sigma_;          ///< [step 0..H][agent]
  std::vector<std::vector<Eigen::Vector2d>> shared_mean_;  ///< [step 0..H][agent], ecut-mean
  std::vector<std::vector<char>> shared_repaired_;         ///< [step 0..H-1][agent]
  /// Squared distance beyond which no point is attentive, with a margin;
  /// negative: no attentive mode.
  double attention_range2_{0.0};
  Workspace shared_workspace_;  ///< of ComputeSharedTrajectory
};

}  // namespace sigmaplan
