// Risk-aware MPPI (docs/ALGORITHM.md §4): sample, evaluate with agents predicted inside
// every rollout, weight, update, warm start.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "planner/params.h"
#include "planner/rollout.h"
#include "planner/rollout_worker.h"

namespace sigmaplan {

/// Why an iteration produced no plan (Ceres-style: a status, not a throw).
enum class PlanStatus {
  kOk,
  kInvalidRobotState,  ///< robot state not finite
  kInvalidBelief,      ///< an agent belief has a non-finite mean, covariance, velocity or radius
  kNoFiniteCost,       ///< every sampled cost was NaN or infinite
};
const char* PlanStatusName(PlanStatus status);

/// The outcome of one MPPI iteration.
struct PlanResult {
  PlanStatus status{PlanStatus::kOk};
  std::string message;            ///< what was wrong, when status != kOk
  int non_finite_costs{0};        ///< samples dropped from the weights
  Eigen::Vector2d command{Eigen::Vector2d::Zero()};  ///< control to apply now
  Eigen::Matrix2Xd plan;          ///< 2 x H updated sequence (before the shift)
  std::uint32_t iteration{0};
  double min_cost{0.0};           ///< min_m S_m
  double effective_samples{0.0};  ///< (sum w)^2 / sum w^2
  RepairStats repairs{};          ///< covariance repairs during the iteration
};

class MppiPlanner {
 public:
  /// Throws std::invalid_argument on invalid parameters.
  MppiPlanner(const PlannerParams& params, const AgentModelParams& model,
              std::vector<Circle> obstacles);

  /// One MPPI iteration from the current robot state and agent beliefs.
  /// Afterwards the nominal sequence is warm-started (shifted by one step).
  /// Bad input (non-finite robot state or belief) is not planned on: the
  /// result has a status naming it, a zero command (stop) and the nominal
  /// sequence is left as it was. Samples with a non-finite cost get weight 0.
  /// Same as Begin + EvaluateLocal(0, M) + Finish.
  PlanResult Plan(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents);
  /// The same into *result, reusing its storage: with the batched evaluator,
  /// an iteration allocates nothing once the first has run (tested).
  void Plan(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
            PlanResult* result);

  /// The stages of Plan, for costs evaluated elsewhere (remote workers):
  /// Begin checks the input and samples; if it returns false, *result is the
  /// stop (as from Plan) and the iteration is over. Otherwise input() is what
  /// a RolloutWorker needs; every sample's cost must then be set, by
  /// EvaluateLocal or SetCosts, before Finish.
  bool Begin(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
             PlanResult* result);
  const RolloutInput& input() const { return input_; }
  void EvaluateLocal(int begin, int end, PlanResult* result);
  void SetCosts(int begin, int end, const double* costs);
  void Finish(PlanResult* result);

  /// Predicted rollout of a control sequence (e.g. the plan) with the
  /// current beliefs: for forecasts, plots and the predicted LCB.
  RolloutTrace Predict(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
                       const Eigen::Matrix2Xd& controls) const;

  /// One iteration on (robot, agents) that changes nothing a later one
  /// sees (iteration counter, warm start): it only takes the first-use
  /// costs (page faults, workspaces, the pool's first run) out of the first
  /// real period of a real-time process. Evaluates in chunks of
  /// kWarmUpChunk samples and gives up (returns false) when `cancelled`
  /// (if given) returns true between two of them: a process told to stop
  /// during a long warm-up stops.
  bool WarmUp(const Eigen::Vector3d& robot, const std::vector<AgentBelief>& agents,
              const std::function<bool()>& cancelled = {});
  static constexpr int kWarmUpChunk = 64;

  /// Back to the initial guess, and no standoff (cost.standoff) until the
  /// robot has again stood still for its time; the iteration counter keeps
  /// counting.
  void Reset();
  /// Carries on where `from` is: its warm start, goal, local path,
  /// iteration count and standoff state. For a planner made with other walls (a new map,
  /// cost.map) that takes over from `from`; the horizons must agree.
  /// Throws std::invalid_argument if they do not.
  void ContinueFrom(const MppiPlanner& from);
  void SetGoal(const Eigen::Vector2d& goal) { goal_ = goal; }
  /// The local path of a followed global path (RolloutInput::path); while
  /// it has points, the rollouts aim at its last one instead of goal().
  /// 2 x 0: none.
  void SetPath(Eigen::Matrix2Xd path) { path_ = std::move(path); }
  /// Iterations begun so far (the next one's number).
  std::uint32_t iteration() const { return iteration_; }
  const Eigen::Vector2d& goal() const { return goal_; }

  const Eigen::Matrix2Xd& nominal() const { return nominal_; }
  const std::vector<double>& costs() const { return costs_; }
  const ControlSamples& samples() const { return worker_.samples(); }
  const PlannerParams& params() const { return params_; }
  /// Whether iterations use the batched evaluator (else the reference).
  bool batched() const { return worker_.batched(); }

 private:
  /// The goal of the rollouts: the local path's end, or goal_.
  Eigen::Vector2d RolloutGoal() const {
    return path_.cols() > 0 ? Eigen::Vector2d(path_.col(path_.cols() - 1)) : goal_;
  }

  PlannerParams params_;
  RolloutWorker worker_;
  RolloutInput input_;
  Eigen::Matrix2Xd nominal_;
  std::vector<double> costs_;
  Eigen::VectorXd weighted_;  ///< H, scratch of Finish
  std::vector<double> weights_;
  Eigen::Vector2d goal_;
  Eigen::Matrix2Xd path_;  ///< 2 x 0: none
  std::uint32_t iteration_{0};
  /// Standoffs (cost.standoff): the robot's positions of the last
  /// standoff.time / dt iterations (a ring; empty when off or with
  /// prediction.nominal_from_belief), and how many more iterations the gain
  /// stays on.
  std::vector<Eigen::Vector2d> trail_;
  std::size_t trail_next_{0};
  std::size_t trail_size_{0};
  int standoff_left_{0};
  Eigen::Vector2d model_nominal_;  ///< the model's u_nominal, for held-back people
  double model_influence_;         ///< [m] the model's influence radius
  /// Records the robot at `robot` and sets input_.obstruction_scale.
  void UpdateStandoff(const Eigen::Vector2d& robot);
};

/// Smallest and largest finite value of `values` (+inf, -inf if none).
std::pair<double, double> FiniteRange(const std::vector<double>& values);

/// Softmax weights of MPPI: exp(-(S - min)/lambda), after optional
/// normalisation of S to [0, 1]; with mppi.target_ess > 0, exp(-(S - min)/T)
/// with the T that gives an effective sample size of target_ess * M. Writes
/// weights (not normalised) and returns their sum.
double MppiWeights(const MppiParams& params, const std::vector<double>& costs,
                   std::vector<double>* weights);

}  // namespace sigmaplan
