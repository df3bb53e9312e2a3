// Rollout evaluation: the cost of sampled robot control sequences with agents
// predicted inside every rollout (docs/ALGORITHM.md §3, §4).
//
// Layout: controls are structure of arrays over samples (ControlSamples::ux
// and ::uy are M x H, column k contiguous over samples), so batch evaluators
// can run lanes of samples; this file is the plain reference path that every
// faster path is tested against.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "planner/fast_math.h"
#include "planner/goal_field.h"
#include "planner/params.h"
#include "predictor/agent_model.h"
#include "predictor/ecut.h"

namespace sigmaplan {

/// The planner's belief about one agent.
struct AgentBelief {
  Eigen::Vector2d mean{Eigen::Vector2d::Zero()};      ///< [m]
  Eigen::Matrix2d cov{Eigen::Matrix2d::Identity()};   ///< [m²]
  Eigen::Vector2d velocity{Eigen::Vector2d::Zero()};  ///< [m/s], used by const-velocity
  /// [m] >= 0: this agent's body radius; negative (the default): the
  /// planner's cost.agent_radius (AgentRadius). Must not be NaN or infinite.
  double radius{-1.0};
};

/// The body radius [m] the planner gives `belief`: its own, else cost.agent_radius.
inline double AgentRadius(const CostParams& cost, const AgentBelief& belief) {
  return belief.radius >= 0.0 ? belief.radius : cost.agent_radius;
}

/// Sigma points of a belief (off-diagonal dropped if `diagonal`).
Sigma2 BeliefSigmaPoints(const AgentBelief& belief, const UtWeights& weights, bool diagonal);

/// The const-velocity forecast `steps` steps ahead: mean + steps dt v,
/// covariance + steps cv_variance_per_step I.
AgentMoments ConstVelocityMoments(const AgentBelief& belief, int steps, double dt,
                                  const PredictionConfig& prediction);

/// The belief `seconds` later under the same const-velocity model (a
/// fraction of a step allowed): mean + seconds v, covariance +
/// (seconds / dt) cv_variance_per_step I. Bridges a late belief.
AgentBelief PredictedBelief(const AgentBelief& belief, double seconds, double dt,
                            const PredictionConfig& prediction);

/// Sampled control sequences, SoA over samples: u(m, k).
struct ControlSamples {
  Eigen::ArrayXXd ux;  ///< M x H
  Eigen::ArrayXXd uy;  ///< M x H
  Eigen::Vector2d At(int m, int k) const { return {ux(m, k), uy(m, k)}; }
};

/// Samples SampleControls draws together (a range split at multiples of it
/// costs no partial lanes).
inline constexpr int kSampleLanes = 32;

/// Draws u^m_k = clip(v_k + eps^m_k) for samples [begin, end) into `out`
/// (which must be M x H). Key of each white draw n^m_k: (seed, iteration,
/// m, k); eps^m_k is n^m_k itself or, with mppi.noise_correlation > 0, the
/// AR(1) process over k of sample m's draws (MppiParams::noise_correlation).
void SampleControls(const PlannerParams& params, const Eigen::Matrix2Xd& nominal,
                    std::uint64_t seed, std::uint32_t iteration, int begin, int end,
                    ControlSamples* out);

/// With a local path (RolloutInput::path), the last sample (m = M - 1) is
/// not drawn: it is the controls of a pure-pursuit tracker of the path from
/// `robot` (aiming kTrackingLookahead metres past its projection, at full
/// speed, a unicycle turning first where the aim is behind it), so that a
/// path through a gap the noisy samples rarely thread is always among the
/// candidates. Deterministic: every evaluator computes the same controls.
void PathTrackingControls(const PlannerParams& params, const Eigen::Vector3d& robot,
                          const Eigen::Matrix2Xd& path, int m, ControlSamples* out);
inline constexpr double kTrackingLookahead = 0.5;  ///< [m]

/// The switching rule of an ECUT variant (kPerSigmaPoint for the others).
Switching SwitchingOf(PredictionVariant variant);

/// Monte Carlo particle noise: particle j of agent a at step k draws its two
/// normals from RNG index a * ParticleIndicesPerAgent(K) + j / 2 (four draws
/// per index, two particles per index).
inline int ParticleIndicesPerAgent(int particles) { return (2 * particles + 3) / 4; }

/// Lower confidence bound of the robot-agent distance from weighted points:
/// mu - alpha * sigma of d_i = ||p_robot - p_i|| - (robot_radius + agent_radius),
/// agent_radius the agent's body radius [m] (AgentRadius).
double DistanceLcb(const CostParams& cost, double agent_radius, const Eigen::Vector2d& p_robot,
                   const Eigen::Vector2d* points, const double* weights, int count);

/// The same with agent_radius = cost.agent_radius.
inline double DistanceLcb(const CostParams& cost, const Eigen::Vector2d& p_robot,
                          const Eigen::Vector2d* points, const double* weights, int count) {
  return DistanceLcb(cost, cost.agent_radius, p_robot, points, weights, count);
}

/// Smallest distance from p to an obstacle boundary (or centre, if so
/// configured), minus the robot radius; +inf without obstacles.
double ObstacleClearance(const CostParams& cost, const std::vector<Circle>& obstacles,
                         const Eigen::Vector2d& p);

/// gamma2 at horizon step k: agent_weight * risk_discount^k.
double AgentWeightAt(const CostParams& cost, int k);

/// gamma_o at horizon step k: obstruction_weight * risk_discount^k.
double ObstructionWeightAt(const CostParams& cost, int k);

/// How much the robot stands in a person's way (cost.obstruction_weight;
/// docs/PLANNING.md, "Standing in people's way"): with (tx, ty) the robot's offset from the person's
/// predicted mean and (ux, uy) the person's nominal velocity, tanh(1/d)
/// max(0, cos theta) within `range` of the person and 0 beyond it, d = |t|
/// (floored at kDistanceFloor) and theta the angle between the person's way
/// and the robot. The part against their way of the push an attentive
/// person gets from the robot (per unit gain): the slowdown the robot
/// forces on someone who yields to it. In [0, 1]; 0 for a person standing
/// still. Branch-free: the batched rollouts use it on every lane.
template <typename T>
inline T Obstruction(T tx, T ty, T ux, T uy, T range) {
  const T d = std::max(std::sqrt(tx * tx + ty * ty), static_cast<T>(kDistanceFloor));
  const T speed = std::sqrt(ux * ux + uy * uy);
  // |t . u| <= d speed, so the quotient is in [0, 1] with the floor too.
  const T ahead = std::max(tx * ux + ty * uy, T(0)) /
                  std::max(d * speed, std::numeric_limits<T>::min());
  const T within = d < range ? T(1) : T(0);
  return within * ahead * fast::TanhNonNegative(T(1) / d);
}

/// Q_h from the per-agent LCBs and the obstacle clearance, in the configured
/// form, with `agent_weight` in place of gamma2 (AgentWeightAt in rollouts,
/// cost.agent_weight for the true cost of a step).
double SafetyCost(const CostParams& cost, const std::vector<double>& lcbs, double clearance,
                  double agent_weight);

/// Q_c = gamma1 D(p)² (or gamma1 D(p) with cost.linear_goal): D the
/// straight distance to cost.goal, or with a field (cost.geodesic_goal) the
/// distance around the obstacles.
inline double GoalCost(const CostParams& cost, const GoalField* field, const Eigen::Vector2d& p) {
  if (field == nullptr && !cost.linear_goal) {
    return cost.goal_weight * (p - cost.goal).squaredNorm();
  }
  const double d = field != nullptr ? field->Distance(p) : (p - cost.goal).norm();
  return cost.goal_weight * (cost.linear_goal ? d : d * d);
}

/// The goal field of cost.geodesic_goal for `goal` (null without it). Every
/// evaluator builds it the same way: the same bits in every process.
std::shared_ptr<const GoalField> MakeGoalField(const CostParams& cost,
                                               const std::vector<Circle>& obstacles,
                                               const Eigen::Vector2d& goal);

/// Whether MakeGoalField can make the field of `goal` (always without
/// cost.geodesic_goal): false for a goal so far from the obstacles that its
/// grid would exceed kMaxGoalFieldNodes, which MakeGoalField refuses.
bool GoalFieldFits(const CostParams& cost, const std::vector<Circle>& obstacles,
                   const Eigen::Vector2d& goal);

/// The rollouts' goal term: GoalCost without a local path; with one
/// (RolloutInput::path), GoalCost's form on D = the distance to the path
/// plus the length of the path from its nearest point on to its end (the
/// local goal), plus `path_weight` times the distance to the path.
inline double GoalAndPathCost(const CostParams& cost, const GoalField* field, double path_weight,
                              const PolylineDistance<double>* path, const Eigen::Vector2d& p) {
  if (path == nullptr) return GoalCost(cost, field, p);
  double to_go;
  const double off = path->Nearest(p.x(), p.y(), &to_go);
  const double d = off + to_go;
  return cost.goal_weight * (cost.linear_goal ? d : d * d) + path_weight * off;
}

/// `current` if it was made for `goal`, else a new one (MakeGoalField).
std::shared_ptr<const GoalField> UpdateGoalField(std::shared_ptr<const GoalField> current,
                                                 const CostParams& cost,
                                                 const std::vector<Circle>& obstacles,
                                                 const Eigen::Vector2d& goal);

/// What one rollout predicted, step by step (for plans, forecasts, plots).
struct RolloutTrace {
  std::vector<Eigen::Vector3d> robot;                ///< H + 1 states
  std::vector<std::vector<AgentMoments>> agents;     ///< [step 1..H][agent]
  std::vector<std::vector<Sigma2>> sigma_points;     ///< [step 1..H][agent], ECUT variants
  std::vector<double> min_lcb;                       ///< [step 1..H]
  double goal_cost{0.0};                             ///< sum of Q_c incl. terminal
  double safety_cost{0.0};                           ///< sum of Q_h
  double control_cost{0.0};
};

/// The input of one MPPI iteration.
struct RolloutInput {
  Eigen::Vector3d robot{Eigen::Vector3d::Zero()};
  std::vector<AgentBelief> agents;
  Eigen::Matrix2Xd nominal;  ///< 2 x H current control sequence v
  Eigen::Vector2d goal{Eigen::Vector2d::Zero()};  ///< [m]
  std::uint64_t seed{0};
  std::uint32_t iteration{0};
  /// 2 x n local path of a followed global path (GlobalPath::Local), its
  /// last point the goal; n = 0: none. With one, the goal cost measures the
  /// way to the goal along the path (GoalAndPathCost; no geodesic field:
  /// the path goes around the obstacles).
  Eigen::Matrix2Xd path{2, 0};
  /// >= 0, finite: cost.obstruction_weight is multiplied by it in this
  /// iteration (a standoff's gain, CostParams::standoff; 1 otherwise).
  double obstruction_scale{1.0};
};

/// Per agent of `input` into *predicted: 1 if it is predicted, 0 if it
/// stays where its belief is (max_predicted > 0: all but the K nearest the
/// robot, ties by index). *order is scratch; neither allocates once sized.
void PredictedAgents(const RolloutInput& input, int max_predicted,
                     std::vector<std::size_t>* order, std::vector<char>* predicted);

/// Reference evaluator: one sample at a time, double precision.
class RolloutEvaluator {
 public:
  /// Throws std::invalid_argument on invalid parameters.
  RolloutEvaluator(const PlannerParams& params, const AgentModelParams& model,
                   std::vector<Circle> obstacles);

