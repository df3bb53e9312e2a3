// Sigma points of Julier's scaled unscented transform (docs/ALGORITHM.md §2).
#pragma once

#include <array>

#include <Eigen/Core>


namespace sigmaplan {

/// Julier's scaled unscented transform parameters (docs/ALGORITHM.md §2 defaults).
struct UtParams {
  double alpha{1.0};
  double beta{0.0};
  double kappa{1.0};
};

/// Weights and spread of the 2n+1 sigma points for an n-dimensional state.
struct UtWeights {
  double mean0{0.0};  ///< weight of the centre point for the mean
  double cov0{0.0};   ///< weight of the centre point for the covariance
  double other{0.0};  ///< weight of each of the 2n outer points (both)
  double spread{0.0}; ///< sqrt(n + lambda)
};

/// Throws std::invalid_argument if n + lambda <= 0.
UtWeights ComputeUtWeights(int n, const UtParams& params);

/// First Cholesky jitter (and the 2-D eigenvalue margin), relative to the
/// covariance's largest diagonal entry.
inline constexpr double kRelativeJitter = 1e-12;

/// Counts covariance repairs (docs/ALGORITHM.md §2: count and report, never emit NaN).
struct RepairStats {
  long jittered{0};   ///< Cholesky needed added jitter
  long non_finite{0}; ///< a non-finite covariance was replaced
};

/// Lower Cholesky factor of the symmetrised `cov`. If the factorisation fails,
/// adds the smallest diagonal jitter (searched in decades from 1e-12 of the
/// scale) that makes it succeed; if `cov` is not finite, uses `fallback_variance`*I.
/// Counts what it did in *stats (may be null).
Eigen::MatrixXd RobustCholesky(const Eigen::MatrixXd& cov, RepairStats* stats,
                               double fallback_variance = 1e-6);

/// 2n+1 sigma points as the columns of an n x (2n+1) matrix: mu, mu + spread*L_i,
/// mu - spread*L_i (i = 1..n), L the (repaired) lower Cholesky factor.
Eigen::MatrixXd SigmaPoints(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                            const UtWeights& weights, RepairStats* stats);

/// Weighted mean and covariance of sigma points (columns) under `weights`.
void SigmaMoments(const Eigen::MatrixXd& points, const UtWeights& weights, Eigen::VectorXd* mean,
                  Eigen::MatrixXd* cov);

// ---- fixed-size 2-D versions, used inside rollouts ----

inline constexpr int kSigma2 = 5;  ///< 2n+1 for n = 2
using Sigma2 = std::array<Eigen::Vector2d, kSigma2>;

/// 2-D Cholesky in closed form. Repair: a non-finite input gives 1e-3 * I
/// (counted non_finite); if the smallest eigenvalue is below 1e-12 of the
/// largest diagonal entry, the diagonal is shifted up to that margin (counted
/// jittered). Unlike RobustCholesky this also lifts positive definite but
/// nearly singular inputs, which keeps the sigma points well spread.
Eigen::Matrix2d RobustCholesky2(const Eigen::Matrix2d& cov, RepairStats* stats);

Sigma2 SigmaPoints2(const Eigen::Vector2d& mean, const Eigen::Matrix2d& cov,
                    const UtWeights& weights, RepairStats* stats);

}  // namespace sigmaplan
