// Expansion-Compression Unscented Transform (docs/ALGORITHM.md §2) and the per-agent
// prediction steps of docs/ALGORITHM.md §3.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "predictor/agent_model.h"
#include "predictor/unscented.h"

namespace sigmaplan {

/// Points with weights: the expanded set of N * N_F points.
struct WeightedPoints {
  Eigen::MatrixXd points;       ///< n x count
  Eigen::VectorXd mean_weights;  ///< count
  Eigen::VectorXd cov_weights;   ///< count
};

/// Expansion: parent sigma point i (weight w_i) maps to N(f[i], q[i]); each
/// child set is the 2n+1 sigma points of that Gaussian, with product weights.
WeightedPoints ExpandSigmaPoints(const Eigen::MatrixXd& parents, const UtWeights& weights,
                                 const std::vector<Eigen::VectorXd>& f,
                                 const std::vector<Eigen::MatrixXd>& q, RepairStats* stats);

/// Compression: weighted mean and covariance of a point set.
void CompressPoints(const WeightedPoints& expanded, Eigen::VectorXd* mean, Eigen::MatrixXd* cov);

/// Closed form of expansion followed by compression:
///   mu+ = sum_i w_i f_i,  Sigma+ = sum_i w_i [q_i + (f_i - mu+)(f_i - mu+)'].
/// Equal to ExpandSigmaPoints + CompressPoints when the covariance weights of
/// a child set sum to 1 (alpha^2 = 1 + beta, true for the docs/ALGORITHM.md §2 defaults).
void EcutClosedForm(const UtWeights& weights, const std::vector<Eigen::VectorXd>& f,
                    const std::vector<Eigen::MatrixXd>& q, Eigen::VectorXd* mean,
                    Eigen::MatrixXd* cov);

/// How the mode of an agent is chosen during prediction (docs/ALGORITHM.md §3).
enum class Switching {
  kPerSigmaPoint,  ///< each sigma point under its own mode (ecut-aware)
  kMean,           ///< mode and velocity of the mean for all points (ecut-mean)
  kNever,          ///< never attentive (ecut-unaware)
};

/// Moments of one agent's prediction after a step.
struct AgentMoments {
  Eigen::Vector2d mean{Eigen::Vector2d::Zero()};
  Eigen::Matrix2d cov{Eigen::Matrix2d::Zero()};
};

/// Everything fixed during one prediction: model, world, UT weights.
struct PredictionContext {
  const AgentModelParams* model{nullptr};
  const std::vector<Circle>* obstacles{nullptr};
  const DistanceField* map{nullptr};  ///< walls (may be null)
  UtWeights weights{};
  double dt{0.05};
  bool diagonal_covariance{false};  ///< reference code: drop the off-diagonal
};

/// One ECUT step of one 2-D agent with the robot at p_robot: returns the new
/// sigma points; the compressed moments go to *moments (may be null).
/// `others` are the other agents' means (used only with agent repulsion).
/// `attentive_points` (may be null) receives how many sigma points were attentive.
Sigma2 EcutStep(const PredictionContext& ctx, Switching switching, const Sigma2& points,
                const Eigen::Vector2d& p_robot, const std::vector<Eigen::Vector2d>& others,
                AgentMoments* moments, int* attentive_points, RepairStats* stats);

/// Weighted mean of 2-D sigma points.
Eigen::Vector2d SigmaMean2(const Sigma2& points, const UtWeights& weights);

/// One Monte Carlo step of 2-D particles, each under its own mode.
/// `normals` holds 2 standard normal draws per particle (x then y).
void ParticleStep(const PredictionContext& ctx, const Eigen::Vector2d& p_robot,
                  const std::vector<Eigen::Vector2d>& others, const double* normals,
                  std::vector<Eigen::Vector2d>* particles);

}  // namespace sigmaplan