  /// Sets the iteration's input and precomputes what all samples share.
  void SetInput(const RolloutInput& input);

  /// Only the goal (and its field) and the local path of SetInput: for an
  /// evaluator kept for traces while another one evaluates the samples.
  void SetGoal(const Eigen::Vector2d& goal, const Eigen::Matrix2Xd& path = {});

  /// Cost S_m of sample m; fills *trace if not null. Thread-safe (const).
  double EvaluateSample(const ControlSamples& samples, int m, RolloutTrace* trace,
                        RepairStats* stats) const;

  /// Costs of samples [begin, end) into costs[begin..end).
  void Evaluate(const ControlSamples& samples, int begin, int end, double* costs,
                RepairStats* stats) const;

  const PlannerParams& params() const { return params_; }
  const AgentModelParams& model() const { return model_; }
  const std::vector<Circle>& obstacles() const { return obstacles_; }

 private:
  /// Agent a's prediction context: its own nominal velocity with
  /// prediction.nominal_from_belief.
  PredictionContext Context(int agent) const;

  PlannerParams params_;  ///< params_.cost.goal follows the input's goal
  AgentModelParams model_;
  std::vector<Circle> obstacles_;
  UtWeights weights_;
  RolloutInput input_;
  std::vector<Sigma2> initial_sigma_;  ///< per agent, from the beliefs
  std::vector<char> predicted_;        ///< per agent (PredictedAgents)
  std::vector<std::size_t> order_;     ///< its scratch
  /// Per agent with prediction.nominal_from_belief: model_ with u_nominal
  /// the belief's velocity.
  std::vector<AgentModelParams> agent_models_;
  Eigen::Matrix2d noise_inverse_{Eigen::Matrix2d::Identity()};
  std::shared_ptr<const GoalField> goal_field_;  ///< with cost.geodesic_goal; unused with a path
  PolylineDistance<double> path_distance_;       ///< to input.path, if it has points
  bool has_path_{false};
};

}  // namespace sigmaplan
