// Batched rollout evaluation: blocks of samples advance together, all state
// as structure of arrays over samples, so that the compiler vectorises the
// sigma-point, particle and cost loops. In double (16 samples per block) or in
// float (32 per block; mppi.precision). Tested against RolloutEvaluator (the
// reference) in planner/test/rollout_test.cc.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "planner/rollout.h"

namespace sigmaplan {

template <typename T>
struct BatchBlock;  ///< a block's state (rollout_batch.cc)
template <typename T>
struct NominalLanes;  ///< the stepped agents' nominal velocities (rollout_batch.cc)

class BatchRolloutEvaluator {
 public:
  /// Samples per block in float; a multiple of those in double (16). Shards
  /// of a multiple of it fill every block.
  static constexpr int kLanes = 32;

  /// Whether the batched path covers this configuration (it does not model
  /// the reference code's agent-agent repulsion); *why says what is missing.
  static bool Supports(const PlannerParams& params, const AgentModelParams& model,
                       std::string* why);

  /// Throws std::invalid_argument on invalid or unsupported parameters.
  BatchRolloutEvaluator(const PlannerParams& params, const AgentModelParams& model,
                        std::vector<Circle> obstacles);

  void SetInput(const RolloutInput& input);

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
    template <typename T>
    BatchBlock<T>& block();
    std::unique_ptr<BatchBlock<double>> double_;
    std::unique_ptr<BatchBlock<float>> float_;
  };

  /// Costs of samples [begin, end) into costs[begin..end). Thread-safe
  /// (const) with a workspace per concurrent call; none: a temporary one.
  void Evaluate(const ControlSamples& samples, int begin, int end, double* costs,
                RepairStats* stats, Workspace* workspace = nullptr) const;

 private:
  template <typename T>
  void EvaluateIn(const ControlSamples& samples, int begin, int end, double* costs,
                  RepairStats* stats, BatchBlock<T>* block) const;
  template <typename T>
  void EvaluateBlock(const ControlSamples& samples, int m0, int count, BatchBlock<T>* block,
                     double* costs, RepairStats* stats) const;
  template <typename T>
  void AgentVelocity(const T* px, const T* py, const T* rx, const T* ry, bool robot_allowed,
                     const NominalLanes<T>& nominal, T* __restrict vx, T* __restrict vy,
                     T* __restrict var) const;
  /// One ECUT step of agent a's sigma points in b (a block's lanes), with
  /// the lanes' robot at (rx, ry) and the lanes' nominal velocities; counts
  /// covariance repairs of lanes < count and, if repaired_lanes is not null,
  /// flags each lane's (0 or 1).
  template <typename T>
  void EcutAgentStep(BatchBlock<T>* b, int a, const T* rx, const T* ry,
                     const NominalLanes<T>& nominal, Switching switching, int count,
                     long* jittered, char* repaired_lanes = nullptr) const;

  /// shared_sigma_ and co. for the current input, in T.
  template <typename T>
  void ComputeSharedTrajectory();
  bool single() const { return params_.mppi.precision == RolloutPrecision::kFloat; }

  PlannerParams params_;
  AgentModelParams model_;
  std::vector<Circle> obstacles_;
  UtWeights weights_;
  RolloutInput input_;
  std::vector<Sigma2> initial_sigma_;           ///< per agent
  std::vector<double> radii_;                   ///< per agent: robot_radius + AgentRadius
  std::vector<char> predicted_;                 ///< per agent (PredictedAgents)
  std::vector<std::size_t> order_;              ///< its scratch
  std::vector<std::vector<Sigma2>> cv_sigma_;   ///< [step][agent], const-velocity
  std::vector<Eigen::Matrix2d> belief_factor_;  ///< Cholesky factors, Monte Carlo
  // ECUT agents whose points no lane's robot has come near follow the
  // trajectory they have with the robot far away: computed once per input,
  // bit for bit what each lane would compute (no point attentive; float
  // values are held exactly in these doubles).
  std::vector<std::vector<Sigma2>> shared_sigma_;          ///< [step 0..H][agent]
  std::vector<std::vector<Eigen::Vector2d>> shared_mean_;  ///< [step 0..H][agent], ecut-mean
  std::vector<std::vector<char>> shared_repaired_;         ///< [step 0..H-1][agent]
  /// [step 0..H][agent]: the squared reach of the disc around the point the
  /// attention test starts from (shared_sigma_[k][a][0], or the mean) that
  /// holds every point the test checks, plus the attention range; -1: none.
  std::vector<std::vector<double>> shared_reach2_;
  /// Squared distance beyond which no point is attentive, with a margin
  /// above the precision's rounding; negative: no attentive mode.
  double attention_range2_{0.0};
  /// Case 1's modes (attentive within a sensing radius, else not): the mode
  /// test is d <= simple_range_; zero: the general test.
  double simple_range_{0.0};
  /// Per agent: its nominal velocity (the model's or, with
  /// prediction.nominal_from_belief, the belief's) and its step away from
  /// obstacles and an attentive robot: the clipped nominal velocity and its
  /// noise variance, computed in the precision's T.
  struct Nominal {
    double ux{0.0}, uy{0.0}, vx{0.0}, vy{0.0}, var{0.0};
  };
  template <typename T>
  static Nominal NominalOf(const AgentModelParams& model, const Eigen::Vector2d& u);
  /// Lane l of *out: n in T.
  template <typename T>
  static void SetNominalLane(int l, const Nominal& n, NominalLanes<T>* out);
  std::vector<Nominal> nominal_;
  Workspace shared_workspace_;                   ///< of ComputeSharedTrajectory
  std::shared_ptr<const GoalField> goal_field_;  ///< with cost.geodesic_goal; unused with a path
  PolylineDistance<double> path_double_;         ///< to input.path, if it has points
  PolylineDistance<float> path_float_;
};

}  // namespace sigmaplan
