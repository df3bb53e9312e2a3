#include "predictor/unscented.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace sigmaplan {
namespace {

constexpr int kMaxJitterDecades = 30;

double Scale(const Eigen::MatrixXd& cov) {
  return std::max(cov.diagonal().cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace

UtWeights ComputeUtWeights(int n, const UtParams& p) {
  const double lambda = p.alpha * p.alpha * (n + p.kappa) - n;
  if (!(n > 0) || !(n + lambda > 0)) {
    std::ostringstream os;
    os << "unscented transform: n + lambda must be > 0, got " << n + lambda << " (n = " << n
       << ", alpha = " << p.alpha << ", kappa = " << p.kappa << ")";
    throw std::invalid_argument(os.str());
  }
  UtWeights w;
  w.mean0 = lambda / (n + lambda);
  w.cov0 = w.mean0 + (1.0 - p.alpha * p.alpha + p.beta);
  w.other = 1.0 / (2.0 * (n + lambda));
  w.spread = std::sqrt(n + lambda);
  return w;
}

Eigen::MatrixXd RobustCholesky(const Eigen::MatrixXd& cov_in, RepairStats* stats,
                               double fallback_variance) {
  const Eigen::Index n = cov_in.rows();
  if (!cov_in.allFinite()) {
    if (stats != nullptr) ++stats->non_finite;
    return std::sqrt(fallback_variance) * Eigen::MatrixXd::Identity(n, n);
  }
  const Eigen::MatrixXd cov = 0.5 * (cov_in + cov_in.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  double jitter = kRelativeJitter * Scale(cov);
  for (int i = 0; i < kMaxJitterDecades; ++i, jitter *= 10.0) {
    llt.compute(cov + jitter * Eigen::MatrixXd::Identity(n, n));
    if (llt.info() == Eigen::Success) {
      if (stats != nullptr) ++stats->jittered;
      return llt.matrixL();
    }
  }
  if (stats != nullptr) ++stats->non_finite;
  return std::sqrt(fallback_variance) * Eigen::MatrixXd::Identity(n, n);
}

Eigen::MatrixXd SigmaPoints(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                            const UtWeights& weights, RepairStats* stats) {
  const Eigen::Index n = mean.size();
  const Eigen::MatrixXd l = RobustCholesky(cov, stats);
  Eigen::MatrixXd points(n, 2 * n + 1);
  points.col(0) = mean;
  for (Eigen::Index i = 0; i < n; ++i) {
    points.col(1 + i) = mean + weights.spread * l.col(i);
    points.col(1 + n + i) = mean - weights.spread * l.col(i);
  }
  return points;
}

void SigmaMoments(const Eigen::MatrixXd& points, const UtWeights& w, Eigen::VectorXd* mean,
                  Eigen::MatrixXd* cov) {
  const Eigen::Index count = points.cols();
  Eigen::VectorXd mu = w.mean0 * points.col(0);
  for (Eigen::Index i = 1; i < count; ++i) mu += w.other * points.col(i);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(points.rows(), points.rows());
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::VectorXd d = points.col(i) - mu;
    c += (i == 0 ? w.cov0 : w.other) * d * d.transpose();
  }
  *mean = mu;
  *cov = c;
}

Eigen::Matrix2d RobustCholesky2(const Eigen::Matrix2d& cov, RepairStats* stats) {
  const double a = cov(0, 0);
  const double b = 0.5 * (cov(0, 1) + cov(1, 0));
  const double c = cov(1, 1);
  Eigen::Matrix2d l = Eigen::Matrix2d::Zero();
  if (!(std::isfinite(a) && std::isfinite(b) && std::isfinite(c))) {
    if (stats != nullptr) ++stats->non_finite;
    l.diagonal().setConstant(1e-3);
    return l;
  }
  // Smallest eigenvalue of the symmetric 2x2; if it is not positive, shift the
  // diagonal by just enough (plus a relative margin) for the factor to exist.
  double shift = 0.0;
  const double half_trace = 0.5 * (a + c);
  const double radius = std::hypot(0.5 * (a - c), b);  // no overflow for huge entries
  const double min_eig = half_trace - radius;
  const double margin = kRelativeJitter * std::max({std::abs(a), std::abs(c), 1e-12});
  if (!(min_eig > margin)) {
    shift = margin - min_eig;
    if (stats != nullptr) ++stats->jittered;
  }
  l(0, 0) = std::sqrt(a + shift);
  l(1, 0) = b / l(0, 0);
  l(1, 1) = std::sqrt(std::max(c + shift - l(1, 0) * l(1, 0), 0.0));
  return l;
}

Sigma2 SigmaPoints2(const Eigen::Vector2d& mean, const Eigen::Matrix2d& cov,
                    const UtWeights& weights, RepairStats* stats) {
  const Eigen::Matrix2d l = RobustCholesky2(cov, stats);
  const Eigen::Vector2d c0 = weights.spread * l.col(0);
  const Eigen::Vector2d c1 = weights.spread * l.col(1);
  return {mean, mean + c0, mean + c1, mean - c0, mean - c1};
}

}  // namespace sigmaplan
