#include "predictor/ecut.h"

#include <cmath>

namespace sigmaplan {

WeightedPoints ExpandSigmaPoints(const Eigen::MatrixXd& parents, const UtWeights& weights,
                                 const std::vector<Eigen::VectorXd>& f,
                                 const std::vector<Eigen::MatrixXd>& q, RepairStats* stats) {
  const Eigen::Index n = parents.rows();
  const Eigen::Index per = 2 * n + 1;
  const Eigen::Index count = parents.cols();
  WeightedPoints out;
  out.points.resize(n, count * per);
  out.mean_weights.resize(count * per);
  out.cov_weights.resize(count * per);
  for (Eigen::Index i = 0; i < count; ++i) {
    const double wm_parent = i == 0 ? weights.mean0 : weights.other;
    const double wc_parent = i == 0 ? weights.cov0 : weights.other;
    const Eigen::MatrixXd children = SigmaPoints(f[i], q[i], weights, stats);
    for (Eigen::Index j = 0; j < per; ++j) {
      out.points.col(i * per + j) = children.col(j);
      out.mean_weights(i * per + j) = wm_parent * (j == 0 ? weights.mean0 : weights.other);
      out.cov_weights(i * per + j) = wc_parent * (j == 0 ? weights.cov0 : weights.other);
    }
  }
  return out;
}

void CompressPoints(const WeightedPoints& e, Eigen::VectorXd* mean, Eigen::MatrixXd* cov) {
  const Eigen::VectorXd mu = e.points * e.mean_weights;
  const Eigen::MatrixXd d = e.points.colwise() - mu;
  *mean = mu;
  *cov = d * e.cov_weights.asDiagonal() * d.transpose();
}

void EcutClosedForm(const UtWeights& weights, const std::vector<Eigen::VectorXd>& f,
                    const std::vector<Eigen::MatrixXd>& q, Eigen::VectorXd* mean,
                    Eigen::MatrixXd* cov) {
  const size_t count = f.size();
  Eigen::VectorXd mu = weights.mean0 * f[0];
  for (size_t i = 1; i < count; ++i) mu += weights.other * f[i];
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(mu.size(), mu.size());
  for (size_t i = 0; i < count; ++i) {
    const Eigen::VectorXd d = f[i] - mu;
    c += (i == 0 ? weights.cov0 : weights.other) * (q[i] + d * d.transpose());
  }
  *mean = mu;
  *cov = c;
}

Eigen::Vector2d SigmaMean2(const Sigma2& s, const UtWeights& w) {
  Eigen::Vector2d mu = w.mean0 * s[0];
  for (int i = 1; i < kSigma2; ++i) mu += w.other * s[i];
  return mu;
}

Sigma2 EcutStep(const PredictionContext& ctx, Switching switching, const Sigma2& s,
                const Eigen::Vector2d& p_robot, const std::vector<Eigen::Vector2d>& others,
                AgentMoments* moments, int* attentive_points, RepairStats* stats) {
  const AgentModelParams& model = *ctx.model;
  const UtWeights& w = ctx.weights;
  std::array<Eigen::Vector2d, kSigma2> f;
  std::array<double, kSigma2> q;  // isotropic position variance of each child
  int attentive = 0;
  if (switching == Switching::kMean) {
    int mode = 0;
    const Eigen::Vector2d v =
        DeterministicVelocity(model, SigmaMean2(s, w), p_robot, *ctx.obstacles, others, &mode,
                              ctx.map);
    attentive = model.modes[mode].attentive ? kSigma2 : 0;
    const double var = ctx.dt * ctx.dt * VelocityNoiseVariance(model, v);
    for (int i = 0; i < kSigma2; ++i) {
      f[i] = s[i] + ctx.dt * v;
      q[i] = var;
    }
  } else {
    for (int i = 0; i < kSigma2; ++i) {
      Eigen::Vector2d v;
      if (switching == Switching::kNever) {
        v = ClipVelocity(model, PassiveVelocity(model, s[i], *ctx.obstacles, others, ctx.map));
      } else {
        int mode = 0;
        v = DeterministicVelocity(model, s[i], p_robot, *ctx.obstacles, others, &mode, ctx.map);
        attentive += model.modes[mode].attentive ? 1 : 0;
      }
      f[i] = s[i] + ctx.dt * v;
      q[i] = ctx.dt * ctx.dt * VelocityNoiseVariance(model, v);
    }
  }
  // Closed-form compression (EcutClosedForm specialised to 2-D, isotropic q).
  Eigen::Vector2d mu = w.mean0 * f[0];
  for (int i = 1; i < kSigma2; ++i) mu += w.other * f[i];
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i = 0; i < kSigma2; ++i) {
    const Eigen::Vector2d d = f[i] - mu;
    cov += (i == 0 ? w.cov0 : w.other) * (q[i] * Eigen::Matrix2d::Identity() + d * d.transpose());
  }
  if (ctx.diagonal_covariance) cov(0, 1) = cov(1, 0) = 0.0;
  if (moments != nullptr) {
    moments->mean = mu;
    moments->cov = cov;
  }
  if (attentive_points != nullptr) *attentive_points = attentive;
  return SigmaPoints2(mu, cov, w, stats);
}

void ParticleStep(const PredictionContext& ctx, const Eigen::Vector2d& p_robot,
                  const std::vector<Eigen::Vector2d>& others, const double* normals,
                  std::vector<Eigen::Vector2d>* particles) {
  const AgentModelParams& model = *ctx.model;
  for (size_t k = 0; k < particles->size(); ++k) {
    Eigen::Vector2d& p = (*particles)[k];
    const Eigen::Vector2d v = DeterministicVelocity(model, p, p_robot, *ctx.obstacles, others,
                                                    nullptr, ctx.map);
    const double sd = std::sqrt(VelocityNoiseVariance(model, v));
    p += ctx.dt * (v + sd * Eigen::Vector2d(normals[2 * k], normals[2 * k + 1]));
  }
}

}  // namespace sigmaplan
